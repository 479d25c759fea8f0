"""``xol conform``: run the vectors against an implementation and report.

The runner loads the vectors, opens the implementation (a child process,
``--impl "COMMAND"``, or a Python factory, ``--python module:factory``),
shakes hands, sends one request per core vector and one per learner step,
compares every reply with the vector and prints a pass/fail table per
family.  A crash, a hang past the timeout or a garbled reply fails that
vector only: the implementation is restarted and the run goes on; after
:data:`MAX_CONSECUTIVE_FAULTS` faults in a row, or once the run's budget is
spent, the rest is reported as not run.  Every wait, the run, a reply line
and every text echoed from the implementation are bounded (:class:`Limits`,
CONF-5, CONF-13).  Spec: ``spec/conformance.md`` section *Runner* (CONF-*).
"""

from __future__ import annotations

import argparse
import atexit
import importlib
import os
import shutil
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from xol.errors import SpecError, check_positive, check_whole

from . import report as _report
from .compare import compare_output, first_difference
from .operations import sample_walk
from .protocol import (
    ECHO,
    MAX_LINE,
    PROTOCOL_MINOR,
    PROTOCOL_VERSION,
    InProcessTransport,
    SubprocessTransport,
    TransportFault,
    clip,
    kill_all,
    reply_fault,
)
from .vectors import VECTOR_DIR, Problem, Suite, is_optional, load_suite

__all__ = [
    "Result",
    "Run",
    "Limits",
    "run_suite",
    "main",
    "run_demo",
    "speaks_only_protocol_1",
    "unsupported_reason",
    "MAX_CONSECUTIVE_FAULTS",
    "DEFAULT_TIMEOUT",
    "DEFAULT_BUDGET",
]

#: The default seconds each request may take, its write and its reply together (CONF-5).
DEFAULT_TIMEOUT = 10.0
#: The whole run's default budget in seconds (CONF-5, interpretation C-6).
DEFAULT_BUDGET = 600.0
#: Faults in a row after which the remaining vectors are reported as not run (CONF-6).
MAX_CONSECUTIVE_FAULTS = 5
STATUSES = ("pass", "fail", "error", "skip")
#: How each kind of transport fault is reported.
FAULTS = {
    "crashed": "the implementation crashed",
    "timeout": "the implementation hung (timeout)",
    "garbage": "the implementation wrote garbage",
    "oversize": "the implementation wrote too much",
}


@dataclass(frozen=True)
class Limits:
    """The bounds of a run (CONF-5, CONF-13, CONF-14); :meth:`check` validates them.

    Attributes
    ----------
    timeout : float
        Seconds each request may take, its write and its reply together.
    budget : float
        Seconds the whole run may take.
    max_line : int
        The longest reply line accepted, in bytes, newline excluded.
    echo : int
        Characters of the implementation's text kept in messages and reports.
    protocol : int
        The protocol version spoken: 2, or 1 for old adapters (CONF-16).
    """

    timeout: float = DEFAULT_TIMEOUT
    budget: float = DEFAULT_BUDGET
    max_line: int = MAX_LINE
    echo: int = ECHO
    protocol: int = PROTOCOL_VERSION

    def check(self) -> Limits:
        """Return ``self`` if every bound is in range.

        Else raise a ``SpecError`` (a ``ValueError``) naming the option (CONF-14).
        """
        for name in ("timeout", "budget"):
            check_positive(getattr(self, name), "CONF-14", f"--{name} (seconds)", error=SpecError)
        for name, least in (("max_line", 1024), ("echo", 20)):
            check_whole(getattr(self, name), "CONF-14", f"--{name.replace('_', '-')}", low=least)
        if self.protocol not in (1, PROTOCOL_VERSION):
            raise ValueError(f"--protocol must be 1 or {PROTOCOL_VERSION}, got {self.protocol!r}")
        return self


