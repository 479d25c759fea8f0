"""The adapter protocol: JSON lines, and the two ways of carrying them.

:class:`SubprocessTransport` drives an implementation as a child process
over its stdin and stdout; :class:`InProcessTransport` drives a Python
object with a ``handle(message) -> reply`` method, passing every message
through JSON text both ways so that it sees exactly what a child process
would.  Both turn every way an implementation can misbehave into a
:class:`TransportFault` (it crashed, hung past the timeout, did not read
its stdin, wrote something that is not one JSON object, or a line longer
than the limit), so the runner can report it and go on (CONF-6, CONF-7).

The child process is driven by one loop over non-blocking pipes
(``selectors``): the request is written, the reply read and stderr
drained together, all against one deadline, so no write or read can block
for ever (CONF-5), and at most ``max_line`` bytes of a reply and 4 KiB of
stderr are ever held (CONF-13).  Spec: ``spec/conformance.md`` section
*Protocol*.
"""

from __future__ import annotations

import json
import os
import queue
import secrets
import selectors
import shlex
import signal
import subprocess
import threading
import time
import traceback
import weakref
from collections.abc import Callable
from typing import IO, Any

from xol.errors import is_whole

__all__ = [
    "PROTOCOL_VERSION",
    "PROTOCOL_MINOR",
    "TransportFault",
    "SubprocessTransport",
    "InProcessTransport",
    "reply_fault",
    "encode_line",
    "clip",
    "kill_all",
    "kill_marked",
    "marked",
    "MARK",
    "MAX_LINE",
    "ECHO",
    "STDERR_KEPT",
    "STOP_GRACE",
]

#: The protocol version the runner speaks (PROTO-2); ``--protocol 1`` is the legacy one (CONF-16).
PROTOCOL_VERSION = 2
#: The minor version the runner speaks (PROTO-12): 1 adds optional families and ``set_gamma``.
PROTOCOL_MINOR = 1
#: Default cap on one reply line, in bytes, newline excluded (CONF-13).
MAX_LINE = 1 << 20
#: Default cap on text echoed from the implementation, in characters (CONF-13).
ECHO = 200
#: Bytes of the implementation's stderr kept for crash reports (CONF-13).
STDERR_KEPT = 4096
#: Seconds an implementation has to exit after ``stop`` before it is killed (PROTO-10).
STOP_GRACE = 2.0
#: The environment variable that marks every process an implementation starts (CONF-15a).
MARK = "XOL_CONFORM_SESSION"
#: Rounds of the sweep for marked processes: each kills what the round before could not see yet.
SWEEP_ROUNDS = 20


class TransportFault(Exception):
    """The implementation crashed, hung or wrote garbage; ``kind`` says which.

    Attributes
    ----------
    kind : {"crashed", "timeout", "garbage", "oversize"}
    detail : str
    """

    def __init__(self, kind: str, detail: str) -> None:
        super().__init__(f"{kind}: {detail}")
        self.kind = kind
        self.detail = detail


def encode_line(message: dict) -> str:
    """One protocol line: compact JSON, no NaN or infinity, newline-terminated (PROTO-1)."""
    return json.dumps(message, separators=(",", ":"), ensure_ascii=False, allow_nan=False) + "\n"


def clip(text: str, limit: int = ECHO) -> str:
    """``text`` cut to ``limit`` characters, saying how much was cut (CONF-13)."""
    text = str(text)
    if len(text) <= limit:
        return text
    return f"{text[:limit]}... [{len(text) - limit} more characters]"


class _NotIJson(ValueError):
    """A reply breaks PROTO-1a: a NaN or infinity literal, or a member name given twice."""


def _no_constant(name: str):
    raise _NotIJson(f"the literal {name} is not JSON")


def _no_twice(pairs: list) -> dict:
    out: dict = {}
    for key, value in pairs:
        if key in out:
            raise _NotIJson(f"the member name {key!r} is given twice in one object")
        out[key] = value
    return out


