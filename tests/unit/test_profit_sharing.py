"""Profit Sharing credits and the rationality condition (spec §10)."""

import pytest

import xol


@pytest.mark.spec("PS-1")
def test_credits_geometric_index0_first():
    assert xol.ps_credits(3, 1.0, 0.5) == [0.25, 0.5, 1.0]
    assert xol.ps_credits(1, 7.0, 0.1) == [7.0]
    assert xol.ps_credits(4, 2.0, 1.0) == [2.0, 2.0, 2.0, 2.0]


@pytest.mark.spec("PS-3")
def test_rationality_worked_example():
    f = xol.ps_credits(3, 1.0, 0.5)
    assert xol.satisfies_rationality(f, 1)  # 0.75 < 1 and 0.25 < 0.5
    assert not xol.satisfies_rationality(f, 2)  # 2 * 0.75 = 1.5 >= 1
    assert xol.satisfies_rationality(f, 0)
    assert xol.satisfies_rationality([5.0], 100)  # nothing to compare


@pytest.mark.spec("PS-3")
def test_equality_is_not_enough():
    # f from the end: 1, 0.5, 0.5 -> i=2: 0.5 < 0.5 fails
    assert not xol.satisfies_rationality([0.5, 0.5, 1.0], 1)


@pytest.mark.spec("PS-4")
@pytest.mark.parametrize("L", [1, 3, 7])
def test_bound_holds_exactly_at_power_of_two_ratios(L):
    # 1/(L+1) is exact in binary for these L, so the credits are exact
    for W in range(1, 40):
        assert xol.satisfies_rationality(xol.ps_credits(W, 1.0, xol.rational_ratio(L)), L)


@pytest.mark.spec("PS-4")
def test_default_ratio_for_m_actions():
    assert xol.rational_ratio(6) == 1 / 7  # the soccer task: M = 7
    assert xol.rational_ratio(0) == 1.0


@pytest.mark.spec("PS-5")
def test_reinforce_adds_each_occurrence():
    xa, ya = ("x", "a"), ("y", "a")
    w = xol.reinforce({xa: 1.0}, [xa, ya, xa], 1.0, 0.5)
    assert w == {xa: 1.0 + 0.25 + 1.0, ya: 0.5}


@pytest.mark.spec("PS-2", "ERR-1")
@pytest.mark.parametrize(
    "args",
    [
        (3, float("nan"), 0.5),
        (3, float("inf"), 0.5),
        (3, 1.0, float("nan")),
        (3, 1.0, 0.0),
        (3, 1.0, 1.5),
        (3, 1.0, -0.5),
        (3, -1.0, 0.5),
        (3, 0.0, 0.5),
    ],
)
def test_bad_reward_or_ratio(args):
    with pytest.raises(xol.SpecError, match=r"\[PS-2\]"):
        xol.ps_credits(*args)


@pytest.mark.spec("EPI-2", "ERR-1")
def test_zero_length_is_an_empty_episode():
    with pytest.raises(xol.SpecError, match=r"\[EPI-2\]"):
        xol.ps_credits(0, 1.0, 0.5)


@pytest.mark.spec("PS-4")
@pytest.mark.parametrize("L", [2, 4, 6, 9])
def test_bound_holds_for_exact_credits(L):
    from fractions import Fraction

    r = Fraction(1, L + 1)
    for W in (1, 2, 10, 30, 60):
        assert xol.satisfies_rationality([r ** (W - 1 - i) for i in range(W)], L)