@dataclass
class Result:
    """The verdict on one vector.

    ``status`` is ``pass``, ``fail`` (a wrong answer), ``error`` (a crash, a
    hang, a reply that breaks the protocol, or a malformed vector) or
    ``skip``; ``required`` is False for a vector of an optional variant
    (VEC-7).  ``path`` is the JSON path of the fault, in the reply or in the
    vector file.
    """

    #: The vector's family (for a malformed file, the first part of its path).
    family: str
    #: The vector's id, or None when none could be read from a malformed vector.
    vector_id: str | None
    #: The vector file, relative to the vector directory.
    file: str
    #: ``pass``, ``fail``, ``error`` or ``skip``.
    status: str
    #: False for a vector of an optional variant, one citing a MAY clause (VEC-7).
    required: bool = True
    #: Why the vector did not pass (a failure, an error or a skip reason); empty on a pass.
    message: str = ""
    #: The JSON path of the fault, in the reply or in the vector file; empty if none.
    path: str = ""
    #: Seconds the vector took to run (0 for a malformed one, which is not run).
    seconds: float = 0.0
    #: True for a rejection vector, one whose expected result is an error (VEC-6).
    rejection: bool = False
    #: True for a vector of an optional family the implementation does not offer: skipped unsent,
    #: never a failure (CONF-17).
    unsupported: bool = False


@dataclass
class Run:
    """A whole run: the implementation's metadata and one result per vector."""

    #: The implementation's metadata from the handshake reply, its strings cut to ``--echo`` characters;
    #: empty if no handshake succeeded.
    implementation: dict = field(default_factory=dict)
    #: One result per vector, malformed vectors and files first, then the vectors run in family order.
    results: list[Result] = field(default_factory=list)
    #: Seconds the whole run took.
    seconds: float = 0.0
    #: The bounds the run was held to.
    limits: Limits = field(default_factory=Limits)


class _Fail(Exception):
    """A verdict other than pass, raised from deep inside a vector's run."""

    def __init__(self, status: str, message: str, path: str = "") -> None:
        super().__init__(message)
        self.status, self.message, self.path = status, message, path


def _sanitised(implementation: dict, echo: int) -> dict:
    """The handshake metadata with every string cut to ``echo`` characters (CONF-13)."""
    out: dict = {}
    for k, v in list(implementation.items())[:20]:
        if isinstance(v, str):
            out[clip(k, echo)] = clip(v, echo)
        elif k in ("families", "optional_families") and isinstance(v, list):
            out[k] = [clip(f, echo) for f in v[:50] if isinstance(f, str)]
    return out


