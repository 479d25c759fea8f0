"""Bad environments meet one clear error at the loop's boundary, and the log survives it (GYM-11, GYM-9, GYM-10).

The table below holds one case per kind of bad value the issue named
(string, None, NaN and 2-D observations, a float in a ``Discrete``, rewards
that are not numbers or are NaN, the old gym 4-tuple, bad flags and infos);
the fuzz in :mod:`tests.reliab.fuzz_envs` mixes them into random scripts.
``XOL_FUZZ_ENVS=20000 .venv/bin/python -m pytest -q -p no:xdist tests/reliab/test_bad_envs.py``
runs the fuzz at a large size (``python -m tests.reliab.fuzz_envs 20000``
prints the counts).
"""

from __future__ import annotations

import math
import pickle

import gymnasium
import numpy as np
import pytest
from gymnasium import spaces

import xol
from xol.sim.gym import EnvError, TrainingLog, make_agent, observation_reader, run_episode, train

from . import fuzz_envs

NORMAL = object()  # OneStep's reset returns (first, {})


class OneStep(gymnasium.Env):
    """Resets to ``first``; its first ``good`` episodes end with a reward, then ``step`` returns ``bad``."""

    def __init__(self, bad, space=None, good=0, first=0, reset=NORMAL):
        self.observation_space = spaces.Discrete(4) if space is None else space
        self.action_space = spaces.Discrete(2)
        self.bad, self.good, self.first, self.reset_result = bad, good, first, reset
        self.episodes = 0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.episodes += 1
        if self.reset_result is not NORMAL and self.episodes > self.good:
            return self.reset_result
        return self.first, {}

    def step(self, action):
        if self.episodes <= self.good:
            return self.first, 1.0, True, False, {}
        return self.bad


def _refused(env, match, learner=xol.ImprovedPARP, episodes=3):
    agent = make_agent(env, learner, seed=0)
    with pytest.raises(EnvError, match=match) as info:
        train(agent, env, episodes, progress=False)
    assert info.value.clause == "GYM-11" and isinstance(info.value, xol.ObservationError)
    assert agent.episode == ()  # GYM-9: left between episodes
    return info.value


D4 = "Discrete\\(4\\)"

OBSERVATIONS = [
    ("a string", "1"),
    ("None", None),
    ("NaN", math.nan),
    ("a 2-D array", np.array([[1]])),
    ("a 1-D array", np.array([1])),
    ("a float, although whole", 2.0),
    ("a numpy float", np.float64(1.0)),
    ("a bool", True),
    ("a numpy bool", np.True_),
    ("out of range", 4),
    ("below range", -1),
    ("a huge int", 10**400),
    ("a 0-d float array", np.array(1.0)),
]


@pytest.mark.spec("GYM-11")
@pytest.mark.parametrize("name,obs", OBSERVATIONS, ids=[o[0] for o in OBSERVATIONS])
def test_observations_outside_a_discrete_space(name, obs):
    exc = _refused(OneStep((obs, 1.0, True, False, {}), good=1), f"observation space {D4}")
    assert len(exc.training_log) == 1 and exc.training_log.outcomes == ["reward"]


@pytest.mark.spec("GYM-11")
@pytest.mark.parametrize("obs", ["0", None, np.array([[0]]), 0.0, True])
def test_observations_outside_a_discrete_space_at_reset(obs):
    exc = _refused(OneStep(None, reset=(obs, {})), f"observation space {D4}")
    assert len(exc.training_log) == 0


MULTI = spaces.MultiDiscrete([3, 4])


@pytest.mark.spec("GYM-11")
@pytest.mark.parametrize(
    "obs",
    [np.array([1.0, 2.0]), [1.5, 0], [1, True], np.array([[1, 2]]), [1, 2, 0], [3, 0], np.array([0, 4]), 1, "12"],
    ids=["float array", "float list", "bool entry", "2-D", "too long", "out of range", "out of range 2", "int", "str"],
)
def test_observations_outside_a_multi_discrete_space(obs):
    _refused(OneStep((obs, 0.0, True, False, {}), space=MULTI, first=np.array([0, 0])), r"MultiDiscrete\(\[3 4\]\)")


TUPLE = spaces.Tuple((spaces.Discrete(3), spaces.Discrete(2)))


@pytest.mark.spec("GYM-11")
@pytest.mark.parametrize("obs", [(1.0, 0), (True, 0), (3, 0), (1,), (1, 0, 0), 1, None, (None, 0), np.array([1.5, 0])])
def test_observations_outside_a_tuple_space(obs):
    _refused(OneStep((obs, 0.0, True, False, {}), space=TUPLE, first=(0, 0)), r"Tuple\(Discrete\(3\), Discrete\(2\)\)")


