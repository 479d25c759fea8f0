"""Improved PARP with penalty kinds and a γ that changes (spec/beyond.md KIND-*, GAM-1..GAM-3).

Expected values are reasoned from the clauses: see each test's comment.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from xol import ImprovedPARP, ImprovedPARPConfig
from xol.errors import ConfigError, SpecError

OBS = ["x", "y", "z"]
ACTS = ["a", "b", "c"]
# A world drawn by hypothesis: each (observation, action) leads to an observation or ends the episode.
ends = st.sampled_from(["x", "y", "z", "reward", "penalty:p", "penalty:q"])
worlds = st.fixed_dictionaries({(o, a): ends for o in OBS for a in ACTS})


def drive(agent, world, episodes, *, kind_of=lambda k: k, schedule=None, limit=12):
    """Run ``episodes`` episodes from "x"; a step cap ends an episode in a penalty of kind "q"."""
    actions = []
    for t in range(episodes):
        if schedule is not None:
            agent.set_gamma(schedule(t))
        obs = "x"
        for _ in range(limit):
            a = agent.act(obs)
            actions.append(a)
            nxt = world[(obs, a)]
            if nxt == "reward":
                agent.end_episode("reward")
                break
            if nxt.startswith("penalty"):
                agent.end_episode("penalty", kind=kind_of(nxt.split(":")[1]))
                break
            obs = nxt
        else:
            agent.end_episode("penalty", kind=kind_of("q"))
    return actions


def two_kind_world(order, *, seed, episodes=2000, merged=False):
    """The issue's world: one state; action 0 -> important penalty w.p. 0.3, action 1 -> minor w.p. 0.6."""
    rng = np.random.default_rng([7, seed])
    cfg = ImprovedPARPConfig(gamma=0.0) if merged else ImprovedPARPConfig(gamma=0.0, kinds=order)
    ag = ImprovedPARP([0, 1], cfg, seed=seed)
    chosen = []
    for _ in range(episodes):
        a = ag.act("s")
        chosen.append(a)
        if rng.random() < (0.3 if a == 0 else 0.6):
            ag.end_episode("penalty", kind=None if merged else ("important" if a == 0 else "minor"))
        else:
            ag.end_episode("reward")
    return float(np.mean(np.array(chosen[-500:]) == 1))


@pytest.mark.spec("KIND-4", "KIND-5")
@pytest.mark.parametrize("seed", range(6))
def test_the_two_kind_world_follows_the_order_of_importance(seed):
    # With gamma 0 both rules become penalty rules (each meets its kind's penalty sooner or later, and
    # Np never falls back to 0).  Action 1 never meets the important kind, so its PL_important stays 0
    # and the lexicographic fallback (KIND-5) takes it; reversed, action 0's PL_minor stays 0.
    assert two_kind_world(("important", "minor"), seed=seed) >= 0.9
    assert two_kind_world(("minor", "important"), seed=seed) <= 0.1


@pytest.mark.spec("KIND-1")
def test_the_two_kind_world_merged_into_one_kind_mostly_settles_on_action_0():
    # One kind: the fallback takes the least PL, 0.3 (action 0) against 0.6 (action 1) once both are
    # estimated.  The fallback is greedy, so an action whose estimate is frozen high after an unlucky
    # start is not tried again: a seed may settle on action 1 (spec/beyond.md, worked example).  Most
    # seeds settle on action 0.
    settled_on_0 = [two_kind_world(None, seed=s, merged=True) <= 0.1 for s in range(12)]
    assert sum(settled_on_0) >= 7