def _decode_reply(line: bytes | str, echo: int = ECHO) -> dict:
    """One reply line read strictly (PROTO-1, PROTO-1a): UTF-8, JSON, one object, no NaN, no name twice."""
    if isinstance(line, bytes):
        try:
            line = line.decode("utf-8")
        except UnicodeDecodeError as exc:
            shown = clip(repr(line[max(0, exc.start - 20) : exc.end + 20]), echo)
            raise TransportFault(
                "garbage", f"[PROTO-1a] a reply must be UTF-8; byte {exc.start} is not: {shown}"
            ) from None
    try:
        reply = json.loads(line, parse_constant=_no_constant, object_pairs_hook=_no_twice)
    except _NotIJson as exc:
        raise TransportFault("garbage", f"[PROTO-1a] {exc}: {clip(repr(line), echo)}") from None
    except json.JSONDecodeError as exc:
        raise TransportFault("garbage", f"not a JSON line ({exc.msg}): {clip(repr(line), echo)}") from None
    except RecursionError:
        raise TransportFault("garbage", f"a JSON line nested too deeply to read: {clip(repr(line), echo)}") from None
    if _has_lone_surrogate(reply):
        raise TransportFault("garbage", f"[PROTO-1a] a string escapes a lone surrogate: {clip(repr(line), echo)}")
    if not isinstance(reply, dict):
        raise TransportFault("garbage", f"a reply must be a JSON object: {clip(repr(line), echo)}")
    return reply


def _has_lone_surrogate(value: Any) -> bool:
    """Whether a string of ``value`` holds a lone surrogate (``"\\ud800"``), which is no Unicode text."""
    stack = [value]
    while stack:
        v = stack.pop()
        if isinstance(v, str):
            try:
                v.encode("utf-8")
            except UnicodeEncodeError:
                return True
        elif isinstance(v, dict):
            stack.extend(v)
            stack.extend(v.values())
        elif isinstance(v, list):
            stack.extend(v)
    return False


def reply_fault(reply: dict, definition: str) -> tuple[str, str] | None:
    """``(json path, message)`` of the first way ``reply`` breaks the protocol schema, or None."""
    if definition == "reply" and _plain_result(reply):
        return None  # the common case, checked without the schema machinery
    from .vectors import validator

    v = validator("urn:xol:conformance:protocol")
    schema = {"$ref": f"urn:xol:conformance:protocol#/$defs/{definition}"}
    errors = list(v.evolve(schema=schema).iter_errors(reply))
    if not errors:
        return None
    e = max(errors, key=lambda e: len(e.absolute_path))
    while e.context:
        e = max(e.context, key=lambda c: len(c.absolute_path))
    return e.json_path, e.message


def _plain_result(reply: dict) -> bool:
    """Whether ``reply`` is ``{"seq": n, "result": {...}}``, as the schema's ``result`` says."""
    seq: Any = reply.get("seq")  # any JSON value
    return len(reply) == 2 and isinstance(reply.get("result"), dict) and is_whole(seq) and seq >= 0


#: Transports with a live child, so that :func:`kill_all` can end them (CONF-15).
_LIVE: weakref.WeakSet = weakref.WeakSet()


def kill_all() -> None:
    """Kill the process group, and the marked processes, of every live :class:`SubprocessTransport` (CONF-15).

    The runner calls this on ``SIGTERM``, ``SIGHUP`` and at exit, so no
    implementation outlives it.
    """
    for transport in list(_LIVE):
        transport.kill()


