"""The PettingZoo and Gymnasium interfaces, rendering, the GIF helper and the CLI (SOC-15, SOC-17, SOC-16)."""

import re

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test
from PIL import Image

from xol.sim.soccer import GYM_ID, parallel_env, pass_policy, stop_policy
from xol.sim.soccer.cli import main as soccer_main
from xol.sim.soccer.gym_env import SoccerPassGymEnv
from xol.sim.soccer.render import BALL, ROBOT


@pytest.mark.spec("SOC-15")
@pytest.mark.parametrize("period", [1, 50])
def test_parallel_api(period):
    env = parallel_env(decision_period=period)
    assert env.possible_agents == ["learner_0", "learner_1"]
    assert env.observation_space("learner_0").n == 9000 and env.action_space("learner_1").n == 7
    parallel_api_test(env, num_cycles=600)


@pytest.mark.spec("SOC-16")
def test_gym_registration_and_check_env():
    env = gym.make(GYM_ID, decision_period=10)
    assert isinstance(env.unwrapped, SoccerPassGymEnv)
    check_env(env.unwrapped, skip_render_check=False)
    check_env(gym.make(GYM_ID, render_mode="rgb_array", agent="learner_1", decision_period=10).unwrapped)


@pytest.mark.spec("SOC-16")
def test_gym_partner_follows_its_policy():
    # learner_1 is the gym agent and only stands still; the partner passes to it
    env = gym.make(GYM_ID, agent="learner_1", partner_policy=pass_policy).unwrapped
    env.reset(seed=4)
    total, done = 0.0, False
    while not done:
        _, reward, done, truncated, info = env.step(0)
        total += reward
        assert not truncated
    assert info["outcome"] == "success" and total == 1.0


@pytest.mark.spec("SOC-17")
def test_render_top_view():
    env = parallel_env(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    cfg = env.config
    # 160 px/m over the field and walls: (2.0 + 0.1) x (3.0 + 0.1) m
    assert frame.dtype == np.uint8 and frame.shape == (336, 496, 3)

    def pixel(x, y):
        return tuple(
            frame[
                round((cfg.field_width / 2 + cfg.wall_thickness - y) * 160),
                round((x + cfg.field_length / 2 + cfg.wall_thickness) * 160),
            ]
        )

    bx, by = env.poses().ball
    assert pixel(bx, by) == BALL
    x, y, _ = env.poses().opponent
    assert pixel(x + 0.07, y) == ROBOT  # the body, beside the markers
    assert parallel_env().render() is None


@pytest.mark.spec("SOC-17")
def test_cli_writes_a_gif_and_prints_the_outcome(tmp_path, capsys):
    path = tmp_path / "trial.gif"
    assert soccer_main(["--agent", "pass", "--partner", "stop", "--render", str(path)]) == 0
    out = capsys.readouterr().out
    assert "outcome: success" in out and re.search(r"^steps: \d+ ", out, re.M)
    with Image.open(path) as gif:
        assert gif.n_frames > 10
    assert soccer_main(["--agent", "stop", "--decision-period", "100"]) == 0
    assert "outcome: timeout" in capsys.readouterr().out and stop_policy(0, None) == 0
