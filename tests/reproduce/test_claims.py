"""The verdict rules and the claims, on hand-made rates (REP-15)."""

import numpy as np
import pytest

from xol.sim.reproduce import Experiment, JobConfig
from xol.sim.reproduce.analysis import Rates, better, combine, early, evaluate_claims, late, no_gain, paired
from xol.sim.reproduce.verdicts import MARGIN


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
    assert better(paired(np.array([10, 12, 11.0]), np.array([10, 11, 12.0]))) == "not supported"  # 0, 1, -1
    assert better(paired(np.array([0, 90, 10.0]), np.array([50, 40, 30.0]))) == "inconclusive"
    assert no_gain(paired(np.array([10, 12, 11.0]), np.array([10, 11, 12.0]))) == "confirmed"
    assert no_gain(paired(np.array([50, 52, 48.0]), np.array([10, 12, 11.0]))) == "not supported"
    one = paired(np.array([50.0]), np.array([10.0]))
    assert (one.low, one.high) == (-100.0, 100.0) and better(one) == "too few seeds"  # one seed decides nothing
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
    noisy = rows([100, 99, 100, 98])  # every seed learns; the differences spread, so they decide (REP-15c)
    s[("improved_parp", 0.8)] = {
        "success": noisy,
        "timeout": np.array([[3, 3, 3, 3], [3, 2, 2, 2], [3, 3, 3, 3], [3, 1, 1, 1.0]]),  # no fall: C5 not supported
        "miss": np.array([[40, 0, 0, 0], [41, 1, 1, 1], [42, 0, 0, 0], [40, 2, 2, 2.0]]),  # falls by about 40 pp
    }
    s[("random", None)] = {"success": rows([10, 12, 11, 9]), "miss": rows([40, 41, 42, 40])}
    claims = {c.id: c for c in evaluate_claims(rates_from(s))}
    assert claims["C1"].verdict == "not supported"  # PAPS learns
    # no better than PAPS on the mean; 4 of 4 seeds learn in both, which four seeds cannot rule below δ (REP-15b)
    assert [p.verdict for p in claims["C2"].rows if p.decides] == ["not supported", "inconclusive"]
    assert claims["C2"].verdict == "inconclusive" and "the metrics disagree" in claims["C2"].note
    assert claims["C3"].verdict == "not supported"
    assert claims["C4"].verdict == "not supported"
    assert claims["C5"].verdict == "not supported"  # the TimeOut rate did not fall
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
    claims = {c.id: c for c in evaluate_claims(r)}
    assert {claims[cid].verdict for cid in ("C1", "C2", "C3", "C4")} == {"not tested"}
    # C5 and C6 read Improved PARP alone: two seeds of zeros have no spread (REP-15c); the first criteria
    # needed the random walk (REP-15d)
    assert (claims["C5"].verdict, claims["C5"].v1, claims["C6"].verdict) == (
        "too few seeds",
        "not tested",
        "too few seeds",
    )
