"""The suite's power: it must fail every deliberately wrong implementation (CONF-12)."""

from __future__ import annotations

import pytest

from xol.conformance import report
from xol.conformance.runner import run_suite

from .helpers import SUITE, in_process
from .mutants import MUTANTS

_RUNS: dict = {}


def _run(m):
    """The suite's run against mutant ``m``, made once for the tests of this module."""
    if m.name not in _RUNS:
        _RUNS[m.name] = run_suite(in_process(m.factory), suite=SUITE)
    return _RUNS[m.name]


@pytest.mark.spec("CONF-12", "VEC-15")
def test_the_suite_kills_every_mutant():
    """Each mutant must fail the run by a wrong answer; a crash would kill it for the wrong reason.

    A wrong answer is one that fails the run without ``--strict``: in a
    required vector, or in an optional variant's vector the implementation
    answered (VEC-7), as a mutant of an optional variant must be caught.

    And no misreading hangs on one random draw (VEC-15): each mutant is
    caught by a hand-worked vector, or by at least two generated ones.
    """
    assert len(MUTANTS) >= 39
    hand = {v["id"] for _, v in SUITE.vectors if v["generator"]["name"] == "hand"}
    survivors, crashed, thin = [], [], []
    for m in MUTANTS:
        run = _run(m)
        caught = [r.vector_id for r in run.results if r.status == "fail" and report.fails_run(r)]
        if report.exit_code(run) == 0:
            survivors.append(f"{m.name} ({m.bug})")
        elif not any(r.status == "fail" for r in run.results):
            errors = sorted({r.message for r in run.results if r.status == "error"})[:2]
            crashed.append(f"{m.name}: {errors}")
        elif not hand & set(caught) and len(caught) < 2:
            thin.append(f"{m.name}: only {caught}")
    assert not survivors, f"the suite let {len(survivors)}/{len(MUTANTS)} mutants pass: {survivors}"
    assert not crashed, f"mutants that only crashed (fix the mutant, it no longer models its bug): {crashed}"
    assert not thin, f"misreadings caught by a single generated vector: add a hand-worked one: {thin}"


@pytest.mark.spec("CONF-12")
def test_mutant_names_are_unique_and_described():
    names = [m.name for m in MUTANTS]
    assert len(names) == len(set(names))
    assert all(m.bug for m in MUTANTS)


def _matches(vector_id: str, killers) -> bool:
    return any(vector_id == k or (k.endswith("-") and vector_id.startswith(k)) for k in killers)


@pytest.mark.spec("CONF-12", "VEC-15", "CONF-11")
def test_each_new_mutant_is_caught_by_its_own_vectors_only():
    """A mutant that names its killers (issue 30) fails one of them, and no other vector that fails the run (VEC-7).

    So the vectors written for a misreading are what catches it: without
    them the suite would let it pass.
    """
    named = [m for m in MUTANTS if m.killers]
    assert len(named) >= 25
    ids = {v["id"] for _, v in SUITE.vectors}
    wrong = []
    for m in named:
        assert any(_matches(i, m.killers) for i in ids), f"{m.name}: no vector matches {m.killers}"
        caught = {r.vector_id for r in _run(m).results if r.status == "fail" and report.fails_run(r)}
        if not any(_matches(i, m.killers) for i in caught):
            wrong.append(f"{m.name}: not caught by {m.killers} (caught by {sorted(caught)[:3]})")
        elif others := sorted(i for i in caught if not _matches(i, m.killers)):
            wrong.append(f"{m.name}: also caught by {others[:3]}")
    assert not wrong
