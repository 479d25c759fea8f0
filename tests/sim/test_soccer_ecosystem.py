"""The simulator as the PettingZoo and Gymnasium ecosystems expect it (SOC-15, SOC-16, SOC-17; issue 16 item 3).

Each check of the two libraries' test suites runs here, plus what they do
not check: a seed test over whole trials (``parallel_seed_test`` compares a
single step), the ``human`` render mode headless, the vision of
``xol.sim.vision`` on rendered frames, ``render_fps``, numpy integers
wherever ints are accepted, and the errors for stepping before reset and
after close.
"""

import math
import os

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test, render_test
from pettingzoo.utils.conversions import parallel_to_aec

from xol.errors import SpecError
from xol.sim.soccer import GYM_ID, flatten, parallel_env, pass_policy, unflatten
from xol.sim.soccer import render as soccer_render
from xol.sim.soccer.gym_env import SoccerPassGymEnv

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # pygame without a display
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")


@pytest.mark.spec("SOC-15", "SOC-10")
@pytest.mark.parametrize("period", [1, 50])
def test_api_test_through_parallel_to_aec(period):
    # api_test reads the observation's dtype: observations are numpy scalars of the space's dtype
    env = parallel_env(decision_period=period)
    obs, _ = env.reset(seed=0)
    assert all(isinstance(o, np.int64) and o.dtype == env.observation_space(a).dtype for a, o in obs.items())
    api_test(parallel_to_aec(env), num_cycles=400)


@pytest.mark.spec("SOC-15")
def test_parallel_api_test_over_many_trials():
    # at decision_period 50 a trial lasts at most 80 steps: 1000 cycles cross many resets
    parallel_api_test(parallel_env(decision_period=50), num_cycles=1000)


@pytest.mark.spec("SOC-14", "SOC-15")
@pytest.mark.parametrize("period", [1, 25])
def test_parallel_seed_test(period):
    parallel_seed_test(lambda: parallel_env(decision_period=period), num_cycles=500)


def _run(env, seed, trials, action_seed):
    """Every observation, reward, termination and outcome of ``trials`` trials.

    The first trial is seeded, the rest continue.
    """
    rng = np.random.default_rng(action_seed)
    rows = []
    for t in range(trials):
        obs, infos = env.reset(seed=seed if t == 0 else None)
        rows.append((sorted(obs.items()), infos["learner_0"]["observation_tuple"]))
        while env.agents:
            actions = {a: int(rng.integers(7)) for a in env.agents}
            obs, rewards, terms, truncs, infos = env.step(actions)
            rows.append(
                (
                    sorted(obs.items()),
                    sorted(rewards.items()),
                    sorted(terms.items()),
                    sorted(truncs.items()),
                    infos["learner_0"]["outcome"],
                    infos["learner_0"]["steps"],
                    tuple(float.hex(v) for p in env.poses() for v in p),
                )
            )
    return rows


@pytest.mark.spec("SOC-14", "SOC-7")
def test_seed_over_many_steps_and_unseeded_resets():
    # pettingzoo 1.27's parallel_seed_test compares one step; this compares every step of
    # five whole trials, the later ones reset without a seed (the generator continues)
    a = _run(parallel_env(decision_period=10), 3, 5, 0)
    b = _run(parallel_env(decision_period=10), 3, 5, 0)
    assert len(a) > 500
    for k, (ra, rb) in enumerate(zip(a, b)):
        assert ra == rb, f"first difference at step {k}"
    assert len(a) == len(b)
    # a different seed gives different trials
    assert _run(parallel_env(decision_period=10), 4, 1, 0)[:50] != a[:50]


@pytest.mark.spec("SOC-17")
def test_render_test_every_mode():
    assert parallel_env().metadata["render_modes"] == ["human", "rgb_array"]
    render_test(lambda render_mode=None: parallel_to_aec(parallel_env(render_mode=render_mode, decision_period=20)))


@pytest.mark.spec("SOC-16")
@pytest.mark.parametrize("render_mode", [None, "rgb_array", "human"])
def test_gymnasium_check_env(render_mode):
    env = gym.make(GYM_ID, decision_period=10, render_mode=render_mode)
    check_env(env.unwrapped, skip_render_check=render_mode is None)
    env.close()


@pytest.mark.spec("SOC-17")
def test_human_mode_draws_a_window_headless():
    env = parallel_env(render_mode="human", decision_period=20)
    env.reset(seed=0)
    assert env.render() is None
    window = env._window
    assert window is not None and window.screen.get_size() == (496, 336)
    env.step({"learner_0": 1, "learner_1": 0})
    # the window shows the frame rgb_array mode returns
    import pygame

    shown = pygame.surfarray.array3d(window.screen).swapaxes(0, 1)
    expected = soccer_render.render_top_view(env.poses(), env.config)
    assert np.array_equal(shown, expected)
    env.close()
    assert env._window is None


