"""``xol conform``: run the vectors against an implementation and report.

The runner loads the vectors, opens the implementation (a child process,
``--impl "COMMAND"``, or a Python factory, ``--python module:factory``),
shakes hands, sends one request per core vector and one per learner step,
compares every reply with the vector and prints a pass/fail table per
family.  A crash, a hang past the timeout or a garbled reply fails that
vector only: the implementation is restarted and the run goes on; after
:data:`MAX_CONSECUTIVE_FAULTS` faults in a row the rest is reported as not
run.  Spec: ``spec/conformance.md`` section *Runner* (CONF-*).
"""

from __future__ import annotations

import argparse
import importlib
import os
import shutil
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from . import report as _report
from .compare import compare_output, first_difference
from .operations import sample_walk
from .protocol import PROTOCOL_VERSION, InProcessTransport, SubprocessTransport, TransportFault, reply_fault
from .vectors import VECTOR_DIR, Problem, Suite, is_optional, load_suite

__all__ = ["Result", "Run", "run_suite", "main", "run_demo", "MAX_CONSECUTIVE_FAULTS", "DEFAULT_TIMEOUT"]

DEFAULT_TIMEOUT = 10.0
MAX_CONSECUTIVE_FAULTS = 5
STATUSES = ("pass", "fail", "error", "skip")
#: How each kind of transport fault is reported.
FAULTS = {
    "crashed": "the implementation crashed",
    "timeout": "the implementation hung (timeout)",
    "garbage": "the implementation wrote garbage",
}


@dataclass
class Result:
    """The verdict on one vector.

    ``status`` is ``pass``, ``fail`` (a wrong answer), ``error`` (a crash, a
    hang, a reply that breaks the protocol, or a malformed vector) or
    ``skip``; ``required`` is False for a vector of an optional variant
    (VEC-7).  ``path`` is the JSON path of the fault, in the reply or in the
    vector file.
    """

    family: str
    vector_id: str | None
    file: str
    status: str
    required: bool = True
    message: str = ""
    path: str = ""
    seconds: float = 0.0


@dataclass
class Run:
    """A whole run: the implementation's metadata and one result per vector."""

    implementation: dict = field(default_factory=dict)
    results: list[Result] = field(default_factory=list)
    seconds: float = 0.0


class _Fail(Exception):
    """A verdict other than pass, raised from deep inside a vector's run."""

    def __init__(self, status: str, message: str, path: str = "") -> None:
        super().__init__(message)
        self.status, self.message, self.path = status, message, path


class Session:
    """A transport with the handshake done, restarted after a fault (CONF-6)."""

    def __init__(self, transport, timeout: float) -> None:
        self.transport = transport
        self.timeout = timeout
        self.seq = 0
        self.open = False
        self.faults = 0
        self.last_fault = ""
        self.implementation: dict = {}

    def _handshake(self) -> None:
        self.transport.open()
        reply = self.transport.request({"cmd": "start", "version": PROTOCOL_VERSION}, self.timeout)
        fault = reply_fault(reply, "start_reply")
        if fault:
            raise TransportFault("garbage", f"bad handshake reply at {fault[0]}: {fault[1]}")
        self.implementation = reply["implementation"]
        self.open = True

    def ensure(self) -> None:
        """Start the implementation and shake hands, unless that is done (PROTO-2)."""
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
            reply = self.transport.request({**message, "seq": self.seq}, self.timeout)
        except TransportFault as exc:
            self._fault(str(exc))
            raise _Fail("error", f"{FAULTS[exc.kind]}: {exc.detail}") from None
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
        self.last_fault = what
        self.open = False  # restart before the next request, to resynchronise
        try:
            self.transport.close(grace=0.5)
        except Exception:  # noqa: BLE001 - closing a broken implementation
            pass

    def close(self) -> None:
        if self.open:
            self.transport.close()
            self.open = False


def _unwrap(reply: dict, expect_error: bool = False) -> dict:
    if "skipped" in reply:
        raise _Fail("skip", reply["skipped"]["reason"])
    if "error" in reply:
        if expect_error:
            return {}
        clause = reply["error"].get("clause")
        raise _Fail("fail", "the implementation replied with an error: " + reply["error"]["message"] + (f" [{clause}]" if clause else ""), "$.error")
    if expect_error:
        raise _Fail("fail", "this input must be rejected with an error, but a result was returned", "$.result")
    return reply["result"]


def _run_core(session: Session, vector: dict) -> None:
    message = {"cmd": "run", "vector": {k: vector[k] for k in ("id", "family", "operation", "input")}}
    expected = vector["expected"]
    result = _unwrap(session.request(message), expect_error="error" in expected)
    if "output" in expected:
        diff = compare_output(expected["output"], result, vector["compare"])
        if diff:
            raise _Fail("fail", diff[1], diff[0])


def _run_learner(session: Session, vector: dict) -> None:
    x, steps = vector["input"], vector["expected"]["output"]["steps"]
    agent = vector["id"]
    actions = x["actions"]
    _unwrap(session.request({"cmd": "create", "agent": agent, "learner": x["learner"], "config": x["config"], "actions": actions}))
    k = 0
    for i, event in enumerate(x["trace"]):
        where = f"trace[{i}] (step {k})"
        if "observation" not in event:
            _unwrap(session.request({"cmd": "end_episode", "agent": agent, "outcome": event["outcome"], "kind": event.get("kind")}))
            continue
        want = steps[k]
        ask = {"cmd": "policy", "agent": agent, "observation": event["observation"]}
        got = _unwrap(session.request(ask))
        dist = got.get("distribution")
        # Asked twice: the policy must not change the agent (AG-2, PROTO-8).
        again = _unwrap(session.request(ask)).get("distribution")
        if again != dist:
            raise _Fail("fail", f"{where}: asking for the policy again gave {again!r} after {dist!r}", "$.result.distribution")
        diff = first_difference(want["distribution"], dist, vector["compare"], "$.result.distribution")
        if diff:
            raise _Fail("fail", f"{where}: {diff[1]}", diff[0])
        # The runner samples from the reported distribution with the vector's
        # u, by the SEL-7 walk (PROTO-9): no language's generator is involved.
        action = sample_walk(dict(zip(actions, dist)), event["u"])
        if action != want["action"]:
            raise _Fail("fail", f"{where}: sampled {action!r} where the reference took {want['action']!r}", "$.result.distribution")
        _unwrap(session.request({"cmd": "take", "agent": agent, "observation": event["observation"], "action": action}))
        k += 1


