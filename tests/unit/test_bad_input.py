"""Bad input raises one documented error class naming clause and value (ERR-1)."""

import pytest

import xol

FUNCS_ON_EPISODES = [
    xol.detour_free_path,
    xol.detours,
    xol.rational_rules,
    lambda e: xol.classify([e]),
    lambda e: xol.prj_episode(e, set()),
]


@pytest.mark.spec("EPI-2", "ERR-1")
@pytest.mark.parametrize("f", FUNCS_ON_EPISODES)
def test_empty_episode(f):
    with pytest.raises(xol.SpecError, match=r"\[EPI-2\].*got \[\]") as info:
        f([])
    assert isinstance(info.value, ValueError)
    assert info.value.clause == "EPI-2"


@pytest.mark.spec("RULE-2", "ERR-1")
@pytest.mark.parametrize("f", FUNCS_ON_EPISODES)
def test_unhashable_state(f):
    with pytest.raises(xol.SpecError, match=r"\[RULE-2\].*\['x'\]"):
        f([(["x"], "a")])


@pytest.mark.spec("RULE-2", "ERR-1")
def test_unhashable_action():
    with pytest.raises(xol.SpecError, match=r"\[RULE-2\]"):
        xol.detours([("x", {"a": 1})])


@pytest.mark.spec("RULE-1", "ERR-1")
@pytest.mark.parametrize("bad", [("x",), ("x", "a", "b"), "xa", ["x", "a"], None, 3])
@pytest.mark.parametrize("f", FUNCS_ON_EPISODES)
def test_rule_not_a_pair(f, bad):
    with pytest.raises(xol.SpecError, match=r"\[RULE-1\]"):
        f([("y", "a"), bad])


@pytest.mark.spec("EPI-1", "ERR-1")
def test_episode_not_a_sequence():
    with pytest.raises(xol.SpecError, match=r"\[EPI-1\]"):
        xol.detours("xa")
    with pytest.raises(xol.SpecError, match=r"\[EPI-1\]"):
        xol.detours(None)


@pytest.mark.spec("PRJ-1", "ERR-1")
@pytest.mark.parametrize(
    "T",
    [[(("x", "a"), {"y"})], {("x", "a"): "y"}, {("x", "a"): 3}, {"xa": {"y"}}, {("x", "a"): [["y"]]}],
)
def test_malformed_transitions(T):
    with pytest.raises(xol.SpecError, match=r"\[(PRJ-1|RULE-1|RULE-2)\]"):
        xol.prj(T, penalized=set())


@pytest.mark.spec("PRJ-1", "ERR-1")
def test_malformed_penalized():
    with pytest.raises(xol.SpecError):
        xol.prj({}, penalized="xa")
    with pytest.raises(xol.SpecError, match=r"\[RULE-1\]"):
        xol.prj({}, penalized=[("x",)])


@pytest.mark.spec("EPI-1", "ERR-1")
@pytest.mark.parametrize("f", FUNCS_ON_EPISODES)
def test_unordered_or_one_pass_episodes_are_refused(f):
    # a set's order changes with the hash seed; a generator is read once
    for bad in ({("x", "a"), ("y", "a")}, {("x", "a"): 1}, (r for r in [("x", "a")])):
        with pytest.raises(xol.SpecError, match=r"\[EPI-1\]"):
            f(bad)


@pytest.mark.spec("RULE-2", "ERR-1")
@pytest.mark.parametrize("f", FUNCS_ON_EPISODES)
def test_nan_state_is_refused(f):
    with pytest.raises(xol.SpecError, match=r"\[RULE-2\].*NaN"):
        f([(float("nan"), "a")])


@pytest.mark.spec("RULE-2", "ERR-1")
def test_nan_successor_is_refused():
    with pytest.raises(xol.SpecError, match=r"\[RULE-2\]"):
        xol.prj({("x", "a"): {float("nan")}}, set())
    with pytest.raises(xol.SpecError, match=r"\[RULE-2\]"):
        xol.prj({(float("nan"), "a"): set()}, set())


@pytest.mark.spec("PRJ-1", "ERR-1")
def test_iterator_successors_are_refused():
    with pytest.raises(xol.SpecError, match=r"\[PRJ-1\]"):
        xol.prj({("x", "a"): (s for s in ["y"])}, set())
    with pytest.raises(xol.SpecError, match=r"\[PRJ-1\]"):
        xol.prj({}, penalized=iter([("x", "a")]))


@pytest.mark.spec("RAT-5", "EPI-2", "ERR-1")
def test_classify_outcomes_checks_penalty_episodes_too():
    with pytest.raises(xol.SpecError, match=r"\[EPI-2\]"):
        xol.classify_outcomes([([], "penalty")])
    with pytest.raises(xol.SpecError, match=r"\[RULE-1\]"):
        xol.classify_outcomes([([["x"]], "penalty")])
    with pytest.raises(xol.SpecError, match=r"\[EPI-1\]"):
        xol.classify_outcomes([[("x", "a")]])
