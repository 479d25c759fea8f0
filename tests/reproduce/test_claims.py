"""The verdict rules and the claims, on hand-made rates (REP-15)."""

import math

import numpy as np
import pytest

from xol.sim.reproduce import Experiment, JobConfig
from xol.sim.reproduce.analysis import MARGIN, Rates, better, combine, early, evaluate_claims, late, no_gain, paired


def rates_from(arms: dict, blocks=4, seeds=(0, 1, 2, 3), gammas=(0.5, 0.8, 1.0)) -> Rates:
    """A Rates object whose success/timeout/miss arrays are given per arm (one row per seed)."""
    exp = Experiment(
        "hand", ("improved_parp", "paps", "q_learning", "random"), gammas, seeds, JobConfig(trials=100 * blocks)
    )
    values = {}
    for arm in exp.arms():
        given = arms.get(arm, {})
        values[arm] = {
            r: np.asarray(given.get(r, np.zeros((len(seeds), blocks))), float)
            for r in ("success", "timeout", "miss", "short_pass")
        }
    return Rates(exp, seeds, values, {})


def rows(v, blocks=4):
    return np.tile(np.asarray(v, float)[:, None], (1, blocks))


@pytest.mark.spec("REP-15")
def test_verdict_rules():
    assert better(paired(np.array([50, 52, 48.0]), np.array([10, 12, 11.0]))) == "confirmed"
    assert better(paired(np.array([10, 11, 12.0]), np.array([10, 11, 12.0]))) == "not supported"  # equal
    assert better(paired(np.array([0, 90, 10.0]), np.array([50, 40, 30.0]))) == "inconclusive"
    assert no_gain(paired(np.array([10, 11, 12.0]), np.array([10, 11, 12.0]))) == "confirmed"
    assert no_gain(paired(np.array([50, 52, 48.0]), np.array([10, 12, 11.0]))) == "not supported"
    one = paired(np.array([50.0]), np.array([10.0]))
    assert math.isinf(one.high) and better(one) == "inconclusive"  # one seed decides nothing
    assert combine(["confirmed", "confirmed"]) == "confirmed"
    assert combine(["confirmed", "not supported", "inconclusive"]) == "not supported"
    assert combine(["confirmed", "inconclusive"]) == "inconclusive"
    assert MARGIN == 5.0


@pytest.mark.spec("REP-15")
def test_late_and_early_blocks():
    a = np.array([[0, 10, 20, 30, 40, 50, 60, 70.0]])
    assert late(a).tolist() == [65.0]  # last ceil(8/4) = 2 blocks
    assert early(a).tolist() == [15.0]  # first ceil(8/2) = 4 blocks


@pytest.mark.spec("REP-15")
def test_the_papers_story_is_confirmed_when_the_numbers_tell_it():
    s = {
        ("improved_parp", 0.5): {"success": rows([40, 42, 38, 41])},
        ("improved_parp", 0.8): {
            "success": rows([80, 82, 78, 81]),
            "timeout": rows([5, 4, 6, 5]),
            "miss": rows([15, 14, 16, 14]),
        },
        ("improved_parp", 1.0): {"success": rows([50, 52, 48, 49])},
        ("paps", None): {"success": rows([1, 2, 1, 0])},
        ("q_learning", None): {"success": rows([20, 22, 19, 21])},
        ("random", None): {
            "success": rows([1, 1, 2, 1]),
            "timeout": rows([80, 82, 79, 81]),
            "miss": rows([15, 16, 14, 15]),
        },
    }
    verdicts = {c.id: c.verdict for c in evaluate_claims(rates_from(s))}
    assert verdicts == dict.fromkeys(["C1", "C2", "C3", "C4", "C5", "C6"], "confirmed")


@pytest.mark.spec("REP-15")
def test_claims_the_numbers_contradict_are_not_supported():
    same = rows([100, 100, 100, 100])
    s = {
        arm: {"success": same}
        for arm in [
            ("improved_parp", 0.5),
            ("improved_parp", 0.8),
            ("improved_parp", 1.0),
            ("paps", None),
            ("q_learning", None),
        ]
    }
    s[("random", None)] = {"success": rows([10, 12, 11, 9]), "miss": rows([40, 41, 42, 40])}
    claims = {c.id: c for c in evaluate_claims(rates_from(s))}
    assert claims["C1"].verdict == "not supported"  # PAPS learns
    assert claims["C2"].verdict == "not supported"  # no better than PAPS
    assert claims["C3"].verdict == "not supported"
    assert claims["C4"].verdict == "not supported"
    assert claims["C6"].verdict == "not supported"  # the miss rate fell
    assert "0.6" in claims["C3"].note  # gammas not in the sweep are named


@pytest.mark.spec("REP-15")
def test_claims_without_their_arms_are_not_tested():
    exp = Experiment("x", ("improved_parp",), (0.8,), (0, 1), JobConfig(trials=200))
    r = Rates(
        exp,
        (0, 1),
        {("improved_parp", 0.8): {k: np.zeros((2, 2)) for k in ("success", "timeout", "miss", "short_pass")}},
        {},
    )
    assert {c.verdict for c in evaluate_claims(r)} == {"not tested"}