class SubprocessTransport:
    """An implementation run as ``command``, one JSON line per request and reply.

    The child is started in its own process group, so a timeout kills it and
    anything it started (CONF-15); its environment carries a mark of this
    transport (:data:`MARK`), so that a process it started that left the
    group (``setsid``) is found under ``/proc`` and killed too (CONF-15a).  Its pipes are non-blocking and served by
    one ``selectors`` loop against a deadline: a child that does not read
    its stdin, never answers, or writes without end cannot hold the runner
    past the timeout.  At most ``max_line`` bytes of stdout and the last
    :data:`STDERR_KEPT` bytes of stderr are held (CONF-13).

    Parameters
    ----------
    command : str or list of str
        The command line (split like a shell would), or its argv.
    cwd : str, optional
        The child's working directory.
    max_line : int
        The longest reply line accepted, in bytes, newline excluded.
    echo : int
        How many characters of the implementation's text a fault message quotes.
    """

    def __init__(self, command, *, cwd: str | None = None, max_line: int = MAX_LINE, echo: int = ECHO) -> None:
        self.argv = shlex.split(command) if isinstance(command, str) else list(command)
        self.cwd = cwd
        self.max_line = max_line
        self.echo = echo
        #: The running child process, or None before :meth:`open` and after :meth:`close`.
        self.proc: subprocess.Popen | None = None
        self._out = bytearray()
        self._err = bytearray()
        self._eof = False
        #: ``MARK=token`` in the environment of everything this transport's child starts (CONF-15a).
        self.mark = f"{MARK}={secrets.token_hex(16)}".encode()

    def open(self) -> None:
        """Start the child process in a new process group, its environment marked (PROTO-1, CONF-15, CONF-15a)."""
        self.close()
        self._out, self._err, self._eof = bytearray(), bytearray(), False
        name, _, token = self.mark.decode().partition("=")
        try:
            self.proc = subprocess.Popen(
                self.argv,
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.PIPE,
                bufsize=0,
                cwd=self.cwd,
                start_new_session=True,
                env={**os.environ, name: token},
            )
        except OSError as exc:
            raise TransportFault("crashed", f"cannot start {self.argv!r}: {exc}") from None
        _LIVE.add(self)
        for stream in self._pipes()[1:]:
            os.set_blocking(stream.fileno(), False)

    def _pipes(self) -> tuple[subprocess.Popen, IO[bytes], IO[bytes], IO[bytes]]:
        """The running child and its stdin, stdout and stderr pipes; TransportFault if it is not running."""
        proc = self.proc
        if proc is None or proc.stdin is None or proc.stdout is None or proc.stderr is None:
            raise TransportFault("crashed", "the implementation is not running")
        return proc, proc.stdin, proc.stdout, proc.stderr

    def _stderr_tail(self) -> str:
        lines = [ln.strip() for ln in self._err.decode("utf-8", "replace").splitlines() if ln.strip()]
        return clip(" | ".join(lines[-3:]), self.echo)

    def _crash_detail(self) -> str:
        code = self.proc.poll() if self.proc else None
        tail = self._stderr_tail()
        return f"exited with code {code}" + (f"; stderr: {tail}" if tail else "")

    def _pump(self, data: bytes, timeout: float, want_line: bool) -> bytes | None:
        """Write ``data``, then (if ``want_line``) read one line, all within ``timeout`` seconds.

        Returns the line without its newline, or None when no line was
        wanted.  Raises :class:`TransportFault` on a crash, the deadline, or
        a line longer than ``max_line``.
        """
        _, stdin, stdout, stderr = self._pipes()
        deadline = time.monotonic() + timeout
        view = memoryview(data)
        sel = selectors.DefaultSelector()
        try:
            sel.register(stderr, selectors.EVENT_READ, "err")
            if not self._eof:
                sel.register(stdout, selectors.EVENT_READ, "out")
            if view:
                sel.register(stdin, selectors.EVENT_WRITE, "in")
            while True:
                if not view:
                    line = self._take_line()
                    if line is not None or not want_line:
                        return line
                    if self._eof:
                        self._reap()
                        raise TransportFault("crashed", self._crash_detail())
                left = deadline - time.monotonic()
                if left <= 0:
                    self.kill()
                    if view:
                        raise TransportFault(
                            "timeout",
                            f"the request was not read within {timeout:g} s ({len(view)} of {len(data)} bytes "
                            "unwritten: the implementation does not read its stdin)",
                        )
                    raise TransportFault("timeout", f"no reply within {timeout:g} s")
                for key, _ in sel.select(min(left, 1.0)):
                    if key.data == "in":
                        try:
                            n = os.write(stdin.fileno(), view)
                        except BlockingIOError:
                            continue
                        except (BrokenPipeError, OSError):
                            self._reap()
                            raise TransportFault("crashed", self._crash_detail()) from None
                        view = view[n:]
                        if not view:
                            sel.unregister(stdin)
                    elif key.data == "out":
                        self._read_out(sel)
                    else:
                        self._read_err(sel)
        finally:
            sel.close()

    def _read_out(self, sel) -> None:
        stdout = self._pipes()[2]
        try:
            chunk = os.read(stdout.fileno(), 65536)
        except BlockingIOError:
            return
        except OSError:
            chunk = b""
        if not chunk:
            self._eof = True
            sel.unregister(stdout)
            return
        self._out += chunk
        # An honest implementation has at most one reply line, of at most
        # max_line bytes and its newline, unread at any time.
        if len(self._out) > self.max_line + 1:
            self.kill()
            what = "lines not asked for" if b"\n" in self._out[: self.max_line + 1] else "a reply line longer than that"
            raise TransportFault(
                "oversize",
                f"more than {self.max_line} bytes written at once ({what}; the --max-line limit), read no further",
            )

    def _read_err(self, sel) -> None:
        stderr = self._pipes()[3]
        try:
            chunk = os.read(stderr.fileno(), 65536)
        except BlockingIOError:
            return
        except OSError:
            chunk = b""
        if not chunk:
            sel.unregister(stderr)
            return
        self._err += chunk
        del self._err[:-STDERR_KEPT]

    def _take_line(self) -> bytes | None:
        """The next non-blank line of the buffered stdout, or None if there is none yet."""
        while True:
            i = self._out.find(b"\n")
            if i < 0:
                return None
            line = bytes(self._out[:i])
            del self._out[: i + 1]
            if len(line) > self.max_line:
                self.kill()
                raise TransportFault(
                    "oversize", f"a reply line longer than {self.max_line} bytes (the --max-line limit)"
                )
            if line.strip():
                return line

    def _reap(self) -> None:
        """Give an exiting child a moment, then end its group."""
        if self.proc is not None:
            try:
                self.proc.wait(timeout=0.5)
            except subprocess.TimeoutExpired:
                pass
        self.kill()

    def request(self, message: dict, timeout: float) -> dict | None:
        """Send one request and wait at most ``timeout`` seconds, in all, for its reply line."""
        if self.proc is None:
            raise TransportFault("crashed", "the implementation is not running")
        stop = message.get("cmd") == "stop"
        line = self._pump(encode_line(message).encode("utf-8"), timeout, want_line=not stop)
        if stop:
            return None
        assert line is not None  # _pump returns a line when one is wanted, or raises
        return _decode_reply(line, self.echo)

    def kill(self) -> None:
        """Kill the child's process group and every process marked as its (only what this transport started),
        even if the child is gone (CONF-15, CONF-15a)."""
        if self.proc is None:
            return
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        kill_marked(self.mark)
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pass

    def close(self, grace: float = STOP_GRACE) -> None:
        """Send ``stop``, wait ``grace`` seconds for the exit, then kill the group (PROTO-10, CONF-15)."""
        proc = self.proc
        if proc is None:
            return
        if proc.poll() is None:
            try:
                self.request({"cmd": "stop"}, grace)
                if proc.stdin is not None:
                    proc.stdin.close()
                proc.wait(timeout=grace)
            except (TransportFault, subprocess.TimeoutExpired, OSError, ValueError):
                pass
        self.kill()  # the group: whatever the child started dies with it
        for stream in (proc.stdin, proc.stdout, proc.stderr):
            if stream is None:
                continue
            try:
                stream.close()
            except (OSError, ValueError):
                pass
        _LIVE.discard(self)
        self.proc = None