@pytest.mark.spec("KIND-1", "KIND-4", "KIND-5")
@settings(max_examples=40, deadline=None)
@given(worlds, st.integers(0, 3), st.sampled_from([0.0, 0.5, 0.8, 1.0]), st.sampled_from(["selections", "once"]))
def test_kinds_with_the_same_outcomes_reduce_to_the_one_kind_learner(world, seed, gamma, counting):
    # Every penalty is given the most important kind ("p"); the other kind never grows, so its PL is 0:
    # the penalty rules, the candidates and the lexicographic fallback are the one-kind learner's.
    one = ImprovedPARP(ACTS, ImprovedPARPConfig(gamma=gamma, counting=counting), seed=seed)
    two = ImprovedPARP(ACTS, ImprovedPARPConfig(gamma=gamma, counting=counting, kinds=("p", "q")), seed=seed)
    a1 = drive(one, world, 30, kind_of=lambda k: None)
    a2 = drive(two, world, 30, kind_of=lambda k: "p")
    assert a1 == a2
    for o in OBS:
        assert one.policy(o) == two.policy(o)
    assert np.array_equal(one.n, two.n) and np.array_equal(one.n_penalty, two.n_penalty_0)
    assert not two.n_penalty_1.any()


@pytest.mark.spec("KIND-3")
@settings(max_examples=30, deadline=None)
@given(worlds, st.integers(0, 3))
def test_a_penalty_grows_its_own_kinds_count_only(world, seed):
    ag = ImprovedPARP(ACTS, ImprovedPARPConfig(gamma=0.5, kinds=("p", "q")), seed=seed)
    drive(ag, world, 20, kind_of=lambda k: "p")
    before_q = ag.n_penalty_1.copy()
    assert not before_q.any()  # no penalty of kind q was given
    # N of a rule bounds each kind's Np (Np_k counts selections in judged episodes, PL_k <= 1).
    assert (ag.n_penalty_0 <= ag.n).all()


@pytest.mark.spec("KIND-3")
def test_a_penalty_without_a_known_kind_is_refused_and_changes_nothing():
    ag = ImprovedPARP(ACTS, ImprovedPARPConfig(kinds=("miss", "timeout")), seed=0)
    ag.act("x")
    for bad in (None, "short_pass"):
        with pytest.raises(SpecError) as info:
            ag.end_episode("penalty", kind=bad)
        assert info.value.clause == "KIND-3"
    assert len(ag.episode) == 1 and not ag.n_penalty_0.any() and not ag.n_penalty_1.any()
    ag.end_episode("penalty", kind="timeout")
    assert ag.penalty_level("x", ag.episode[0][1] if ag.episode else "a", kind="miss") == 0.0


@pytest.mark.spec("KIND-2")
def test_the_configuration_refuses_bad_kinds_and_gammas():
    ImprovedPARPConfig(kinds=("miss", "timeout"), gamma={"miss": 0.2, "timeout": 0.9})
    for bad in (
        dict(kinds=("miss",), gamma={"timeout": 0.5}),
        dict(kinds=(), gamma=0.5),
        dict(kinds="miss", gamma=0.5),
        dict(kinds=("miss", "miss")),
        dict(gamma={"miss": 0.5}),
        dict(kinds=("miss",), gamma=1.5),
    ):
        with pytest.raises(ConfigError):
            ImprovedPARPConfig(**bad)


@pytest.mark.spec("KIND-6", "KIND-7")
def test_memory_lists_one_np_table_per_kind_and_levels_are_per_kind():
    ag = ImprovedPARP(["a", "b"], ImprovedPARPConfig(gamma=0.5, kinds=("miss", "timeout")), seed=0, observations=4)
    tables = ag.memory()["tables"]
    assert {"n_penalty[miss]", "n_penalty[timeout]", "n", "weights", "cls"} <= set(tables)
    assert "n_penalty" not in tables
    # 4 observations x 2 actions: float64 weight, int32 N, int8 class and two int32 Np = 21 bytes a rule.
    assert sum(tables[t]["bytes"] for t in tables if t != "index") >= 8 * 21
    ag.take(0, "a")
    ag.end_episode("penalty", kind="timeout")  # the one rule is judged: Np_timeout = N = 1
    assert ag.penalty_level(0, "a", kind="timeout") == 1.0
    assert ag.penalty_level(0, "a", kind="miss") == 0.0
    with pytest.raises(SpecError) as info:
        ag.penalty_level(0, "a")
    assert info.value.clause == "KIND-7"
    plain = ImprovedPARP(["a"], seed=0)
    plain.take("x", "a")
    with pytest.raises(SpecError):
        plain.penalty_level("x", "a", kind="miss")


