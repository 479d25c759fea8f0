"""Profit Sharing, RPM, Q-learning and the random agent on hand-built episodes (PSL-*, RPM-*, QL-*, RND-*)."""

import math

import pytest

import xol

ACTS = ["a", "b", "c"]


@pytest.mark.spec("PSL-1", "PSL-2", "PS-4", "PS-5")
def test_profit_sharing_roulette_over_rational_ratio_credits():
    ps = xol.ProfitSharing(ACTS, seed=0)
    assert ps.ratio == 1 / 3  # L = M - 1 = 2
    assert ps.policy("x") == {"a": 1 / 3, "b": 1 / 3, "c": 1 / 3}
    ps.take("x", "a")
    ps.take("y", "b")
    ps.end_episode("reward")
    # credits from the end: y.b gets R = 1, x.a gets R / 3
    assert ps.weights[ps.rule("x", "a")] == 1 / 3 and ps.weights[ps.rule("y", "b")] == 1.0
    assert ps.policy("x") == {"a": 1.0, "b": 0.0, "c": 0.0}
    ps.take("x", "b")
    ps.end_episode("reward")
    assert ps.policy("x") == {"a": 0.25, "b": 0.75, "c": 0.0}


@pytest.mark.spec("PSL-2")
def test_profit_sharing_configured_reward_and_ratio():
    ps = xol.ProfitSharing(ACTS, xol.ProfitSharingConfig(reward=10.0, ratio=0.5), seed=0)
    for s in "xyz":
        ps.take(s, "c")
    ps.end_episode("reward")
    assert [ps.weights[ps.rule(s, "c")] for s in "xyz"] == xol.ps_credits(3, 10.0, 0.5) == [2.5, 5.0, 10.0]
    ps2 = xol.ProfitSharing(ACTS, xol.ProfitSharingConfig(competing=1), seed=0)
    assert ps2.ratio == 0.5


@pytest.mark.spec("PSL-3")
def test_profit_sharing_ignores_penalties():
    ps = xol.ProfitSharing(ACTS, seed=0)
    ps.take("x", "a")
    ps.end_episode("reward")
    before = ps.weights.copy()
    ps.take("x", "a")
    ps.take("x", "b")
    ps.end_episode("penalty")
    assert (ps.weights[: before.shape[0]] == before).all()


@pytest.mark.spec("RPM-1", "RPM-2", "RPM-3")
def test_rpm_uniform_over_rational_rules():
    rpm = xol.RPM(ACTS, seed=0)
    # x.a x.b y.c: the path jumps to the last x, so x.a is a detour (DET-1)
    for r in [("x", "a"), ("x", "b"), ("y", "c")]:
        rpm.take(*r)
    rpm.end_episode("reward")
    assert rpm.policy("x") == {"a": 0.0, "b": 1.0, "c": 0.0}
    assert rpm.policy("z") == {a: 1 / 3 for a in ACTS}  # RPM-2
    rpm.take("x", "c")
    rpm.end_episode("reward")
    assert rpm.policy("x") == {"a": 0.0, "b": 0.5, "c": 0.5}
    rpm.take("y", "a")
    rpm.end_episode("penalty")  # RAT-5: classifies nothing
    assert rpm.policy("y") == {"a": 0.0, "b": 0.0, "c": 1.0}


@pytest.mark.spec("QL-2", "QL-3")
def test_q_learning_updates_by_hand():
    cfg = xol.QLearningConfig(alpha=0.5, discount=0.9, epsilon=0.0)
    q = xol.QLearning(["a", "b"], cfg, seed=0)
    for _ in range(2):
        q.take("x", "a")
        q.take("y", "b")
        q.end_episode("reward")
    # 1st: Q(x,a) += .5 (0 + .9*0 - 0) = 0; Q(y,b) = .5.  2nd: Q(x,a) = .5*.9*.5 = .225; Q(y,b) = .75
    assert math.isclose(q.q[q.rule("x", "a")], 0.225) and math.isclose(q.q[q.rule("y", "b")], 0.75)
    q.take("y", "a")
    q.end_episode("penalty")
    assert math.isclose(q.q[q.rule("y", "a")], -0.5)
    cfg2 = xol.QLearningConfig(alpha=1.0, step_reward=-0.1, discount=1.0, reward=2.0)
    q2 = xol.QLearning(["a"], cfg2, seed=0)
    q2.take("x", "a")
    q2.take("y", "a")
    q2.end_episode("reward")
    assert q2.q[q2.rule("x", "a")] == -0.1 and q2.q[q2.rule("y", "a")] == 2.0


@pytest.mark.spec("QL-4")
def test_q_learning_epsilon_greedy_with_exact_ties():
    q = xol.QLearning(ACTS, xol.QLearningConfig(epsilon=0.3), seed=0)
    p = q.policy("x")
    assert all(math.isclose(v, 1 / 3) for v in p.values())
    q.take("x", "b")
    q.end_episode("reward")
    p = q.policy("x")
    assert math.isclose(p["b"], 0.1 + 0.7) and math.isclose(p["a"], 0.1) and math.isclose(p["c"], 0.1)


@pytest.mark.spec("RND-1")
def test_random_agent_never_learns():
    ag = xol.RandomAgent(ACTS, seed=0, observations=3)
    for t in range(30):
        ag.act(t % 3)
        if t % 4 == 3:
            ag.end_episode("reward" if t % 8 == 3 else "penalty")
    assert all(ag.policy(s) == {a: 1 / 3 for a in ACTS} for s in range(3))
    assert ag.memory()["entries"] == 0


@pytest.mark.spec("PSL-1", "QL-1")
def test_initial_values_come_from_the_config():
    ps = xol.ProfitSharing(ACTS, xol.ProfitSharingConfig(initial_weight=2.0), seed=0)
    ps.take("x", "a")
    ps.end_episode("reward")
    assert ps.weights[ps.rule("x", "a")] == 3.0 and ps.policy("x")["a"] == 3 / 7
    q = xol.QLearning(ACTS, xol.QLearningConfig(initial_q=0.5, epsilon=0.0), seed=0, observations=2)
    assert (q.q == 0.5).all()
