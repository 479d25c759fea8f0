"""Each kind of outcome is reached by a scripted policy; rewards, termination, info; the opponent's policy."""

import math

import numpy as np
import pytest

from xol.sim.soccer import Poses, SoccerConfig, judge_outcome, parallel_env, pass_policy, stop_policy
from xol.sim.soccer.opponent import opponent_target

CFG = SoccerConfig()


def last_step(env, policies):
    """Step ``env`` (just reset) with ``policies`` until the end; return the final dicts."""
    obs, _ = env.reset(seed=0)
    rng = np.random.default_rng(0)
    while True:
        actions = {a: p(obs[a], rng) for a, p in zip(("learner_0", "learner_1"), policies)}
        obs, rew, term, trunc, info = env.step(actions)
        if not env.agents:
            return obs, rew, term, trunc, info


@pytest.mark.spec("SOC-12", "SOC-13")
@pytest.mark.parametrize(
    "config, outcome, reward, event",
    [
        # default layout: learner_0 turns three times toward learner_1 and passes
        ({}, "success", 1.0, "reward"),
        # both stand still: the opponent blocks the midpoint and 12 s pass
        (None, "timeout", -1.0, "penalty"),
        # the opponent starts on the pass line, at the learners' midpoint
        ({"opponent_start": (0.0, -0.15, 0.0)}, "intercept", -1.0, "penalty"),
        # learner_1 starts 0.30 m from learner_0, in front of the ball
        ({"learner_1_start": (-0.3, -0.3, math.pi)}, "short_pass", -1.0, "penalty"),
    ],
)
def test_each_outcome_by_a_scripted_policy(config, outcome, reward, event):
    policies = (stop_policy, stop_policy) if config is None else (pass_policy, stop_policy)
    env = parallel_env(**(config or {}))
    obs, rew, term, trunc, info = last_step(env, policies)
    for agent in ("learner_0", "learner_1"):
        assert info[agent]["outcome"] == outcome and info[agent]["event"] == event
        assert rew[agent] == reward
        assert term[agent] is True and trunc[agent] is False
    assert env.agents == [] and env.outcome == outcome
    if outcome == "timeout":
        assert env.steps == CFG.timeout_steps == 4000
    else:
        assert env.steps < 1000


@pytest.mark.spec("SOC-13")
def test_no_reward_before_the_outcome():
    env = parallel_env()
    obs, _ = env.reset(seed=0)
    for _ in range(50):
        obs, rew, term, trunc, info = env.step({"learner_0": 0, "learner_1": 0})
        assert rew == {"learner_0": 0.0, "learner_1": 0.0}
        assert not any(term.values()) and not any(trunc.values())
        assert info["learner_0"]["outcome"] is None and info["learner_0"]["event"] is None


@pytest.mark.spec("SOC-12")
def test_judge_outcome_by_hand():
    reach = CFG.robot_radius + CFG.ball_radius + CFG.contact_tolerance  # 0.1135 m
    l0, l1, opp = (-1.0, 0.0, 0.0), (1.0, 0.0, math.pi), (0.0, 0.8, 0.0)
    at_l1 = (1.0 - reach, 0.0)
    assert judge_outcome(Poses(l0, l1, opp, at_l1), CFG, 1) == "success"
    assert judge_outcome(Poses(l0, l1, opp, (1.0 - reach - 1e-4, 0.0)), CFG, 1) is None
    # learners exactly 0.40 m apart: "not larger than 40 cm" is a short pass
    assert judge_outcome(Poses((0.6, 0.0, 0.0), l1, opp, at_l1), CFG, 1) == "short_pass"
    assert judge_outcome(Poses((0.59, 0.0, 0.0), l1, opp, at_l1), CFG, 1) == "success"
    # the ball reaching learner_0, its own passer, ends nothing
    assert judge_outcome(Poses(l0, l1, opp, (-1.0 + reach, 0.0)), CFG, 1) is None
    # the ball touching the opponent and learner_1 at once: intercept first
    both = Poses(l0, l1, (1.0 - reach, 0.1, 0.0), (1.0 - reach, 0.0))
    assert judge_outcome(both, CFG, 1) == "intercept"
    # timeout only once 4000 steps have passed, and only if nothing else happened
    free = Poses(l0, l1, opp, (0.0, -0.5))
    assert judge_outcome(free, CFG, 3999) is None and judge_outcome(free, CFG, 4000) == "timeout"
    assert judge_outcome(Poses(l0, l1, opp, at_l1), CFG, 4000) == "success"


@pytest.mark.spec("SOC-8")
def test_opponent_target():
    l0, l1 = (-1.0, 0.0, 0.0), (1.0, 0.0, 0.0)  # midpoint (0, 0)
    # ball 0.3 m from the opponent, midpoint 0.5 m: chase the ball
    assert opponent_target(Poses(l0, l1, (0.0, 0.5, 0.0), (0.3, 0.5))) == (0.3, 0.5)
    # ball 0.6 m away, midpoint 0.5 m: block the midpoint
    assert opponent_target(Poses(l0, l1, (0.0, 0.5, 0.0), (0.6, 0.5))) == (0.0, 0.0)
    # equally far: "closer than" is strict, so block
    assert opponent_target(Poses(l0, l1, (0.0, 0.5, 0.0), (0.5, 0.5))) == (0.0, 0.0)


@pytest.mark.spec("SOC-8")
def test_opponent_blocks_then_chases_in_the_env():
    env = parallel_env()
    env.reset(seed=0)
    for _ in range(1500):  # 4.5 s of standing still: it settles on the midpoint (0, -0.15)
        env.step({"learner_0": 0, "learner_1": 0})
    x, y, _ = env.poses().opponent
    assert math.hypot(x - 0.0, y + 0.15) < 0.01
    # learner_1 walks away: the midpoint moves, the opponent follows it
    for _ in range(300):
        env.step({"learner_0": 0, "learner_1": 1})
    p = env.poses()
    mid = ((p.learner_0[0] + p.learner_1[0]) / 2, (p.learner_0[1] + p.learner_1[1]) / 2)
    assert math.hypot(p.opponent[0] - mid[0], p.opponent[1] - mid[1]) < 0.1