class Session:
    """A transport with the handshake done, restarted after a fault (CONF-6), within a budget (CONF-5)."""

    def __init__(self, transport, limits: Limits) -> None:
        self.transport = transport
        self.limits = limits
        self.deadline = time.monotonic() + limits.budget
        self.seq = 0
        self.open = False
        self.faults = 0
        self.last_fault = ""
        self.spent = False
        self.families: list | None = None
        #: The optional families the implementation offers (PROTO-12); none under ``--protocol 1``.
        self.optional_families: frozenset = frozenset()
        self.implementation: dict = {}

    def _budget_message(self) -> str:
        return f"not run: the run's budget of {self.limits.budget:g} s (--budget) is spent"

    def _timeout(self) -> float:
        """The smaller of the request timeout and the budget left; a spent budget ends the run."""
        left = self.deadline - time.monotonic()
        if left <= 0:
            self.spent = True
            raise _Fail("error", self._budget_message())
        return min(self.limits.timeout, left)

    def _call(self, message: dict) -> dict | None:
        timeout = self._timeout()
        try:
            return self.transport.request(message, timeout)
        except TransportFault as exc:
            if exc.kind == "timeout" and timeout < self.limits.timeout:
                self.spent = True
                self._fault(str(exc))
                raise _Fail(
                    "error", f"the run's budget of {self.limits.budget:g} s (--budget) ran out during this request"
                ) from None
            raise

    def _handshake(self) -> None:
        self.transport.open()
        version = self.limits.protocol
        start: dict = {"cmd": "start", "version": version}
        if version == PROTOCOL_VERSION:
            start["minor"] = PROTOCOL_MINOR  # PROTO-12: ignored by an adapter of minor version 0
        reply = self._call(start)
        assert reply is not None  # only stop has no reply
        fault = reply_fault(reply, "start_reply")
        if fault is None and reply["version"] != version:
            fault = (
                "$.version",
                f"the runner speaks protocol version {version}, the implementation {reply['version']!r}",
            )
        if fault:
            raise TransportFault(
                "garbage",
                f"bad handshake reply at {clip(fault[0], self.limits.echo)}: {clip(fault[1], self.limits.echo)}",
            )
        declared = reply["implementation"].get("families")
        self.families = list(declared) if isinstance(declared, list) else None
        offered = reply["implementation"].get("optional_families", []) if version == PROTOCOL_VERSION else []
        self.optional_families = frozenset(offered)
        self.implementation = _sanitised(reply["implementation"], self.limits.echo)
        self.open = True

    def ensure(self) -> None:
        """Start the implementation and shake hands, unless that is done (PROTO-2)."""
        if self.spent:
            raise _Fail("error", self._budget_message())
        if self.faults >= MAX_CONSECUTIVE_FAULTS:
            raise _Fail("error", f"not run: {self.faults} faults in a row, last: {self.last_fault}")
        if self.open:
            return
        try:
            self._handshake()
        except TransportFault as exc:
            self._fault(str(exc))
            raise _Fail("error", f"{FAULTS[exc.kind]} during the handshake: {exc.detail}") from None

    def request(self, message: dict) -> dict:
        """Send one request (with a fresh ``seq``) and return its valid reply."""
        self.ensure()
        try:
            self.seq += 1
            reply = self._call({**message, "seq": self.seq})
        except TransportFault as exc:
            self._fault(str(exc))
            raise _Fail("error", f"{FAULTS[exc.kind]}: {exc.detail}") from None
        assert reply is not None  # only stop has no reply
        fault = reply_fault(reply, "reply")
        if fault is None and reply["seq"] != self.seq:
            fault = ("$.seq", f"expected seq {self.seq}, got {reply['seq']}")
        if fault:
            self._fault("garbage reply")
            raise _Fail("error", f"malformed reply: {fault[1]}", fault[0])
        self.faults = 0
        return reply

    def _fault(self, what: str) -> None:
        self.faults += 1
        self.last_fault = clip(what, self.limits.echo)
        self.open = False  # restart before the next request, to resynchronise
        try:
            self.transport.close(grace=0.5)
        except Exception:  # noqa: BLE001 - closing a broken implementation
            pass

    def close(self) -> None:
        """Stop the implementation, and end its process group whether or not it is open (CONF-15)."""
        self.transport.close()
        self.open = False


def _unwrap(reply: dict, clause: str | None = None, protocol: int = PROTOCOL_VERSION) -> dict:
    """The result of a valid reply, or a :class:`_Fail` for a skip, an error, or a wrong rejection.

    With ``clause`` the vector is a rejection: it passes only on an error
    naming exactly that clause (VEC-6, PROTO-11), or on any error under
    protocol 1 (CONF-16).
    """
    if "skipped" in reply:
        raise _Fail("skip", reply["skipped"]["reason"])
    if "error" in reply:
        named = reply["error"].get("clause")
        if clause is not None:
            if named == clause or protocol == 1:
                return {}
            said = f"names {named!r}" if named is not None else "names no clause"
            raise _Fail(
                "fail",
                f"the input must be rejected citing {clause}, but the error {said}: {reply['error']['message']}",
                "$.error.clause",
            )
        raise _Fail(
            "fail",
            "the implementation replied with an error: " + reply["error"]["message"] + (f" [{named}]" if named else ""),
            "$.error",
        )
    if clause is not None:
        raise _Fail(
            "fail", f"this input must be rejected with an error citing {clause}, but a result was returned", "$.result"
        )
    return reply["result"]


def _run_core(session: Session, vector: dict) -> None:
    message = {"cmd": "run", "vector": {k: vector[k] for k in ("id", "family", "operation", "input")}}
    expected = vector["expected"]
    clause = expected["error"]["clause"] if "error" in expected else None
    result = _unwrap(session.request(message), clause, session.limits.protocol)
    if "output" in expected:
        diff = compare_output(expected["output"], result, vector["compare"])
        if diff:
            raise _Fail("fail", diff[1], diff[0])


