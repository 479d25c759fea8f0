"""The conformance suite's running time against the example adapters.

Figures: wall time of the whole suite against the reference adapter as a
child process and in-process, against the JavaScript example (if ``node``
is on PATH), and of the mutation test (every mutant, in-process).
"""

from __future__ import annotations

import shutil
import sys
import time

from xol.conformance.protocol import InProcessTransport, SubprocessTransport
from xol.conformance.report import exit_code
from xol.conformance.runner import js_example, run_suite
from xol.conformance.vectors import load_suite


def _time(label: str, transport, suite) -> None:
    t0 = time.perf_counter()
    run = run_suite(transport, suite=suite)
    seconds = time.perf_counter() - t0
    counts = {s: sum(r.status == s for r in run.results) for s in ("pass", "fail", "error", "skip")}
    print(f"{label:40s} {seconds:6.2f} s  {counts}  exit {exit_code(run)}")


def main() -> None:
    t0 = time.perf_counter()
    suite = load_suite()
    print(f"{'load and check the vectors':40s} {time.perf_counter() - t0:6.2f} s  {len(suite.vectors)} vectors")
    _time(
        "reference adapter, child process",
        SubprocessTransport([sys.executable, "-m", "xol.conformance.adapter"]),
        suite,
    )
    from xol.conformance.adapter import factory

    _time("reference adapter, in-process", InProcessTransport(factory), suite)
    node = shutil.which("node")
    if node:
        _time("JavaScript example, child process", SubprocessTransport([node, str(js_example())]), suite)
    else:
        print("node not found: JavaScript example not timed")
    try:
        from tests.conformance.mutants import MUTANTS
    except ImportError:
        print("tests/ not importable: mutants not timed")
        return
    t0 = time.perf_counter()
    killed = sum(exit_code(run_suite(InProcessTransport(m.factory), suite=suite)) != 0 for m in MUTANTS)
    print(f"{'all mutants, in-process':40s} {time.perf_counter() - t0:6.2f} s  killed {killed}/{len(MUTANTS)}")


if __name__ == "__main__":
    main()
