"""The paper's Fig. 1 worked examples (§2.1), with values reasoned from the spec."""

import pytest

import xol

xa, xb, ya, yb, za, zb = ("x", "a"), ("x", "b"), ("y", "a"), ("y", "b"), ("z", "a"), ("z", "b")
E1 = [xb, xa, ya, za, yb]
E2 = [xa, za, yb]


@pytest.mark.spec("EPI-1", "DET-1", "DET-2", "DET-3")
def test_e1_path():
    # states x x y z y: last x is 1; the state after 1 is y, last at 4 = end
    assert xol.detour_free_path(E1) == [1, 4]


@pytest.mark.spec("DET-4", "DET-5")
def test_e1_detours_are_the_papers_two():
    assert xol.detours(E1) == [(0, 1), (2, 4)]  # (xb) and (ya.za)
    states = [s for s, _ in E1]
    for i, j in xol.detours(E1):
        assert states[i] == states[j]


@pytest.mark.spec("RAT-1")
def test_e1_rational_rules():
    assert xol.rational_rules(E1) == {xa, yb}


@pytest.mark.spec("DET-1", "DET-3", "DET-4")
def test_e2_has_no_detour():
    assert xol.detour_free_path(E2) == [0, 1, 2]
    assert xol.detours(E2) == []


@pytest.mark.spec("RAT-2", "RAT-3")
def test_after_e1_then_e2():
    c1 = xol.classify([E1])
    assert c1.rational == {xa, yb} and c1.irrational == {xb, ya, za}
    c2 = xol.classify([E1, E2])
    assert c2.rational == {xa, yb, za}  # za changes to a rational rule
    assert c2.irrational == {xb, ya}


@pytest.mark.spec("RAT-2")
def test_rational_stays_rational_whatever_follows():
    # E1 makes xa rational; a later episode that has xa only on a detour
    # (x x: first xa is skipped) must not undo it.
    later = [xa, xb, yb]
    assert xa not in xol.rational_rules(later)
    assert xa in xol.classify([E1, later]).rational


@pytest.mark.spec("RAT-4")
def test_rules_in_no_reward_episode_are_unclassified():
    c = xol.classify([E1, E2])
    assert xol.rule_class(zb, c) == "unclassified"
    assert xol.rule_class(za, c) == "rational"
    assert xol.rule_class(xb, c) == "irrational"
    assert xol.classify([]) == xol.Classification()


@pytest.mark.spec("DET-1", "DET-2", "DET-4")
def test_overlapping_loops_keep_x_w_y():
    # x->y->x->w->y->reward: the path is x.w.y (positions 2, 3, 4) although
    # the y..y loop (1..4) spans it (interpretation I-1).
    ep = [("x", 1), ("y", 2), ("x", 3), ("w", 4), ("y", 5)]
    assert xol.detour_free_path(ep) == [2, 3, 4]
    assert xol.detours(ep) == [(0, 2)]
    assert xol.rational_rules(ep) == {("x", 3), ("w", 4), ("y", 5)}


@pytest.mark.spec("DET-3", "RAT-1")
def test_single_rule_episode():
    assert xol.detour_free_path([xa]) == [0]
    assert xol.detours([xa]) == []
    assert xol.rational_rules([xa]) == {xa}


@pytest.mark.spec("RAT-1")
def test_a_rule_on_a_detour_and_on_the_path_is_rational():
    # xa at 0 is skipped (x recurs at 2), xa at 2 is on the path.
    ep = [xa, ya, xa, yb]
    assert xol.detour_free_path(ep) == [2, 3]
    assert xol.rational_rules(ep) == {xa, yb}


HISTORY = [xb, xa, ya, za, yb, "reward", xa, za, yb, "reward"]


@pytest.mark.spec("EPI-1", "EPI-3")
def test_fig1b_selections_make_two_episodes():
    assert xol.split_episodes(HISTORY) == [(tuple(E1), "reward"), (tuple(E2), "reward")]


@pytest.mark.spec("EPI-3")
def test_episode_starts_empty_after_a_penalty():
    h = [xb, xa, "penalty", xa, za, yb, "reward", ya]
    # the penalty-ended xb.xa is not glued to the next episode; the trailing
    # ya has no outcome yet and forms no episode
    assert xol.split_episodes(h) == [((xb, xa), "penalty"), ((xa, za, yb), "reward")]


@pytest.mark.spec("EPI-2", "ERR-1")
def test_outcome_with_no_rule_is_an_empty_episode():
    with pytest.raises(xol.SpecError, match=r"\[EPI-2\]"):
        xol.split_episodes([xa, "reward", "penalty"])


@pytest.mark.spec("RAT-5")
def test_penalty_episode_classifies_nothing():
    # E1 ended in a penalty would make nothing rational or irrational
    assert xol.classify_outcomes([(E1, "penalty")]) == xol.Classification()
    c = xol.classify_outcomes([(E1, "penalty"), (E2, "reward")])
    assert c == xol.classify([E2])
    assert xb not in c.irrational  # xb appeared only in the penalty episode


@pytest.mark.spec("EPI-1", "ERR-1")
def test_unknown_outcome():
    with pytest.raises(xol.SpecError, match=r"\[EPI-1\]"):
        xol.classify_outcomes([(E1, "win")])
