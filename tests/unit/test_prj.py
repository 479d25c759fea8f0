"""PRJ and penalty rules/states on small hand-built graphs (spec §5, §6)."""

import pytest

import xol

xa, xb, ya, yb, za, wa = ("x", "a"), ("x", "b"), ("y", "a"), ("y", "b"), ("z", "a"), ("w", "a")
T = {xa: {"y"}, xb: {"w"}, ya: {"z"}, za: set()}


@pytest.mark.spec("PEN-1", "PEN-2", "PEN-3", "PEN-4", "PRJ-2")
def test_spec_example():
    j = xol.prj(T, penalized={za})
    assert j.rules == {za, ya, xa}
    # x keeps xb (not penalty) so it is safe; w knows no rule (PEN-3)
    assert j.states == {"z", "y"}


@pytest.mark.spec("PEN-2", "PRJ-5")
def test_irrational_rule_makes_x_a_penalty_state():
    j = xol.prj(T, penalized={za}, irrational={xb})
    assert j.states == {"z", "y", "x"}
    assert j.rules == {za, ya, xa}


@pytest.mark.spec("PEN-1")
def test_a_rule_is_penalty_if_any_successor_is_a_penalty_state():
    # xa may lead to the safe w or the trap z: one penalty successor suffices
    j = xol.prj({xa: {"w", "z"}, wa: set(), za: set()}, penalized={za})
    assert xa in j.rules and wa not in j.rules


@pytest.mark.spec("PEN-4")
def test_unclassified_rule_keeps_state_safe():
    # y knows ya (penalty via z) and yb (unclassified, leads nowhere known)
    j = xol.prj({ya: {"z"}, yb: set(), za: set(), xa: {"y"}}, penalized={za})
    assert ya in j.rules
    assert "y" not in j.states
    assert xa not in j.rules


@pytest.mark.spec("PEN-2", "PRJ-2")
def test_all_irrational_state_is_a_penalty_state_without_any_penalty():
    # interpretation I-3: in line with Fig. 2's "no rational rule"
    j = xol.prj({xa: {"y"}, ya: set()}, penalized=set(), irrational={ya})
    # y knows only the irrational ya; then xa leads to y, and x knows only xa
    assert j.rules == {xa}
    assert j.states == {"y", "x"}


@pytest.mark.spec("PRJ-2")
def test_no_penalty_no_irrational_means_nothing_marked():
    j = xol.prj(T, penalized=set())
    assert j.rules == frozenset() and j.states == frozenset()


@pytest.mark.spec("PRJ-3")
def test_penalized_rule_absent_from_transitions_is_known():
    # za is not a key; it is known through `penalized` and leads nowhere
    j = xol.prj({ya: {"z"}}, penalized={za})
    assert j.rules == {za, ya}
    assert j.states == {"z", "y"}


@pytest.mark.spec("PRJ-2")
def test_chain_propagates_through_cycle():
    # x <-> y cycle, y also to trap z; neither x nor y has another way out
    g = {xa: {"y"}, ya: {"x", "z"}, za: set()}
    j = xol.prj(g, penalized={za})
    assert j.rules == {xa, ya, za}
    assert j.states == {"x", "y", "z"}


@pytest.mark.spec("PRJ-2")
def test_cycle_with_an_exit_is_safe():
    # same cycle, but x also knows xb, which leads to the safe w
    g = {xa: {"y"}, xb: {"w"}, ya: {"x", "z"}, za: set()}
    j = xol.prj(g, penalized={za})
    # ya can reach z, y knows only ya, so xa (to y) is a penalty rule too;
    # but x keeps xb, so x is safe and the cycle stops there
    assert j.rules == {xa, ya, za}
    assert j.states == {"z", "y"}


@pytest.mark.spec("PRJ-1")
def test_output_types():
    j = xol.prj(T, penalized=[za])
    assert isinstance(j.rules, frozenset) and isinstance(j.states, frozenset)
