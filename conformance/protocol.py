"""The adapter protocol: JSON lines, and the two ways of carrying them.

:class:`SubprocessTransport` drives an implementation as a child process
over its stdin and stdout; :class:`InProcessTransport` drives a Python
object with a ``handle(message) -> reply`` method, passing every message
through JSON text both ways so that it sees exactly what a child process
would.  Both turn every way an implementation can misbehave into a
:class:`TransportFault` (it crashed, hung past the timeout, or wrote
something that is not one JSON object), so the runner can report it and go
on (CONF-6, CONF-7).  Spec: ``spec/conformance.md`` section *Protocol*.
"""

from __future__ import annotations

import json
import os
import queue
import shlex
import signal
import subprocess
import threading
import traceback
from collections import deque
from collections.abc import Callable

__all__ = [
    "PROTOCOL_VERSION",
    "TransportFault",
    "SubprocessTransport",
    "InProcessTransport",
    "reply_fault",
    "encode_line",
]

PROTOCOL_VERSION = 1


class TransportFault(Exception):
    """The implementation crashed, hung or wrote garbage; ``kind`` says which.

    Attributes
    ----------
    kind : {"crashed", "timeout", "garbage"}
    detail : str
    """

    def __init__(self, kind: str, detail: str) -> None:
        super().__init__(f"{kind}: {detail}")
        self.kind = kind
        self.detail = detail


def encode_line(message: dict) -> str:
    """One protocol line: compact JSON, no NaN or infinity, newline-terminated (PROTO-1)."""
    return json.dumps(message, separators=(",", ":"), ensure_ascii=False, allow_nan=False) + "\n"


def _decode_reply(line: str) -> dict:
    try:
        reply = json.loads(line)
    except json.JSONDecodeError as exc:
        raise TransportFault("garbage", f"not a JSON line ({exc.msg}): {line[:120]!r}") from None
    if not isinstance(reply, dict):
        raise TransportFault("garbage", f"a reply must be a JSON object: {line[:120]!r}")
    return reply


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
    seq = reply.get("seq")
    return (
        len(reply) == 2
        and isinstance(reply.get("result"), dict)
        and isinstance(seq, int)
        and not isinstance(seq, bool)
        and seq >= 0
    )


