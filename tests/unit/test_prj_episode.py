"""PRJ[episode] on hand-built episodes (spec §7)."""

import pytest

import xol

wa, xa, xb, ya, yb, za = ("w", "a"), ("x", "a"), ("x", "b"), ("y", "a"), ("y", "b"), ("z", "a")
EP = [wa, xa, ya, za]


@pytest.mark.spec("PRJE-1", "PRJE-2", "PRJE-3")
def test_spec_example():
    assert xol.prj_episode(EP, known_rules={xb, *EP}) == {za, ya, xa}


@pytest.mark.spec("PRJE-3")
def test_irrational_known_rule_lets_the_judgment_reach_further():
    assert xol.prj_episode(EP, known_rules={xb, *EP}, irrational={xb}) == {za, ya, xa, wa}


@pytest.mark.spec("PRJE-3")
def test_prior_penalty_rule_counts_at_its_state():
    # xb is already a penalty rule (PL > gamma): x has no safe rule left
    assert xol.prj_episode(EP, known_rules={xb, *EP}, penalty_rules={xb}) == {za, ya, xa, wa}


@pytest.mark.spec("PRJE-4")
def test_prior_penalty_rule_outside_the_judgment_is_not_returned():
    # yb is a prior penalty rule at y but not in the episode: never returned;
    # xb is known and safe, so wa and the rules before x are not judged.
    out = xol.prj_episode(EP, known_rules={xb, yb, *EP}, penalty_rules={yb})
    assert out == {za, ya, xa}
    assert yb not in out


@pytest.mark.spec("PRJE-4")
def test_prior_penalty_rule_in_episode_not_judged_by_it():
    # wa is a prior penalty rule, but w's successor x is safe here
    out = xol.prj_episode(EP, known_rules={xb, *EP}, penalty_rules={wa})
    assert wa not in out


@pytest.mark.spec("PRJE-1")
def test_single_rule_episode_judges_its_rule():
    assert xol.prj_episode([za], known_rules={za}) == {za}


@pytest.mark.spec("PRJE-2")
def test_only_this_episodes_transitions():
    # A known rule yb that (elsewhere) might lead anywhere counts only as a
    # rule known at y; since yb is not a penalty rule, y is safe.
    assert xol.prj_episode([xa, ya, za], known_rules={xa, ya, za, yb}) == {ya, za}


@pytest.mark.spec("PRJE-2", "PRJE-3")
def test_loop_in_episode():
    # x y x z: x leads to y and (later) to z; y only back to x
    ep = [xa, ya, xb, za]
    # z penalty state -> xb judged; x knows xa, xb: xa not penalty yet;
    # y knows ya leading to x (not penalty state) -> safe
    assert xol.prj_episode(ep, known_rules=set(ep)) == {za, xb}