@pytest.mark.spec("GYM-11", "GYM-1")
@pytest.mark.parametrize(
    "space,obs,seen",
    [
        (spaces.Discrete(4), np.array(2), 2),
        (spaces.Discrete(4), np.uint8(3), 3),
        (MULTI, [np.int64(2), 3], (2, 3)),
        (MULTI, np.array([2, 3], dtype=np.int32), (2, 3)),
        (TUPLE, [np.int64(2), 1], (2, 1)),
        (TUPLE, np.array([2, 1]), (2, 1)),
    ],
)
def test_every_integer_form_of_an_observation_is_taken(space, obs, seen):
    env = OneStep((obs, 1.0, True, False, {}), space=space, first=obs)
    agent = make_agent(env, xol.RandomAgent, seed=0)
    assert train(agent, env, 2, progress=False).outcomes == ["reward", "reward"]
    got = observation_reader(space)(obs)
    assert got == seen and all(type(v) is int for v in (got if isinstance(got, tuple) else (got,)))


REWARDS = [
    ("NaN", math.nan),
    ("inf", math.inf),
    ("-inf", -math.inf),
    ("None", None),
    ("a string", "1"),
    ("a bool", True),
    ("a list", [1.0]),
    ("an array", np.array([1.0])),
    ("beyond float range", 10**400),
    ("complex", 1j),
]


@pytest.mark.spec("GYM-11")
@pytest.mark.parametrize("name,reward", REWARDS, ids=[r[0] for r in REWARDS])
def test_rewards_that_are_not_finite_real_numbers(name, reward):
    exc = _refused(OneStep((1, reward, True, False, {}), good=2), "reward of OneStep.step must be a finite real")
    assert exc.training_log.outcomes == ["reward", "reward"]


@pytest.mark.spec("GYM-11", "GYM-3")
def test_a_nan_goal_reward_is_refused_not_mapped_to_no_outcome():
    # NaN > 0 and NaN < 0 are both false: without the check, sparse() would log "none" forever.
    exc = _refused(OneStep((1, float("nan"), True, False, {})), "finite real")
    assert exc.value != exc.value  # the NaN itself is shown and kept


@pytest.mark.spec("GYM-11")
def test_the_old_gym_four_tuple_is_named():
    exc = _refused(OneStep((1, 1.0, True, {})), "gymnasium 5-tuple expected")
    assert "old gym API" in str(exc) and "OneStep.step" in str(exc)
    for other in [(1, 1.0, True), (1, 1.0, True, False, {}, 0), [1, 1.0, True, False, {}], None, 1]:
        exc = _refused(OneStep(other), "gymnasium 5-tuple expected")
        assert "old gym API" not in str(exc)


@pytest.mark.spec("GYM-11")
@pytest.mark.parametrize("flag", [0, 1, None, "False", math.nan, np.array([True]), 1.0])
def test_flags_must_be_bools(flag):
    _refused(OneStep((1, 0.0, flag, False, {})), "terminated of OneStep.step must be a bool")
    _refused(OneStep((1, 0.0, True, flag, {})), "truncated of OneStep.step must be a bool")


@pytest.mark.spec("GYM-11")
@pytest.mark.parametrize("info", [None, [], "info", ()])
def test_info_must_be_a_dict(info):
    _refused(OneStep((1, 0.0, True, False, info)), "info of OneStep.step must be a dict")
    _refused(OneStep(None, reset=(0, info)), "info of OneStep.reset must be a dict")


@pytest.mark.spec("GYM-11")
@pytest.mark.parametrize("result", [0, (0,), (0, {}, 1), [0, {}], None])
def test_reset_must_return_the_gymnasium_pair(result):
    _refused(OneStep(None, reset=result), "OneStep.reset must return the gymnasium pair")


@pytest.mark.spec("GYM-11", "GYM-9", "ERR-2")
def test_the_error_pickles_with_its_log():
    exc = _refused(OneStep(("x", 1.0, True, False, {}), good=2), "observation space")
    back = pickle.loads(pickle.dumps(exc))
    assert type(back) is EnvError and str(back) == str(exc) and back.clause == "GYM-11"
    assert isinstance(back.training_log, TrainingLog) and back.training_log == exc.training_log


@pytest.mark.spec("GYM-11", "GYM-9")
def test_run_episode_checks_too_and_leaves_the_agent_between_episodes():
    env = OneStep((1.5, 0.0, False, False, {}))
    agent = make_agent(env, xol.ImprovedPARP, seed=0)
    with pytest.raises(EnvError, match="GYM-11"):
        run_episode(agent, env)
    assert agent.episode == ()


# --- the fuzz ---------------------------------------------------------------------------


@pytest.mark.spec("GYM-11", "GYM-9", "GYM-10", "GYM-6", "GYM-4", "GYM-5")
def test_fuzzed_bad_environments():
    n = fuzz_envs.cases_from_environment()
    tally = fuzz_envs.run(fuzz_envs.Tally(), n, raise_on_failure=True)
    assert not tally.failures
    assert sum(tally.cases.values()) == n
    # both sides were exercised: runs that must succeed and runs that must be refused
    assert tally.cases["valid"] >= n // 10 and sum(tally.cases.values()) - tally.cases["valid"] >= n // 10