def run_suite(
    transport,
    *,
    families: list[str] | None = None,
    vectors_dir: Path | str = VECTOR_DIR,
    timeout: float = DEFAULT_TIMEOUT,
    suite: Suite | None = None,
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
        Seconds each request may take (CONF-5).
    suite : Suite, optional
        Vectors already loaded (then ``vectors_dir`` is not read; ``families``
        still selects).
    """
    t0 = time.perf_counter()
    if suite is None:
        suite = load_suite(vectors_dir, families)
    elif families is not None:
        suite = Suite([fv for fv in suite.vectors if fv[1]["family"] in families],
                      [p for p in suite.problems if p.file.split("/")[0] in families])
    run = Run()
    for p in suite.problems:
        run.results.append(_problem_result(p))
    session = Session(transport, timeout)
    try:
        for file, vector in suite.vectors:
            required = not is_optional(vector)
            res = Result(vector["family"], vector["id"], file, "pass", required)
            t = time.perf_counter()
            try:
                session.ensure()
                declared = session.implementation.get("families")
                if declared is not None and vector["family"] not in declared:
                    raise _Fail("skip", "family not implemented (not in the handshake's families)")
                if vector["family"].startswith("learner_"):
                    _run_learner(session, vector)
                else:
                    _run_core(session, vector)
            except _Fail as f:
                res.status, res.message, res.path = f.status, f.message, f.path
            except Exception as exc:  # noqa: BLE001 - a reply the checks did not foresee
                res.status, res.message = "error", f"the runner could not check the reply: {exc!r}"
            res.seconds = time.perf_counter() - t
            run.results.append(res)
    finally:
        session.close()
    run.implementation = session.implementation
    run.seconds = time.perf_counter() - t0
    return run


def _problem_result(p: Problem) -> Result:
    family = p.file.split("/")[0] if "/" in p.file else p.file
    return Result(family, p.vector_id, p.file, "error", True, f"malformed vector: {p.message}", p.path)


def _factory(spec: str):
    """The factory named ``module:attribute``, importable from the current directory too."""
    module_name, _, attr = spec.partition(":")
    if not module_name or not attr:
        raise SystemExit(f"xol conform: --python needs MODULE:FACTORY, got {spec!r}")
    if os.getcwd() not in sys.path:
        sys.path.insert(0, os.getcwd())  # as `python -m` would
    try:
        return getattr(importlib.import_module(module_name), attr)
    except (ImportError, AttributeError) as exc:
        raise SystemExit(f"xol conform: cannot load {spec!r}: {exc}") from None


def main(argv: list[str] | None = None) -> int:
    """``xol conform (--impl COMMAND | --python MODULE:FACTORY) [options]``."""
    parser = argparse.ArgumentParser(prog="xol conform", description="Validate an implementation against the conformance vectors.")
    target = parser.add_mutually_exclusive_group(required=True)
    target.add_argument("--impl", metavar="COMMAND", help="run COMMAND as a child process speaking the protocol")
    target.add_argument("--python", metavar="MODULE:FACTORY", help="drive FACTORY() in this process")
    parser.add_argument("--family", action="append", default=None, metavar="NAME", help="run only this family (repeat, or comma-separate)")
    parser.add_argument("--vectors", default=str(VECTOR_DIR), metavar="DIR", help="the vector directory")
    parser.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT, metavar="S", help="seconds per request (default %(default)s)")
    parser.add_argument("--junit", metavar="PATH", help="also write a JUnit XML report")
    parser.add_argument("--json", metavar="PATH", help="also write a JSON report")
    parser.add_argument("--strict", action="store_true", help="a skipped vector fails the run")
    parser.add_argument("--failures", type=int, default=20, metavar="N", help="list at most N failures (default %(default)s)")
    args = parser.parse_args(argv)
    families = None
    if args.family:
        families = [f.strip() for arg in args.family for f in arg.split(",") if f.strip()]
    transport = SubprocessTransport(args.impl) if args.impl else InProcessTransport(_factory(args.python))
    run = run_suite(transport, families=families, vectors_dir=args.vectors, timeout=args.timeout)
    print(_report.format_table(run, max_failures=args.failures))
    if args.junit:
        _report.write_junit(run, args.junit)
    if args.json:
        _report.write_json(run, args.json)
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
    runs = [("reference adapter (python -m xol.conformance.adapter)", [sys.executable, "-m", "xol.conformance.adapter"])]
    node = shutil.which("node")
    if node:
        runs.append((f"JavaScript example ({js_example().name})", [node, str(js_example())]))
    else:
        print("node not found: the JavaScript example adapter is not run")
    for title, argv in runs:
        print(f"\n== conformance: {title} ==")
        run = run_suite(SubprocessTransport(argv), suite=suite)
        print(_report.format_table(run))
        code = code or _report.exit_code(run)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
