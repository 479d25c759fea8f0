"""Action selection: candidates, roulette, least penalty level, sampling (spec §9)."""

import numpy as np
import pytest

import xol

ACTS = ["a", "b", "c"]


@pytest.mark.spec("SEL-2", "SEL-3", "SEL-6")
def test_roulette_over_rational_non_penalty_only():
    d = xol.penalty_avoiding_policy(
        ACTS, rational={"a", "b", "c"}, penalty={"c"}, weights={"a": 1, "b": 3, "c": 100}, levels={}
    )
    assert d == {"a": 0.25, "b": 0.75, "c": 0.0}
    assert list(d) == ACTS


@pytest.mark.spec("SEL-2")
def test_unclassified_and_irrational_are_never_candidates():
    # only "a" is rational; b (weight 9) is not, so it gets nothing
    d = xol.penalty_avoiding_policy(ACTS, rational={"a"}, penalty=set(), weights={"a": 1e-9, "b": 9}, levels={})
    assert d == {"a": 1.0, "b": 0.0, "c": 0.0}


@pytest.mark.spec("SEL-3")
def test_all_zero_weights_uniform_over_candidates():
    d = xol.penalty_avoiding_policy(ACTS, rational={"a", "c"}, penalty=set(), weights={}, levels={})
    assert d == {"a": 0.5, "b": 0.0, "c": 0.5}


@pytest.mark.spec("SEL-4")
def test_rpm_mode_uniform_over_candidates():
    d = xol.penalty_avoiding_policy(
        ACTS, rational={"a", "b"}, penalty=set(), weights={"a": 1, "b": 3}, levels={}, mode="rpm"
    )
    assert d == {"a": 0.5, "b": 0.5, "c": 0.0}


@pytest.mark.spec("SEL-5", "PL-1")
def test_no_candidate_least_level_and_unselected_is_zero():
    d = xol.penalty_avoiding_policy(
        ACTS, rational={"a", "b"}, penalty={"a", "b"}, weights={"a": 5}, levels={"a": 0.9, "b": 0.95}
    )
    assert d == {"a": 0.0, "b": 0.0, "c": 1.0}


@pytest.mark.spec("SEL-5")
def test_ties_are_uniform_not_first():
    d = xol.penalty_avoiding_policy(
        ACTS, rational=set(), penalty=set(), weights={}, levels={"a": 0.5, "b": 0.2, "c": 0.2}
    )
    assert d == {"a": 0.0, "b": 0.5, "c": 0.5}
    d0 = xol.penalty_avoiding_policy(ACTS, rational=set(), penalty=set(), weights={}, levels={})
    assert d0 == {a: pytest.approx(1 / 3) for a in ACTS}


@pytest.mark.spec("SEL-7")
def test_sampling_walks_cumulative_in_order():
    dist = {"a": 0.25, "b": 0.0, "c": 0.75}
    for seed in range(50):
        u = np.random.default_rng(seed).random()
        expected = "a" if u < 0.25 else "c"
        assert xol.sample(dist, np.random.default_rng(seed)) == expected


@pytest.mark.spec("SEL-7")
def test_sampling_never_returns_zero_probability():
    dist = {"a": 0.0, "b": 1.0, "c": 0.0}
    rng = np.random.default_rng(0)
    assert {xol.sample(dist, rng) for _ in range(200)} == {"b"}


@pytest.mark.spec("SEL-7", "ERR-1")
def test_sampling_needs_a_generator():
    with pytest.raises(xol.SpecError, match=r"\[SEL-7\]"):
        xol.sample({"a": 1.0}, np.random.RandomState(0))
    with pytest.raises(xol.SpecError, match=r"\[SEL-7\]"):
        xol.sample({"a": 0.0}, np.random.default_rng(0))


@pytest.mark.spec("SEL-1", "ERR-1")
@pytest.mark.parametrize("acts", [[], ["a", "a"], {"a", "b"}, "ab"])
def test_bad_action_sets(acts):
    with pytest.raises(xol.SpecError, match=r"\[SEL-1\]"):
        xol.penalty_avoiding_policy(acts, set(), set(), {}, {})


@pytest.mark.spec("SEL-3", "ERR-1")
@pytest.mark.parametrize("w", [-1.0, float("nan"), float("inf")])
def test_bad_weights(w):
    with pytest.raises(xol.SpecError, match=r"\[SEL-3\]"):
        xol.roulette({"a": w, "b": 1.0})


@pytest.mark.spec("SEL-5", "ERR-1")
@pytest.mark.parametrize("level", [float("nan"), "0.5", -3, True, 1.5])
def test_bad_levels(level):
    with pytest.raises(xol.SpecError, match=r"\[SEL-5\]"):
        xol.penalty_avoiding_policy(ACTS, set(), set(), {}, {"a": level})


@pytest.mark.spec("SEL-5")
def test_levels_compared_exactly():
    from fractions import Fraction

    d = xol.penalty_avoiding_policy(["a", "b"], set(), set(), {}, {"a": Fraction(1, 3), "b": 1 / 3})
    # the float 1/3 is a little less than one third
    assert d == {"a": 0.0, "b": 1.0}


@pytest.mark.spec("SEL-2", "ERR-1")
@pytest.mark.parametrize("bad", ["ab", iter(["a"])])
def test_action_subsets_must_be_collections(bad):
    with pytest.raises(xol.SpecError, match=r"\[SEL-2\]"):
        xol.penalty_avoiding_policy(["a", "b", "ab"], bad, set(), {}, {})


@pytest.mark.spec("SEL-7", "ERR-1")
@pytest.mark.parametrize(
    "dist", [{"a": 0.1, "b": 0.1}, {"a": float("nan"), "b": 1.0}, {"a": -0.5, "b": 1.5}, [("a", 1.0)], {"a": "1"}]
)
def test_sampling_rejects_bad_distributions(dist):
    with pytest.raises(xol.SpecError, match=r"\[SEL-7\]"):
        xol.sample(dist, np.random.default_rng(0))


@pytest.mark.spec("SEL-3", "SEL-5", "ERR-1")
def test_roulette_and_least_need_mappings():
    with pytest.raises(xol.SpecError, match=r"\[SEL-3\]"):
        xol.roulette([("a", 1.0)])
    with pytest.raises(xol.SpecError, match=r"\[SEL-5\]"):
        xol.least([("a", 1.0)])
    with pytest.raises(xol.SpecError, match=r"\[SEL-5\]"):
        xol.least({"a": float("nan"), "b": 0.5})


@pytest.mark.spec("RULE-2", "ERR-1")
def test_nan_action_is_refused():
    with pytest.raises(xol.SpecError, match=r"\[RULE-2\].*NaN"):
        xol.penalty_avoiding_policy(["a", float("nan")], set(), set(), {}, {})
