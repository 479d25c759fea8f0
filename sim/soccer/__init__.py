"""A compact pymunk simulator of the paper's soccer pass task (spec/soccer.md; paper §4).

>>> from xol.sim.soccer import parallel_env
>>> env = parallel_env()                       # PettingZoo ParallelEnv, learner_0 and learner_1
>>> obs, infos = env.reset(seed=0)

``gymnasium.make("xol/SoccerPass-v0", partner_policy=...)`` is the
single-learner view; ``observation_from_poses`` builds observations from
measured poses; ``xol soccer --agent random --render trial.gif`` runs and
draws a trial.
"""

from __future__ import annotations

from typing import Any

import gymnasium

from .config import ACTIONS, LEARNERS, OBSERVATION_BINS, SoccerConfig, make_config
from .env import SoccerPassEnv, make_env
from .geometry import Poses
from .observation import (
    N_OBSERVATIONS,
    SIZES,
    flatten,
    learner_observation,
    n_observations,
    observation_from_poses,
    sizes,
    unflatten,
)
from .outcome import OUTCOMES, PENALTIES, judge_outcome
from .policies import POLICIES, pass_policy, policy_for, random_policy, stop_policy

__all__ = [
    "parallel_env",
    "SoccerPassEnv",
    "SoccerConfig",
    "make_config",
    "Poses",
    "observation_from_poses",
    "learner_observation",
    "flatten",
    "unflatten",
    "judge_outcome",
    "ACTIONS",
    "LEARNERS",
    "OUTCOMES",
    "PENALTIES",
    "SIZES",
    "N_OBSERVATIONS",
    "OBSERVATION_BINS",
    "sizes",
    "n_observations",
    "POLICIES",
    "policy_for",
    "pass_policy",
    "random_policy",
    "stop_policy",
    "GYM_ID",
]

#: Gymnasium id of the single-learner wrapper (SOC-16).
GYM_ID = "xol/SoccerPass-v0"


def parallel_env(render_mode: str | None = None, **config: Any) -> SoccerPassEnv:
    """The PettingZoo ParallelEnv of the pass task; keywords are config fields (SOC-2, SOC-15)."""
    return make_env(render_mode=render_mode, **config)


if GYM_ID not in gymnasium.registry:
    gymnasium.register(id=GYM_ID, entry_point="xol.sim.soccer.gym_env:SoccerPassGymEnv")