def marked(mark: bytes) -> list[int]:
    """The pids of the live processes whose environment holds the entry ``mark`` (``NAME=value``), this one aside.

    Read from ``/proc/PID/environ``, the environment a process was started
    with; a process whose environment cannot be read (another user's, or
    one that made itself non-dumpable) is not seen (CONF-15a).  Empty where
    there is no ``/proc``.
    """
    me = os.getpid()
    try:
        pids = [int(p) for p in os.listdir("/proc") if p.isdigit()]
    except OSError:
        return []
    found = []
    for pid in pids:
        if pid == me:
            continue
        try:
            with open(f"/proc/{pid}/environ", "rb") as fh:
                environ = fh.read()
        except OSError:  # gone, or not ours to read
            continue
        if mark in environ.split(b"\0"):
            found.append(pid)
    return found


def kill_marked(mark: bytes, rounds: int = SWEEP_ROUNDS) -> int:
    """SIGKILL every process marked ``mark``, round after round until a round finds none; return how many (CONF-15a).

    A marked process that forks between a round's scan and its kill leaves
    a child the next round finds (the child inherits the mark); after
    ``rounds`` rounds the sweep gives up.
    """
    killed = 0
    for _ in range(rounds):
        pids = marked(mark)
        if not pids:
            break
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
                killed += 1
            except (ProcessLookupError, PermissionError):
                pass
    return killed


