"""The suite's power: it must fail every deliberately wrong implementation (CONF-12)."""

from __future__ import annotations

import pytest

from xol.conformance import report
from xol.conformance.runner import run_suite

from .helpers import SUITE, in_process
from .mutants import MUTANTS


@pytest.mark.spec("CONF-12")
def test_the_suite_kills_every_mutant():
    assert len(MUTANTS) >= 20
    survivors, score = [], {}
    for m in MUTANTS:
        run = run_suite(in_process(m.factory), suite=SUITE)
        failing = sorted({r.family for r in run.results if r.status in ("fail", "error")})
        score[m.name] = failing
        if report.exit_code(run) == 0:
            survivors.append(f"{m.name} ({m.bug})")
    assert not survivors, f"the suite let {len(survivors)}/{len(MUTANTS)} mutants pass: {survivors}"


@pytest.mark.spec("CONF-12")
def test_mutant_names_are_unique_and_described():
    names = [m.name for m in MUTANTS]
    assert len(names) == len(set(names))
    assert all(m.bug for m in MUTANTS)
