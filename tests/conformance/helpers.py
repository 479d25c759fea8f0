"""Shared helpers of the conformance tests: the loaded suite and transports."""

from __future__ import annotations

import sys
from pathlib import Path

from xol.conformance.protocol import InProcessTransport, SubprocessTransport
from xol.conformance.vectors import load_suite

ROOT = Path(__file__).resolve().parents[2]
SUITE = load_suite()


def faulty_process(mode: str, target: str | None = None) -> SubprocessTransport:
    """A child process running :mod:`tests.conformance.faulty` in ``mode``."""
    argv = [sys.executable, "-m", "tests.conformance.faulty", mode] + ([target] if target else [])
    return SubprocessTransport(argv, cwd=str(ROOT))


def reference_process() -> SubprocessTransport:
    """The reference adapter as a child process."""
    return SubprocessTransport([sys.executable, "-m", "xol.conformance.adapter"])


def by_id(run) -> dict:
    """The results of a run keyed by vector id."""
    return {r.vector_id: r for r in run.results}


def in_process(factory) -> InProcessTransport:
    return InProcessTransport(factory)