@pytest.mark.spec("SOC-17")
@pytest.mark.parametrize("period", [1, 10])
def test_render_fps_is_one_frame_per_decision_in_simulated_time(period):
    env = parallel_env(decision_period=period)
    assert env.metadata["render_fps"] == pytest.approx(1.0 / (0.003 * period))
    genv = gym.make(GYM_ID, decision_period=period).unwrapped
    assert genv.metadata["render_fps"] == env.metadata["render_fps"]
    # a 0.43 s pass of 143 decisions at period 1 is 143 frames: 0.43 s of video at render_fps
    assert 143 / parallel_env().metadata["render_fps"] == pytest.approx(0.429)


@pytest.mark.spec("SOC-17")
def test_render_colours_lie_in_their_table_2_boxes():
    from xol.sim.vision.colours import RENDER_COLOURS, THRESHOLDS, classify_pixel

    drawn = {
        "field": soccer_render.FIELD,
        "wall": soccer_render.WALL,
        "robot": soccer_render.ROBOT,
        "ball": soccer_render.BALL,
        "yellow": soccer_render.YELLOW,
        "blue": soccer_render.BLUE,
        "light_green": soccer_render.LIGHT_GREEN,
        "cyan": soccer_render.CYAN,
    }
    for name, rgb in drawn.items():
        box = THRESHOLDS[name]
        assert all(lo <= v <= hi for v, (lo, hi) in zip(rgb, box)), name
        assert classify_pixel(rgb) == name
        assert rgb == RENDER_COLOURS[name]


@pytest.mark.spec("SOC-17")
def test_vision_finds_every_body_in_rendered_frames():
    from xol.sim.vision import Camera, Vision
    from xol.sim.vision.camera import camera_config

    env = parallel_env(render_mode="rgb_array", decision_period=10)
    env.reset(seed=2)
    frame = env.render()
    height, width, _ = frame.shape
    vision = Vision(Camera(env.config, camera_config(width=width, height=height)))
    rng = np.random.default_rng(0)
    checked = 0
    while env.agents:
        seen = vision.measure(env.render())
        true = env.poses()
        assert seen.missing == (), f"not found at step {env.steps}: {seen.missing}"
        for got, want in zip(seen, true):
            # within one pixel (1/160 m) in position; within 5° in heading
            assert math.dist(got[:2], want[:2]) < 1 / 160
            if len(want) == 3:
                assert abs((got[2] - want[2] + math.pi) % (2 * math.pi) - math.pi) < math.radians(5)
        checked += 1
        env.step({"learner_0": int(rng.integers(5)), "learner_1": int(rng.integers(5))})
    assert checked > 20


@pytest.mark.spec("SOC-10")
def test_numpy_integers_are_accepted_wherever_ints_are():
    assert unflatten(np.int64(8999)) == unflatten(8999) == (8, 9, 4, 3, 4)
    assert unflatten(np.uint16(1)) == (0, 0, 0, 0, 1)
    assert flatten(tuple(np.int32(v) for v in (8, 9, 4, 3, 4))) == 8999
    assert flatten(np.array([0, 0, 0, 0, 1])) == 1
    assert pass_policy(np.int64(3), None) == pass_policy(3, None)
    for bad in (np.bool_(True), True, np.float64(1.0), 9000, np.int64(-1)):
        with pytest.raises(SpecError, match="SOC-10"):
            unflatten(bad)
    # actions: numpy integers too
    env = parallel_env(decision_period=10)
    env.reset(seed=0)
    env.step({"learner_0": np.int64(1), "learner_1": np.uint8(0)})


@pytest.mark.spec("SOC-16")
def test_make_vec_with_pass_policy():
    envs = gym.make_vec(
        GYM_ID, num_envs=2, vectorization_mode="sync", partner_policy=pass_policy, agent="learner_1", decision_period=10
    )
    obs, _ = envs.reset(seed=0)
    assert obs.shape == (2,)
    for _ in range(30):
        obs, rewards, terms, truncs, _ = envs.step(np.zeros(2, dtype=np.int64))
    assert obs.dtype == np.int64 and envs.observation_space.contains(obs)
    envs.close()


@pytest.mark.spec("SOC-15")
def test_stepping_before_reset_and_after_close():
    env = parallel_env()
    with pytest.raises(SpecError, match=r"\[SOC-15\] call reset\(\) before step\(\)"):
        env.step({"learner_0": 0, "learner_1": 0})
    env.reset(seed=0)
    env.step({"learner_0": 0, "learner_1": 0})
    env.close()
    with pytest.raises(SpecError, match=r"\[SOC-15\] the env is closed"):
        env.step({"learner_0": 0, "learner_1": 0})
    # a closed env may be reset and used again
    env.reset(seed=0)
    env.step({"learner_0": 0, "learner_1": 0})


@pytest.mark.spec("SOC-16")
def test_gym_stepping_before_reset_after_the_end_and_after_close():
    env = SoccerPassGymEnv(decision_period=100)
    with pytest.raises(SpecError, match=r"\[SOC-16\] step\(\) before the first reset"):
        env.step(0)
    env.reset(seed=0)
    done = False
    while not done:
        _, _, done, _, _ = env.step(0)
    with pytest.raises(SpecError, match=r"\[SOC-16\] step\(\) after the episode ended"):
        env.step(0)
    env.reset(seed=1)
    env.close()
    with pytest.raises(SpecError, match=r"\[SOC-16\] step\(\) after close"):
        env.step(0)
