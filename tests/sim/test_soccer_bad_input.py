"""Bad input to the soccer simulator raises a clear, clause-citing error; nothing is clamped."""

import math

import gymnasium as gym
import pytest

from xol.errors import ConfigError, ObservationError
from xol.sim.soccer import GYM_ID, make_config, parallel_env


@pytest.mark.spec("SOC-2")
@pytest.mark.parametrize("make", [make_config, parallel_env, lambda **kw: gym.make(GYM_ID, **kw)])
def test_unknown_config_key(make):
    with pytest.raises(ConfigError) as info:
        make(time_step=0.003)
    assert info.value.clause == "SOC-2" and info.value.value == "time_step"


@pytest.mark.spec("SOC-2")
@pytest.mark.parametrize(
    "key, value",
    [
        ("dt", 0.0),
        ("dt", -0.003),
        ("dt", math.nan),
        ("robot_radius", 0.0),
        ("ball_radius", -0.02),
        ("field_length", -3.0),
        ("field_width", 0),
        ("robot_mass", 0.0),
        ("drive_max_force", -1.0),
        ("timeout", 0.0),
        ("pass_speed", math.inf),
        ("move_noise", -1e-4),
        ("dt", "0.003"),
    ],
)
def test_non_positive_value(key, value):
    with pytest.raises(ConfigError) as info:
        make_config(**{key: value})
    assert info.value.clause == "SOC-2" and info.value.value is value


@pytest.mark.spec("SOC-1", "SOC-2")
@pytest.mark.parametrize("period", [0, -1, 1.5, True])
def test_decision_period_is_a_positive_integer(period):
    with pytest.raises(ConfigError, match="SOC-2"):
        make_config(decision_period=period)


@pytest.mark.spec("SOC-2")
def test_timeout_must_be_whole_steps():
    with pytest.raises(ConfigError, match="whole number"):
        make_config(timeout=12.0001)


@pytest.mark.spec("SOC-3")
@pytest.mark.parametrize(
    "key, pose",
    [
        ("learner_0_start", (-1.45, 0.0, 0.0)),  # 9 cm radius crosses the wall at x = -1.5
        ("opponent_start", (0.0, 2.0, 0.0)),
        ("ball_start", (-0.55, -0.3)),  # inside learner_0
        ("learner_1_start", (0.6, 0.0)),  # no heading
    ],
)
def test_bad_start_pose(key, pose):
    with pytest.raises(ConfigError) as info:
        make_config(**{key: pose})
    assert info.value.clause == "SOC-3"


@pytest.mark.spec("SOC-9")
@pytest.mark.parametrize("action", [7, -1, 2.0, True, "stop", None])
def test_action_outside_the_seven(action):
    env = parallel_env()
    env.reset(seed=0)
    with pytest.raises(ObservationError) as info:
        env.step({"learner_0": action, "learner_1": 0})
    assert info.value.clause == "SOC-9" and info.value.value is action


@pytest.mark.spec("SOC-9")
def test_missing_or_unknown_agent():
    env = parallel_env()
    env.reset(seed=0)
    with pytest.raises(ObservationError, match="SOC-9"):
        env.step({"learner_0": 0})
    with pytest.raises(ObservationError, match="SOC-9"):
        env.step({"learner_0": 0, "learner_1": 0, "opponent": 0})
    # after the trial has ended no agent is live
    env = parallel_env(decision_period=4000)
    env.reset(seed=0)
    env.step({"learner_0": 0, "learner_1": 0})
    assert env.agents == [] and env.outcome == "timeout"
    assert env.step({}) == ({}, {}, {}, {}, {})
    with pytest.raises(ObservationError, match="SOC-9"):
        env.step({"learner_0": 0, "learner_1": 0})


@pytest.mark.spec("SOC-9", "SOC-16")
def test_gym_action_outside_the_seven():
    env = gym.make(GYM_ID).unwrapped
    env.reset(seed=0)
    with pytest.raises(ObservationError, match="SOC-9"):
        env.step(9)


@pytest.mark.spec("SOC-15", "SOC-16")
def test_bad_render_mode_agent_and_partner():
    with pytest.raises(ConfigError, match="SOC-15"):
        parallel_env(render_mode="ansi")
    with pytest.raises(ConfigError, match="SOC-16"):
        gym.make(GYM_ID, agent="opponent")
    with pytest.raises(ConfigError, match="SOC-16"):
        gym.make(GYM_ID, partner_policy=3)
