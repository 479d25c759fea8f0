"""Bad input raises one documented error class naming clause and value (ERR-1)."""

import pytest

import xol

FUNCS_ON_EPISODES = [xol.detour_free_path, xol.detours, xol.rational_rules, lambda e: xol.classify([e]), lambda e: xol.prj_episode(e, set())]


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
