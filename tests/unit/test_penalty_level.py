"""Penalty level, its counts and the gamma cut (spec §8)."""

from collections import Counter

import pytest

import xol

xa, ya, za = ("x", "a"), ("y", "a"), ("z", "a")


@pytest.mark.spec("PL-1")
def test_eq1_and_zero_case():
    assert xol.penalty_level(3, 4) == 0.75
    assert xol.penalty_level(0, 5) == 0.0
    assert xol.penalty_level(5, 5) == 1.0
    assert xol.penalty_level(0, 0) == 0.0


@pytest.mark.spec("PL-3")
def test_cut_is_strict():
    assert not xol.is_penalty_rule(0.8, 0.8)
    assert xol.is_penalty_rule(0.8000001, 0.8)
    assert not xol.is_penalty_rule(1.0, 1.0)  # gamma = 1: nothing is a penalty rule
    assert xol.is_penalty_rule(1e-9, 0.0)  # gamma = 0: judged once is enough
    assert not xol.is_penalty_rule(0.0, 0.0)


@pytest.mark.spec("PL-2", "ERR-1")
@pytest.mark.parametrize("np_, n", [(-1, 3), (2, -1), (4, 3), (1, 0), (1.5, 3), (True, 3)])
def test_bad_counts(np_, n):
    with pytest.raises(xol.SpecError, match=r"\[PL-2\]"):
        xol.penalty_level(np_, n)


@pytest.mark.spec("PL-4", "ERR-1")
@pytest.mark.parametrize("gamma", [-0.1, 1.01, float("nan"), float("inf"), "0.5"])
def test_bad_gamma(gamma):
    with pytest.raises(xol.SpecError, match=r"\[PL-4\]"):
        xol.check_gamma(gamma)


@pytest.mark.spec("PL-6")
def test_np_grows_by_selections_in_the_episode():
    ep = [xa, ya, xa, ya, za]
    inc = xol.np_increments(ep, judged={xa, za})
    assert inc == Counter({xa: 2, za: 1})


@pytest.mark.spec("PL-7")
def test_once_variant():
    ep = [xa, ya, xa, ya, za]
    assert xol.np_increments(ep, judged={xa, za}, counting="once") == Counter({xa: 1, za: 1})
    with pytest.raises(xol.SpecError, match=r"\[PL-7\]"):
        xol.np_increments(ep, judged={xa}, counting="twice")


@pytest.mark.spec("PL-6", "PL-1")
def test_counting_keeps_pl_in_unit_interval():
    # Simulate the bookkeeping of PL-5/PL-6 over a few episodes by hand:
    # N per selection; Np by selections of judged rules.
    N, Np = Counter(), Counter()
    episodes = [([xa, xa, ya], {xa, ya}), ([xa, za], {za}), ([xa, ya, ya], {xa, ya})]
    for ep, judged in episodes:
        N.update(ep)
        Np.update(xol.np_increments(ep, judged))
    assert (N[xa], Np[xa]) == (4, 3)  # judged in episodes 1 (2 selections) and 3 (1)
    assert xol.penalty_level(Np[xa], N[xa]) == 0.75
    assert xol.penalty_level(Np[ya], N[ya]) == 1.0
    assert xol.penalty_level(Np[za], N[za]) == 1.0


@pytest.mark.spec("PL-6", "ERR-1")
def test_np_increments_checks_its_input():
    with pytest.raises(xol.SpecError, match=r"\[EPI-2\]"):
        xol.np_increments([], set())
    with pytest.raises(xol.SpecError, match=r"\[EPI-1\]"):
        xol.np_increments("xa", set())
    with pytest.raises(xol.SpecError, match=r"\[PL-6\]"):
        xol.np_increments([xa], {za})  # za was not in the episode


@pytest.mark.spec("PL-1", "ERR-1")
@pytest.mark.parametrize("level", [float("nan"), "0.9", 7, -0.1, True])
def test_cut_rejects_bad_levels(level):
    with pytest.raises(xol.SpecError, match=r"\[PL-1\]"):
        xol.is_penalty_rule(level, 0.5)