def _run_learner(session: Session, vector: dict) -> None:
    """Replay a learner vector (PROTO-8, PROTO-9), with the ``set_gamma`` events and rejections of VEC-20."""
    x, expected = vector["input"], vector["expected"]
    agent = vector["id"]
    actions = x["actions"]
    create = {"cmd": "create", "agent": agent, "learner": x["learner"], "config": x["config"], "actions": actions}
    if "error" in expected:  # a rejected configuration: nothing else is sent (VEC-20)
        _unwrap(session.request(create), expected["error"]["clause"], session.limits.protocol)
        return
    steps = expected["output"]["steps"]
    rejected = {r["event"]: r["clause"] for r in expected["output"].get("rejected", [])}
    _unwrap(session.request(create))
    k = 0
    for i, event in enumerate(x["trace"]):
        where = f"trace[{i}] (step {k})"
        if "observation" not in event:
            if "set_gamma" in event:  # PROTO-13
                request = {"cmd": "set_gamma", "agent": agent, "gamma": event["set_gamma"]}
            else:
                request = {"cmd": "end_episode", "agent": agent, "outcome": event["outcome"], "kind": event.get("kind")}
            try:
                _unwrap(session.request(request), rejected.get(i), session.limits.protocol)
            except _Fail as f:
                raise _Fail(f.status, f"{where}, {request['cmd']}: {f.message}", f.path) from None
            continue
        want = steps[k]
        ask = {"cmd": "policy", "agent": agent, "observation": event["observation"]}
        got = _unwrap(session.request(ask))
        dist = got.get("distribution")
        # Asked twice: the policy must not change the agent (AG-2, PROTO-8).
        again = _unwrap(session.request(ask)).get("distribution")
        if again != dist:
            raise _Fail(
                "fail", f"{where}: asking for the policy again gave {again!r} after {dist!r}", "$.result.distribution"
            )
        diff = first_difference(want["distribution"], dist, vector["compare"], "$.result.distribution")
        if diff:
            raise _Fail("fail", f"{where}: {diff[1]}", diff[0])
        # The runner samples from the reported distribution with the vector's
        # u, by the SEL-7 walk (PROTO-9): no language's generator is involved.
        assert dist is not None  # first_difference refused a missing distribution
        action = sample_walk(dict(zip(actions, dist)), event["u"])
        if action != want["action"]:
            raise _Fail(
                "fail",
                f"{where}: sampled {action!r} where the reference took {want['action']!r}",
                "$.result.distribution",
            )
        _unwrap(session.request({"cmd": "take", "agent": agent, "observation": event["observation"], "action": action}))
        k += 1


def run_suite(
    transport,
    *,
    families: list[str] | None = None,
    vectors_dir: Path | str = VECTOR_DIR,
    timeout: float = DEFAULT_TIMEOUT,
    suite: Suite | None = None,
    limits: Limits | None = None,
) -> Run:
    """Run the selected families against ``transport``; never raises for bad behaviour.

    Parameters
    ----------
    transport : SubprocessTransport or InProcessTransport
    families : list of str, optional
        Only these families (all by default).
    vectors_dir : path
        Where the vector files are.
    timeout : float
        Seconds each request may take (CONF-5); ignored when ``limits`` is given.
    suite : Suite, optional
        Vectors already loaded (then ``vectors_dir`` is not read; ``families``
        still selects).
    limits : Limits, optional
        Every bound of the run (by default :class:`Limits` with ``timeout``).

    Raises
    ------
    ValueError
        If a limit is out of range (CONF-14).
    """
    limits = (limits if limits is not None else Limits(timeout=timeout)).check()
    t0 = time.perf_counter()
    if suite is None:
        suite = load_suite(vectors_dir, families)
    elif families is not None:
        suite = suite.select(families)
    run = Run(limits=limits)
    for p in suite.problems:
        run.results.append(_problem_result(p))
    session = Session(transport, limits)
    try:
        for file, vector in suite.vectors:
            family = vector["family"]
            required = not is_optional(vector)
            res = Result(family, vector["id"], file, "pass", required, rejection="error" in vector["expected"])
            t = time.perf_counter()
            try:
                if family in suite.optional:
                    res.required = False  # until the handshake says the implementation offers it (CONF-18)
                session.ensure()
                declared = session.families
                if family in suite.optional:
                    if family not in session.optional_families:  # CONF-17: skipped unsent, never a failure
                        res.unsupported = True
                        raise _Fail("skip", unsupported_reason(family))
                    res.required = required
                elif declared is not None and family not in declared:
                    raise _Fail("skip", "family not implemented (not in the handshake's families)")
                if vector["operation"] == "run":
                    _run_learner(session, vector)
                else:
                    _run_core(session, vector)
            except _Fail as f:
                res.status, res.message, res.path = f.status, clip(f.message, limits.echo), clip(f.path, limits.echo)
                if f.status == "fail" and f.path.startswith("$.result."):  # a value failure names its vector (CONF-8)
                    res.message += f" [{', '.join(vector['clauses'])}: {vector['description']}]"
            except Exception as exc:  # noqa: BLE001 - a reply the checks did not foresee
                res.status, res.message = "error", clip(f"the runner could not check the reply: {exc!r}", limits.echo)
            res.seconds = time.perf_counter() - t
            run.results.append(res)
    except BaseException:
        # SIGTERM, SIGINT or a runner bug: end the implementation's group now (CONF-15).
        kill = getattr(transport, "kill", None)
        if kill is not None:
            kill()
        raise
    finally:
        session.close()
    run.implementation = session.implementation
    run.seconds = time.perf_counter() - t0
    return run


