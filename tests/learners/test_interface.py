"""The agent interface (AG-*), checked for every learner."""

import dataclasses
import math

import numpy as np
import pytest

import xol
from tests.learners.strategies_learners import LEARNERS, state_of
from xol.agent import Outcome

pytestmark = pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
ACTS = ["a", "b", "c"]


def drive(agent, steps=60, seed=7):
    """A small random world over states 0..4: act, and end an episode now and then."""
    rng = np.random.default_rng(seed)
    s, actions = 0, []
    for t in range(steps):
        actions.append(agent.act(s))
        s = int(rng.integers(5))
        if t % 7 == 6:
            agent.end_episode("reward" if rng.random() < 0.5 else "penalty")
    return actions


@pytest.mark.spec("AG-2", "SEL-6")
def test_policy_is_a_full_distribution_and_pure(cls):
    ag = cls(ACTS, seed=0)
    drive(ag)
    ag.take(0, "b")  # an episode under way
    for s in range(6):  # 5 is never seen
        before, size = state_of(ag), ag.memory()
        p = ag.policy(s)
        assert list(p) == ACTS
        assert all(v >= 0 for v in p.values()) and math.isclose(sum(p.values()), 1.0)
        p["a"] = -1.0  # the caller's copy: changing it changes nothing in the agent
        assert state_of(ag) == before and ag.memory() == size and ag.policy(s)["a"] >= 0


@pytest.mark.spec("AG-3", "SEL-7")
def test_act_samples_policy_with_the_agents_generator_then_takes(cls):
    a1, a2 = cls(ACTS, seed=3), cls(ACTS, seed=3)
    rng = np.random.default_rng(3)  # a2 is driven from outside with the same stream
    a2.rng = rng
    for t in range(40):
        s = t % 4
        p = a2.policy(s)
        chosen = a1.act(s)
        b = xol.sample(p, rng)
        a2.take(s, b)
        assert chosen == b and p[chosen] > 0
        if t % 5 == 4:
            a1.end_episode("penalty" if t % 10 == 4 else "reward")
            a2.end_episode("penalty" if t % 10 == 4 else "reward")
    assert a1.memory() == a2.memory() and state_of(a1)[:3] == state_of(a2)[:3]
    a3, a4 = cls(ACTS, seed=9), cls(ACTS, seed=9)
    for t in range(40):
        assert a3.act(t % 3) == a4.act_spec(t % 3)
        if t % 6 == 5:
            a3.end_episode("reward")
            a4.end_episode("reward")


@pytest.mark.spec("AG-4")
def test_take_rejects_an_action_outside_the_set(cls):
    ag = cls(ACTS, seed=0)
    with pytest.raises(xol.ObservationError, match="AG-4"):
        ag.take("x", "z")
    with pytest.raises(xol.ObservationError, match="AG-4"):
        ag.take("x", ["a"])


@pytest.mark.spec("AG-5", "EPI-3", "EPI-2")
def test_end_episode_outcomes_and_no_episode_under_way(cls):
    ag = cls(ACTS, seed=0)
    with pytest.raises(xol.SpecError, match="AG-5"):
        ag.end_episode("reward")
    ag.take("x", "a")
    with pytest.raises(xol.SpecError, match="AG-5"):
        ag.end_episode("draw")
    ag.end_episode(Outcome.PENALTY, kind="timeout")
    assert ag.episode == () and ag.last_kind == "timeout"
    with pytest.raises(xol.SpecError, match="AG-5"):
        ag.end_episode("penalty")  # the episode already ended
    ag.take("x", "b")
    assert ag.episode == (("x", "b"),)
    ag.end_episode("reward")


@pytest.mark.spec("AG-1")
def test_reset_episode_discards_the_unfinished_episode(cls):
    a1, a2 = cls(ACTS, seed=0), cls(ACTS, seed=0)
    a1.take("x", "a")
    a1.take("y", "b")
    a1.reset_episode()
    assert a1.episode == ()
    for ag in (a1, a2):
        ag.take("y", "c")
        ag.end_episode("reward")
    for s in ("x", "y"):
        assert a1.policy(s) == a2.policy(s)


@pytest.mark.spec("AG-6")
def test_memory_reports_entries_bytes_rules_and_tables(cls):
    ag = cls(ACTS, seed=0)
    drive(ag)
    m = ag.memory()
    assert set(m) == {"entries", "bytes", "rules", "tables"}
    assert m["entries"] == sum(t["entries"] for t in m["tables"].values())
    assert m["bytes"] == sum(t["bytes"] for t in m["tables"].values())
    assert m["rules"] >= 5 * len(ACTS)  # five observations were seen
    assert all(isinstance(v, int) and v >= 0 for v in (m["entries"], m["bytes"], m["rules"]))


@pytest.mark.spec("AG-7")
def test_same_seed_same_actions_and_generator_accepted(cls):
    assert drive(cls(ACTS, seed=11)) == drive(cls(ACTS, seed=11))
    assert drive(cls(ACTS, seed=np.random.default_rng(11))) == drive(cls(ACTS, seed=11))
    with pytest.raises(xol.ConfigError, match="AG-7"):
        cls(ACTS, seed=1.5)


@pytest.mark.spec("AG-8")
def test_declared_observation_space(cls):
    ag = cls(3, seed=0, observations=4)
    ag.act(3)
    ag.act(np.int64(2))
    for bad in (4, -1, "x", 1.0, True):
        with pytest.raises(xol.ObservationError, match="AG-8"):
            ag.act(bad)
        with pytest.raises(xol.ObservationError, match="AG-8"):
            ag.policy(bad)
    named = cls(3, seed=0, observations=["x", ("y", 1)])
    named.act(("y", 1))
    with pytest.raises(xol.ObservationError, match="AG-8"):
        named.take("z", 0)
    free = cls(3, seed=0)
    for s in ["x", 0, ("t", 2), frozenset({1})]:
        free.act(s)
    with pytest.raises(xol.ObservationError):
        free.act(["unhashable"])


@pytest.mark.spec("AG-9")
def test_config_is_frozen_with_defaults(cls):
    cfg = cls.Config()
    assert dataclasses.is_dataclass(cfg)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.x = 1
    assert cls(2, seed=0).config == cfg
    with pytest.raises(xol.ConfigError, match="AG-9"):
        cls(2, config=object(), seed=0)
    for f in dataclasses.fields(cfg):
        assert f.name in (cls.Config.__doc__ or "") or f.name in (xol.agent.CreditConfig.__doc__ or "")


@pytest.mark.spec("AG-10", "SEL-1")
def test_bad_action_sets(cls):
    for bad in ([], 0, ["a", "a"], {"a", "b"}, "ab"):
        with pytest.raises(xol.SpecError, match="SEL-1"):
            cls(bad, seed=0)


@pytest.mark.spec("AG-11")
def test_tables_are_introspectable(cls):
    ag = cls(ACTS, seed=0)
    ag.take("x", "b")
    ag.end_episode("reward")
    row, ai = ag.rule("x", "b")
    assert ag.index.observation(row) == "x" and ag.actions[ai] == "b"
    for name, table in ag._tables():
        assert getattr(ag, name) is table or name in ("leads_to", "live")
