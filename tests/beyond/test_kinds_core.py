"""The pure parts of penalty kinds (spec/beyond.md KIND-2, KIND-4, KIND-5): hand-worked cases and properties."""

from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from xol import penalty_avoiding_policy
from xol.errors import ConfigError
from xol.kinds import check_kinds, is_penalty_rule_of_kinds, kind_gammas, kinds_policy, lexicographic_ranks

ACTS = ["a", "b", "c", "d"]
levels_st = st.sampled_from([0.0, 0.25, 0.5, 1 / 3, 0.6, 1.0])
level_maps = st.dictionaries(st.sampled_from(ACTS), levels_st)


@pytest.mark.spec("KIND-2")
def test_kinds_and_their_gammas_are_checked():
    assert check_kinds(("miss", 3)) == ("miss", 3)
    for bad in ((), "miss", None, ("a", "a"), (None,), (True,), ({"x": 1},), {"miss": 1}, [([], [])]):
        with pytest.raises(ConfigError) as info:
            check_kinds(bad)
        assert info.value.clause == "KIND-2"
    assert kind_gammas(0.5, ("a", "b")) == (0.5, 0.5)
    assert kind_gammas({"b": 0, "a": 1}, ("a", "b")) == (1.0, 0.0)
    for bad in ({"a": 0.5}, {"a": 0.5, "b": 0.5, "c": 0.5}, {"a": 1.5, "b": 0.5}, 2, "0.5", None):
        with pytest.raises(ConfigError):
            kind_gammas(bad, ("a", "b"))


@pytest.mark.spec("KIND-4")
def test_a_rule_is_a_penalty_rule_if_it_is_one_for_any_kind():
    assert not is_penalty_rule_of_kinds([0.5, 0.5], [0.5, 0.5])  # PL > gamma, strictly (PL-3)
    assert is_penalty_rule_of_kinds([0.0, 0.51], [0.9, 0.5])
    assert is_penalty_rule_of_kinds([0.91, 0.0], [0.9, 0.5])


@pytest.mark.spec("KIND-5")
def test_the_fallback_is_lexicographic_by_importance():
    # Worked by hand: a=(0.3, 0), b=(0, 0.6), c=(0, 0.6): b and c tie in the important kind and the next.
    lv = [{"a": 0.3}, {"b": 0.6, "c": 0.6}]
    assert kinds_policy(["a", "b", "c"], [], {}, lv, [0.0, 0.0]) == {"a": 0.0, "b": 0.5, "c": 0.5}
    # Reversed importance: the minor kind's 0.6 now weighs first, so a (0 in it) wins.
    assert kinds_policy(["a", "b", "c"], [], {}, lv[::-1], [0.0, 0.0]) == {"a": 1.0, "b": 0.0, "c": 0.0}
    # Ties in the first kind are broken by the second.
    assert kinds_policy(["a", "b"], [], {}, [{"a": 0.5, "b": 0.5}, {"a": 0.2, "b": 0.1}], [0.0, 0.0]) == {
        "a": 0.0,
        "b": 1.0,
    }


@pytest.mark.spec("KIND-4")
def test_candidates_are_rational_rules_that_are_no_kinds_penalty_rule():
    # b is rational but over the second kind's cut; a is the only candidate, whatever its weight.
    lv = [{"a": 0.1, "b": 0.0}, {"a": 0.0, "b": 0.7}]
    assert kinds_policy(["a", "b", "c"], ["a", "b"], {"a": 1.0, "b": 9.0}, lv, [0.5, 0.5]) == {
        "a": 1.0,
        "b": 0.0,
        "c": 0.0,
    }


@pytest.mark.spec("KIND-5")
@given(st.lists(level_maps, min_size=1, max_size=3))
def test_the_ranks_are_a_total_order_that_agrees_with_the_tuples(levels):
    ranks = lexicographic_ranks(ACTS, levels)
    vec = {a: tuple(Fraction(lv.get(a, 0.0)) for lv in levels) for a in ACTS}
    for x in ACTS:
        for y in ACTS:
            assert (ranks[x] < ranks[y]) == (vec[x] < vec[y])
            assert (ranks[x] == ranks[y]) == (vec[x] == vec[y])
    assert min(ranks.values()) == 0


@pytest.mark.spec("KIND-1", "KIND-5")
@given(
    level_maps,
    st.sampled_from([0.0, 0.3, 0.5, 0.8, 1.0]),
    st.lists(st.sampled_from(ACTS), unique=True),
    st.dictionaries(st.sampled_from(ACTS), st.sampled_from([0.0, 1.0, 2.5])),
    st.sampled_from(["ps", "rpm"]),
)
def test_one_kind_is_the_papers_policy(levels, gamma, rational, weights, mode):
    penalty = [a for a in ACTS if levels.get(a, 0.0) > gamma]
    assert kinds_policy(ACTS, rational, weights, [levels], [gamma], mode=mode) == penalty_avoiding_policy(
        ACTS, rational, penalty, weights, levels, mode=mode
    )