def unsupported_reason(family: str) -> str:
    """The skip reason of a vector of an optional family the implementation does not offer (CONF-17)."""
    return f"optional family {family} not supported (not in the handshake's optional_families)"


def _problem_result(p: Problem) -> Result:
    family = p.file.split("/")[0] if "/" in p.file else p.file
    return Result(family, p.vector_id, p.file, "error", True, f"malformed vector: {p.message}", p.path)


def _factory(spec: str):
    """The factory named ``module:attribute``, importable from the current directory too."""
    module_name, _, attr = spec.partition(":")
    if not module_name or not attr:
        raise _Usage(f"--python needs MODULE:FACTORY, got {spec!r}")
    if os.getcwd() not in sys.path:
        sys.path.insert(0, os.getcwd())  # as `python -m` would
    try:
        return getattr(importlib.import_module(module_name), attr)
    except (ImportError, AttributeError) as exc:
        raise _Usage(f"cannot load {spec!r}: {exc}") from None


class _Usage(Exception):
    """A usage error: one line on stderr, exit status 2 (CONF-14)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, not argparse's usage block
        raise _Usage(message)


def _number(kind):
    """An argparse type that keeps the text for a one-line error; :meth:`Limits.check` judges the value."""

    def parse(text: str):
        try:
            return kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a {'whole ' if kind is int else ''}number: {text!r}") from None

    return parse


def _on_signal(signum, frame) -> None:
    raise SystemExit(128 + signum)


def main(argv: list[str] | None = None) -> int:
    """``xol conform (--impl COMMAND | --python MODULE:FACTORY) [options]``; returns the exit status (CONF-4)."""
    try:
        return _main(argv)
    except _Usage as exc:
        print(f"xol conform: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # the implementation's group is already ended (run_suite)
        print("xol conform: interrupted", file=sys.stderr)
        return 130


def _main(argv: list[str] | None) -> int:
    parser = _Parser(prog="xol conform", description="Validate an implementation against the conformance vectors.")
    target = parser.add_mutually_exclusive_group(required=True)
    target.add_argument("--impl", metavar="COMMAND", help="run COMMAND as a child process speaking the protocol")
    target.add_argument("--python", metavar="MODULE:FACTORY", help="drive FACTORY() in this process")
    parser.add_argument(
        "--family",
        action="append",
        default=None,
        metavar="NAME",
        help="run only this family (repeat, or comma-separate)",
    )
    parser.add_argument("--vectors", default=str(VECTOR_DIR), metavar="DIR", help="the vector directory")
    parser.add_argument(
        "--timeout",
        type=_number(float),
        default=DEFAULT_TIMEOUT,
        metavar="S",
        help="seconds per request, its write and its reply (default %(default)s)",
    )
    parser.add_argument(
        "--budget",
        type=_number(float),
        default=DEFAULT_BUDGET,
        metavar="S",
        help="seconds for the whole run (default %(default)s)",
    )
    parser.add_argument(
        "--max-line",
        type=_number(int),
        default=MAX_LINE,
        metavar="BYTES",
        help="longest reply line accepted (default %(default)s)",
    )
    parser.add_argument(
        "--echo",
        type=_number(int),
        default=ECHO,
        metavar="CHARS",
        help="characters of the implementation's text kept in messages (default %(default)s)",
    )
    parser.add_argument(
        "--protocol",
        type=_number(int),
        default=PROTOCOL_VERSION,
        metavar="N",
        help="protocol version: %(default)s, or 1 for old adapters (CONF-16)",
    )
    parser.add_argument("--junit", metavar="PATH", help="also write a JUnit XML report")
    parser.add_argument("--json", metavar="PATH", help="also write a JSON report")
    parser.add_argument("--strict", action="store_true", help="a skipped vector or a failed optional one fails the run")
    parser.add_argument(
        "--failures", type=_number(int), default=20, metavar="N", help="list at most N failures (default %(default)s)"
    )
    args = parser.parse_args(argv)
    try:
        limits = Limits(args.timeout, args.budget, args.max_line, args.echo, args.protocol).check()
        check_whole(args.failures, "CONF-14", "--failures")
    except ValueError as exc:
        raise _Usage(str(exc)) from None
    families = None
    if args.family:
        families = [f.strip() for arg in args.family for f in arg.split(",") if f.strip()]
    transport: SubprocessTransport | InProcessTransport
    if args.impl:
        transport = SubprocessTransport(args.impl, max_line=limits.max_line, echo=limits.echo)
    else:
        transport = InProcessTransport(_factory(args.python), max_line=limits.max_line, echo=limits.echo)
    handlers = {}
    if threading.current_thread() is threading.main_thread():  # only the main thread may set handlers
        handlers = {sig: signal.signal(sig, _on_signal) for sig in (signal.SIGTERM, signal.SIGHUP)}
    atexit.register(kill_all)
    try:
        run = run_suite(transport, families=families, vectors_dir=args.vectors, limits=limits)
    finally:
        for sig, old in handlers.items():
            signal.signal(sig, old)
    print(_report.format_table(run, max_failures=args.failures, strict=args.strict))
    if args.junit:
        _report.write_junit(run, args.junit)
    if args.json:
        _report.write_json(run, args.json, strict=args.strict)
    return _report.exit_code(run, strict=args.strict)


def js_example() -> Path:
    """The JavaScript example adapter shipped with the suite."""
    return Path(__file__).resolve().parent / "examples" / "xol_adapter.js"


def run_demo(suite: Suite | None = None) -> int:
    """Run the suite against the reference adapter (and the JS one if ``node`` exists); print the tables.

    ``make demo`` calls this.  Returns 0 if every required vector passed for
    each implementation run.
    """
    code = 0
    suite = load_suite() if suite is None else suite
    runs = [
        ("reference adapter (python -m xol.conformance.adapter)", [sys.executable, "-m", "xol.conformance.adapter"])
    ]
    node = shutil.which("node")
    if node:
        runs.append((f"JavaScript example ({js_example().name})", [node, str(js_example())]))
    else:
        print("node not found: the JavaScript example adapter is not run")
    for title, argv in runs:
        print(f"\n== conformance: {title} ==")
        run = run_suite(SubprocessTransport(argv), suite=suite)
        if speaks_only_protocol_1(run):
            # An adapter written for version 1 (the JavaScript example until
            # it is updated): rerun it under --protocol 1 and say so (CONF-16).
            print("(this adapter speaks protocol version 1: run with --protocol 1)")
            run = run_suite(SubprocessTransport(argv), suite=suite, limits=Limits(protocol=1))
        print(_report.format_table(run))
        code = code or _report.exit_code(run)
    return code


def speaks_only_protocol_1(run: Run) -> bool:
    """Whether every vector failed at a handshake that answered protocol version 1."""
    return (
        bool(run.results)
        and all(
            r.status == "error" and "the implementation 1" in r.message or r.message.startswith("not run:")
            for r in run.results
        )
        and any("the implementation 1" in r.message for r in run.results)
    )


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
