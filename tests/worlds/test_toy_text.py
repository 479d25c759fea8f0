"""The toy-text adapter's outcome mapping (WLD-10, WLD-11)."""

import pytest

import xol
from xol.sim.toy_text import make_env, map_outcome, run_episode


@pytest.mark.spec("WLD-10")
@pytest.mark.parametrize("env_id,reward,terminated,truncated,expected", [
    ("FrozenLake-v1", 1.0, True, False, ("reward", None)),
    ("FrozenLake-v1", 0.0, True, False, ("penalty", "hole")),
    ("FrozenLake-v1", 0.0, False, False, (None, None)),
    ("FrozenLake-v1", 0.0, False, True, (None, None)),
    ("CliffWalking-v1", -1.0, False, False, (None, None)),
    ("CliffWalking-v1", -100.0, False, False, ("penalty", "cliff")),
    ("CliffWalking-v1", -1.0, True, False, ("reward", None)),
    ("Taxi-v4", -1.0, False, False, (None, None)),
    ("Taxi-v4", -10.0, False, False, ("penalty", "illegal")),
    ("Taxi-v4", 20.0, True, False, ("reward", None)),
    ("Taxi-v4", -1.0, False, True, (None, None)),
])
def test_mapping(env_id, reward, terminated, truncated, expected):
    step = map_outcome(env_id, reward, terminated, truncated)
    assert (step.outcome, step.kind) == expected
    if truncated and expected == (None, None):
        timed = map_outcome(env_id, reward, terminated, truncated, timeout_penalty=True)
        assert (timed.outcome, timed.kind) == ("penalty", "timeout")


@pytest.mark.spec("WLD-10")
def test_unknown_environment():
    with pytest.raises(xol.ConfigError, match="WLD-10"):
        map_outcome("MountainCar-v0", 0.0, False, False)
    with pytest.raises(xol.ConfigError, match="WLD-10"):
        make_env("MountainCar-v0")


@pytest.mark.spec("WLD-11", "WLD-10")
def test_cliff_ends_the_agents_episode_not_the_environments():
    env = make_env("CliffWalking-v1", max_steps=30)
    ag = xol.ImprovedPARP(4, seed=0, observations=48)
    kinds = []
    for i in range(20):
        kinds += run_episode(env, "CliffWalking-v1", ag, seed=i)["penalties"]
        assert ag.episode == ()  # every environment episode leaves no agent episode open
    assert "cliff" in kinds and int(ag.n_penalty.sum()) >= kinds.count("cliff")
    env.close()


@pytest.mark.spec("WLD-10")
def test_learners_solve_deterministic_frozen_lake():
    env = make_env("FrozenLake-v1", max_steps=100, is_slippery=False)
    ag = xol.ProfitSharing(4, seed=0, observations=16)
    results = [run_episode(env, "FrozenLake-v1", ag, seed=i) for i in range(200)]
    assert sum(r["success"] for r in results[-50:]) >= 45
    env.close()