class SubprocessTransport:
    """An implementation run as ``command``, one JSON line per request and reply.

    The child is started in its own process group, so a timeout kills it and
    anything it started.  Its stderr is drained in the background and the
    last lines are kept for crash reports.
    """

    def __init__(self, command: str, *, cwd: str | None = None) -> None:
        self.argv = shlex.split(command) if isinstance(command, str) else list(command)
        self.cwd = cwd
        self.proc: subprocess.Popen | None = None
        self._lines: queue.Queue = queue.Queue()
        self._stderr: deque[str] = deque(maxlen=20)

    def open(self) -> None:
        """Start the child process (PROTO-1)."""
        self.close()
        self._lines = queue.Queue()
        self._stderr = deque(maxlen=20)
        try:
            self.proc = subprocess.Popen(
                self.argv,
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.PIPE,
                text=True,
                encoding="utf-8",
                errors="replace",
                bufsize=1,
                cwd=self.cwd,
                start_new_session=True,
            )
        except OSError as exc:
            raise TransportFault("crashed", f"cannot start {self.argv!r}: {exc}") from None
        lines, err = self._lines, self._stderr
        threading.Thread(target=_pump, args=(self.proc.stdout, lines.put), daemon=True).start()
        threading.Thread(target=_pump, args=(self.proc.stderr, lambda s: s is not None and err.append(s.rstrip())), daemon=True).start()

    def _crash_detail(self) -> str:
        code = self.proc.poll() if self.proc else None
        tail = " | ".join(list(self._stderr)[-3:])
        return f"exited with code {code}" + (f"; stderr: {tail}" if tail else "")

    def request(self, message: dict, timeout: float) -> dict | None:
        """Send one request and wait at most ``timeout`` seconds for its reply line."""
        if self.proc is None:
            raise TransportFault("crashed", "the implementation is not running")
        try:
            self.proc.stdin.write(encode_line(message))
            self.proc.stdin.flush()
        except (BrokenPipeError, OSError, ValueError):
            raise TransportFault("crashed", self._crash_detail()) from None
        if message.get("cmd") == "stop":
            return None
        try:
            line = self._lines.get(timeout=timeout)
        except queue.Empty:
            self.kill()
            raise TransportFault("timeout", f"no reply within {timeout:g} s") from None
        if line is None:  # stdout closed: it exited, or will be made to
            try:
                self.proc.wait(timeout=1)
            except subprocess.TimeoutExpired:
                self.kill()
            raise TransportFault("crashed", self._crash_detail())
        return _decode_reply(line)

    def kill(self) -> None:
        """Kill the child's process group (only what this transport started)."""
        if self.proc and self.proc.poll() is None:
            try:
                os.killpg(self.proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
            self.proc.wait(timeout=5)

    def close(self, grace: float = 2.0) -> None:
        """Send ``stop``, wait ``grace`` seconds, then kill (PROTO-10)."""
        if self.proc is None:
            return
        if self.proc.poll() is None:
            try:
                self.request({"cmd": "stop"}, grace)
                self.proc.stdin.close()
                self.proc.wait(timeout=grace)
            except (TransportFault, subprocess.TimeoutExpired, OSError, ValueError):
                self.kill()
        for stream in (self.proc.stdin, self.proc.stdout, self.proc.stderr):
            try:
                stream.close()
            except (OSError, ValueError):
                pass
        self.proc = None


def _pump(stream, put: Callable) -> None:
    """Copy lines from ``stream`` to ``put``; ``None`` marks end of file."""
    try:
        for line in stream:
            if line.strip():
                put(line)
    except (OSError, ValueError):
        pass
    put(None)


class InProcessTransport:
    """A Python adapter made by ``factory()``, called on a worker thread.

    One daemon worker thread serves an adapter.  A call that does not return
    within the timeout is abandoned with its thread and a fresh adapter (and
    thread) is made on the next :meth:`open`; an exception is reported as a
    crash with the last line of its traceback.
    """

    def __init__(self, factory: Callable[[], object]) -> None:
        self.factory = factory
        self.adapter = None
        self._inbox: queue.Queue | None = None
        self._outbox: queue.Queue | None = None

    def open(self) -> None:
        """Make a fresh adapter and its worker thread."""
        self.close()
        try:
            self.adapter = self.factory()
        except Exception as exc:  # noqa: BLE001 - reported, the run goes on
            raise TransportFault("crashed", f"the factory raised {exc!r}") from None
        self._inbox, self._outbox = queue.Queue(), queue.Queue()
        threading.Thread(target=_serve, args=(self.adapter, self._inbox, self._outbox), daemon=True).start()

    def request(self, message: dict, timeout: float) -> dict | None:
        """Pass ``message`` through JSON to ``adapter.handle`` and its reply back."""
        if self.adapter is None:
            raise TransportFault("crashed", "the implementation is not running")
        self._inbox.put(encode_line(message))
        try:
            status, value = self._outbox.get(timeout=timeout)
        except queue.Empty:
            self._drop()
            raise TransportFault("timeout", f"no reply within {timeout:g} s") from None
        if status == "raised":
            self._drop()
            raise TransportFault("crashed", value.strip().splitlines()[-1])
        if message.get("cmd") == "stop":
            return None
        try:
            line = encode_line(value)
        except (TypeError, ValueError) as exc:
            raise TransportFault("garbage", f"the reply is not JSON-serialisable: {exc}") from None
        return _decode_reply(line)

    def _drop(self) -> None:
        self.adapter = None
        self._inbox = self._outbox = None

    def close(self, grace: float = 2.0) -> None:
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
