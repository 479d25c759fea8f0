"""Full-episode determinism of the soccer simulator, within and across processes (SOC-14, SOC-3, SOC-7).

pettingzoo's ``parallel_seed_test`` checks one step only; these tests replay
whole trials and name the first step where two runs differ.

Run as a script (``python test_soccer_determinism.py SEED PERIOD``) this file
prints one trajectory as JSON, for the cross-process test.
"""

import json
import random
import subprocess
import sys

import numpy as np
import pytest

from xol.sim.soccer import parallel_env
from xol.sim.soccer.noise import noise_table_spec


def trajectory(seed: int, decision_period: int = 1, env=None, **config) -> list[list[str]]:
    """Every step of one trial with random actions: poses, actions, observations, rewards, outcome.

    Floats are written with ``float.hex`` so equality is bit-for-bit.
    """
    env = env or parallel_env(decision_period=decision_period, **config)
    obs, _ = env.reset(seed=seed)
    actions_rng = np.random.default_rng([seed, 99])
    rows = [_row(env, obs, {}, {}, None)]
    while env.agents:
        actions = {agent: int(actions_rng.integers(7)) for agent in env.agents}
        obs, rewards, _, _, infos = env.step(actions)
        rows.append(_row(env, obs, actions, rewards, infos["learner_0"]["outcome"]))
    return rows


def _row(env, obs, actions, rewards, outcome) -> list[str]:
    poses = [float.hex(float(v)) for pose in env.poses() for v in pose]
    return poses + [
        repr(sorted(obs.items())),
        repr(sorted(actions.items())),
        repr(sorted(rewards.items())),
        repr(outcome),
    ]


def assert_same(a, b) -> None:
    """Fail naming the first step where the trajectories ``a`` and ``b`` differ."""
    for step, (row_a, row_b) in enumerate(zip(a, b)):
        assert row_a == row_b, f"runs differ first at step {step}:\n{row_a}\n{row_b}"
    assert len(a) == len(b), f"runs differ first at step {min(len(a), len(b))}: one run ended there"


@pytest.mark.spec("SOC-14", "SOC-3")
def test_same_seed_same_trajectory_in_one_process():
    first = trajectory(5)
    assert len(first) > 100
    assert_same(first, trajectory(5))
    # the same env object, reset with the seed again, replays it: the world is rebuilt
    env = parallel_env()
    trajectory(11, env=env)
    assert_same(first, trajectory(5, env=env))


@pytest.mark.spec("SOC-14")
def test_same_seed_same_trajectory_across_processes():
    mine = trajectory(7, 3)
    out = subprocess.run(
        [sys.executable, __file__, "7", "3"], check=True, capture_output=True, text=True, timeout=120
    ).stdout
    assert_same(mine, json.loads(out))


@pytest.mark.spec("SOC-7")
def test_noise_comes_from_the_seeded_generator_only():
    # different seeds give different trials (the noise acts) ...
    a, b = trajectory(1, 10), trajectory(2, 10)
    assert any(ra[:11] != rb[:11] for ra, rb in zip(a, b))
    # ... and without noise every seed gives the same trial, so nothing else is random
    quiet = {"move_noise": 0.0, "angle_noise": 0.0}
    env_a, env_b = parallel_env(decision_period=10, **quiet), parallel_env(decision_period=10, **quiet)
    for env, seed in ((env_a, 1), (env_b, 2)):
        env.reset(seed=seed)
        for k in range(200):
            if not env.agents:
                break
            env.step({"learner_0": k % 7, "learner_1": (k * 5) % 7})
    assert env_a.poses() == env_b.poses()


@pytest.mark.spec("SOC-7")
def test_global_random_state_is_untouched():
    np.random.seed(123)
    random.seed(123)
    np_state, py_state = np.random.get_state()[1].copy(), random.getstate()
    trajectory(3, 10)
    assert (np.random.get_state()[1] == np_state).all() and random.getstate() == py_state


@pytest.mark.spec("SOC-7")
def test_noise_bounds():
    cfg = parallel_env().config
    table = np.array(noise_table_spec(np.random.default_rng(0), cfg))
    assert table.shape == (cfg.timeout_steps, 12)
    assert np.abs(table[:, :8]).max() <= cfg.move_noise and np.abs(table[:, :8]).max() > 0.9 * cfg.move_noise
    assert np.abs(table[:, 8:]).max() <= cfg.angle_noise and np.abs(table[:, 8:]).max() > 0.9 * cfg.angle_noise


if __name__ == "__main__":
    print(json.dumps(trajectory(int(sys.argv[1]), int(sys.argv[2]))))
