"""The soccer env with the camera in the loop, and the host's latest poses (VIS-11, VIS-12)."""

import numpy as np
import pytest

from xol.errors import ConfigError
from xol.sim.soccer import SoccerPassEnv, make_config
from xol.sim.vision import make_camera_env
from xol.sim.vision.camera_loop import CameraPassEnv, camera_env
from xol.sim.vision.latest import LatestPoses, start_poses
from xol.sim.vision.measure import MeasuredPoses


def run(env, seed, steps=30):
    obs, infos = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    seen = [(obs["learner_0"], obs["learner_1"])]
    for _ in range(steps):
        if not env.agents:
            break
        obs, _, _, _, infos = env.step({"learner_0": int(rng.integers(7)), "learner_1": int(rng.integers(7))})
        seen.append((obs["learner_0"], obs["learner_1"]))
    return seen, infos


@pytest.mark.spec("VIS-12")
def test_noiseless_camera_sees_the_start_as_the_simulator_does():
    env = make_camera_env(decision_period=50, noise="none", seed=0)
    obs, infos = env.reset(seed=3)
    for agent in env.possible_agents:
        assert infos[agent]["observation_tuple"] == infos[agent]["true_observation_tuple"]
        assert infos[agent]["missing"] == ()
    assert env.frame.shape == (480, 640, 3)


@pytest.mark.spec("VIS-12")
def test_the_simulator_is_unchanged_by_the_camera():
    """Same seeds and actions: the same true trajectory, outcome and rewards with and without the camera."""
    plain = SoccerPassEnv(make_config(decision_period=50))
    cam = make_camera_env(decision_period=50, noise="high", seed=1)
    for env in (plain, cam):
        env.reset(seed=5)
    rng = np.random.default_rng(0)
    while plain.agents:
        actions = {"learner_0": int(rng.integers(7)), "learner_1": int(rng.integers(7))}
        _, r1, t1, _, i1 = plain.step(actions)
        _, r2, t2, _, i2 = cam.step(actions)
        assert plain.poses() == cam.poses() and r1 == r2 and t1 == t2
        assert i1["learner_0"]["observation_tuple"] == i2["learner_0"]["true_observation_tuple"]
    assert not cam.agents and plain.outcome == cam.outcome and cam.steps == plain.steps


@pytest.mark.spec("VIS-12")
def test_same_seeds_same_observations():
    a = run(make_camera_env(decision_period=50, noise="high", seed=0), seed=2)[0]
    b = run(make_camera_env(decision_period=50, noise="high", seed=99), seed=2)[0]  # reset(seed) re-seeds
    assert a == b


@pytest.mark.spec("VIS-12")
def test_the_hook_form_draws_from_the_callers_generator():
    env = camera_env(SoccerPassEnv(make_config(decision_period=50)), np.random.default_rng(4), noise="high")
    assert isinstance(env, CameraPassEnv) and env.possible_agents == ["learner_0", "learner_1"]
    sim = SoccerPassEnv(make_config(decision_period=50))
    sim.reset(seed=0)
    env.reset(seed=0)  # a seeded reset does not re-seed the caller's generator
    assert np.array_equal(env.frame, env.camera.render(sim.poses(), np.random.default_rng(4)))
    with pytest.raises(ConfigError, match="VIS-12"):
        camera_env(object(), np.random.default_rng(0))
    with pytest.raises(ConfigError, match="VIS-12"):
        CameraPassEnv(SoccerPassEnv(), rng=3)


@pytest.mark.spec("VIS-12")
def test_bad_keys_are_the_simulators_and_the_cameras_errors():
    with pytest.raises(ConfigError, match="SOC-2"):
        make_camera_env(decision_periods=3)
    with pytest.raises(ConfigError, match="VIS-2"):
        make_camera_env(noise="loud")


@pytest.mark.spec("VIS-11")
def test_latest_holds_missing_bodies(config):
    latest = LatestPoses(config)
    start = start_poses(config)
    got = latest.update(MeasuredPoses(None, (0.1, 0.2, 0.3), None, None))
    assert got.learner_0 == start.learner_0 and got.learner_1 == (0.1, 0.2, 0.3) and got.ball == start.ball
    got = latest.update(MeasuredPoses((0.5, 0.5, 0.0), None, None, (0.0, 0.0)))
    assert got.learner_1 == (0.1, 0.2, 0.3) and got.learner_0 == (0.5, 0.5, 0.0) and got.ball == (0.0, 0.0)
    assert latest.held == 5
    latest.reset()
    assert latest.poses == start


@pytest.mark.spec("VIS-11", "VIS-12")
def test_the_camera_env_holds_what_it_does_not_see(monkeypatch):
    env = make_camera_env(decision_period=50, noise="none", seed=0)
    env.reset(seed=0)
    before = env.latest.poses
    monkeypatch.setattr(env.vision, "measure", lambda frame: MeasuredPoses(None, None, None, None))
    _, _, _, _, infos = env.step({"learner_0": 1, "learner_1": 0})
    assert infos["learner_0"]["missing"] == ("learner_0", "learner_1", "opponent", "ball")
    assert env.latest.poses == before and env.missing_counts["ball"] == 1


@pytest.mark.spec("VIS-12")
def test_pettingzoo_parallel_api():
    from pettingzoo.test import parallel_api_test

    parallel_api_test(make_camera_env(decision_period=200, noise="low", seed=0), num_cycles=20)


@pytest.mark.spec("VIS-12")
def test_render_returns_the_camera_frame():
    env = make_camera_env(decision_period=200, noise="none", render_mode="rgb_array")
    env.reset(seed=0)
    assert env.render() is env.frame and env.render().shape == (480, 640, 3)
    assert make_camera_env(decision_period=200, noise="none").render() is None
