"""The suite's power: it must fail every deliberately wrong implementation (CONF-12)."""

from __future__ import annotations

import pytest

from xol.conformance import report
from xol.conformance.runner import run_suite

from .helpers import SUITE, in_process
from .mutants import MUTANTS


@pytest.mark.spec("CONF-12")
def test_the_suite_kills_every_mutant():
    """Each mutant must fail the run by a wrong answer; a crash would kill it for the wrong reason."""
    assert len(MUTANTS) >= 20
    survivors, crashed = [], []
    for m in MUTANTS:
        run = run_suite(in_process(m.factory), suite=SUITE)
        if report.exit_code(run) == 0:
            survivors.append(f"{m.name} ({m.bug})")
        elif not any(r.status == "fail" for r in run.results):
            errors = sorted({r.message for r in run.results if r.status == "error"})[:2]
            crashed.append(f"{m.name}: {errors}")
    assert not survivors, f"the suite let {len(survivors)}/{len(MUTANTS)} mutants pass: {survivors}"
    assert not crashed, f"mutants that only crashed (fix the mutant, it no longer models its bug): {crashed}"


@pytest.mark.spec("CONF-12")
def test_mutant_names_are_unique_and_described():
    names = [m.name for m in MUTANTS]
    assert len(names) == len(set(names))
    assert all(m.bug for m in MUTANTS)