class InProcessTransport:
    """A Python adapter made by ``factory()``, called on a worker thread.

    One daemon worker thread serves an adapter.  A call that does not return
    within the timeout is abandoned with its thread and a fresh adapter (and
    thread) is made on the next :meth:`open`; an exception is reported as a
    crash with the last line of its traceback.
    """

    def __init__(self, factory: Callable[[], object], *, max_line: int = MAX_LINE, echo: int = ECHO) -> None:
        self.factory = factory
        self.max_line = max_line
        self.echo = echo
        self.adapter: object | None = None
        self._inbox: queue.Queue | None = None
        self._outbox: queue.Queue | None = None

    def open(self) -> None:
        """Make a fresh adapter and its worker thread."""
        self.close()
        try:
            self.adapter = self.factory()
        except Exception as exc:  # noqa: BLE001 - reported, the run goes on
            raise TransportFault("crashed", clip(f"the factory raised {exc!r}", self.echo)) from None
        self._inbox, self._outbox = queue.Queue(), queue.Queue()
        threading.Thread(target=_serve, args=(self.adapter, self._inbox, self._outbox), daemon=True).start()

    def request(self, message: dict, timeout: float) -> dict | None:
        """Pass ``message`` through JSON to ``adapter.handle`` and its reply back."""
        inbox, outbox = self._inbox, self._outbox
        if self.adapter is None or inbox is None or outbox is None:
            raise TransportFault("crashed", "the implementation is not running")
        inbox.put(encode_line(message))
        try:
            status, value = outbox.get(timeout=timeout)
        except queue.Empty:
            self._drop()
            raise TransportFault("timeout", f"no reply within {timeout:g} s") from None
        if status == "raised":
            self._drop()
            raise TransportFault("crashed", clip(value.strip().splitlines()[-1], self.echo))
        if message.get("cmd") == "stop":
            return None
        try:
            line = encode_line(value) if not isinstance(value, str) else value
        except (TypeError, ValueError, RecursionError) as exc:
            raise TransportFault("garbage", clip(f"the reply is not JSON-serialisable: {exc}", self.echo)) from None
        if len(line.encode("utf-8")) - 1 > self.max_line:
            raise TransportFault("oversize", f"a reply line longer than {self.max_line} bytes (the --max-line limit)")
        return _decode_reply(line, self.echo)

    def _drop(self) -> None:
        self.adapter = None
        self._inbox = self._outbox = None

    def close(self, grace: float = STOP_GRACE) -> None:
        """Send ``stop`` and drop the adapter and its worker."""
        if self.adapter is not None:
            try:
                self.request({"cmd": "stop"}, grace)
            except TransportFault:
                pass
            if self._inbox is not None:
                self._inbox.put(None)
        self._drop()


def _serve(adapter, inbox: queue.Queue, outbox: queue.Queue) -> None:
    """The worker: decode each line, call ``adapter.handle``, post the outcome."""
    while True:
        text = inbox.get()
        if text is None:
            return
        try:
            outbox.put(("ok", adapter.handle(json.loads(text))))
        except BaseException:  # noqa: BLE001 - any failure is the implementation's
            outbox.put(("raised", traceback.format_exc(limit=4)))
            return