@pytest.mark.spec("GAM-1", "GAM-2")
@settings(max_examples=40, deadline=None)
@given(worlds, st.integers(0, 3), st.sampled_from([0.0, 0.3, 0.8]), st.sampled_from([0.1, 0.5, 1.0]), st.booleans())
def test_set_gamma_changes_the_policy_as_a_fresh_cut_would_and_no_count(world, seed, g1, g2, kinds):
    cfg = ImprovedPARPConfig(gamma=g1, kinds=("p", "q") if kinds else None)
    ag = ImprovedPARP(ACTS, cfg, seed=seed)
    drive(ag, world, 25, kind_of=(lambda k: k) if kinds else (lambda k: None))
    tables = {name: t.copy() for name, t in ag._tables()}
    state = ag.rng.bit_generator.state
    ag.set_gamma(g2)
    assert all(np.array_equal(t, dict(ag._tables())[name]) for name, t in tables.items())  # GAM-2: no count
    assert ag.rng.bit_generator.state == state
    fresh = ImprovedPARP(ACTS, cfg.replace(gamma=g2), seed=seed)
    rows = sorted((r, o) for o in OBS if (r := ag.index.row(o, create=False)) is not None)
    for _, o in rows:  # the same observation rows, in the same order, then the same tables
        fresh.index.row(o)
    fresh._ensure(ag._capacity)
    for name in ag.TABLES:
        setattr(fresh, name, getattr(ag, name).copy())
    fresh.tables_changed()
    assert [ag.policy(o) for o in OBS] == [fresh.policy(o) for o in OBS]


@pytest.mark.spec("GAM-1")
def test_set_gamma_refuses_a_bad_value_and_keeps_the_cut():
    ag = ImprovedPARP(["a", "b"], ImprovedPARPConfig(gamma=0.8), seed=0)
    for bad in (1.5, -0.1, "0.5", None, {"miss": 0.5}):
        with pytest.raises(ConfigError) as info:
            ag.set_gamma(bad)
        assert info.value.clause == "GAM-1"
    assert ag.gamma == 0.8
    kinds = ImprovedPARP(["a"], ImprovedPARPConfig(kinds=("m", "t")), seed=0)
    kinds.set_gamma({"m": 0.1, "t": 0.9})
    assert kinds.gammas == (0.1, 0.9)
    with pytest.raises(ConfigError):
        kinds.set_gamma({"m": 0.1})


@pytest.mark.spec("GAM-2", "GAM-3")
def test_a_cut_set_mid_episode_rules_the_next_decision_and_the_judgment():
    # x.a was penalised once in two selections: PL = 1/2.  With gamma 0.8 it is no penalty rule and,
    # being rational, it is the only candidate; set to 0.4 it becomes one, and the untried b (PL 0) is
    # the least level: the policy turns at once (GAM-2).
    ag = ImprovedPARP(["a", "b"], ImprovedPARPConfig(gamma=0.8), seed=0)
    ag.take("x", "a")
    ag.end_episode("reward")
    ag.take("x", "a")
    ag.end_episode("penalty")
    assert ag.penalty_level("x", "a") == 0.5
    assert ag.policy("x") == {"a": 1.0, "b": 0.0}
    ag.set_gamma(0.4)
    assert ag.policy("x") == {"a": 0.0, "b": 1.0}
    ag.set_gamma(0.8)
    assert ag.policy("x") == {"a": 1.0, "b": 0.0}
