"""Keepaway (Stone, Sutton & Kuhlmann 2005) on pymunk, without a RoboCup server (spec/keepaway.md).

>>> from xol.sim.keepaway import parallel_env
>>> env = parallel_env()                 # PettingZoo ParallelEnv: keeper_0, keeper_1, keeper_2
>>> obs, infos = env.reset(seed=0)
>>> obs["keeper_0"].shape
(13,)

``gymnasium.make("xol/Keepaway-v0")`` is the SMDP of the keeper with the
ball; :mod:`xol.sim.keepaway.policies` has the fixed policies,
:mod:`xol.sim.keepaway.sarsa` the framework's learner.
"""

from __future__ import annotations

from typing import Any

import gymnasium

from .config import KeepawayConfig, make_config
from .env import KeepawayGymEnv, KeepawayParallelEnv
from .game import HOLD, Game
from .policies import POLICIES, hand_coded, hold_policy, random_policy
from .referee import OUTCOMES, judge, start_positions
from .state import STATE_NAMES, state_variables

__all__ = [
    "parallel_env",
    "KeepawayConfig",
    "make_config",
    "KeepawayParallelEnv",
    "KeepawayGymEnv",
    "Game",
    "HOLD",
    "POLICIES",
    "hand_coded",
    "hold_policy",
    "random_policy",
    "OUTCOMES",
    "judge",
    "start_positions",
    "STATE_NAMES",
    "state_variables",
    "GYM_ID",
]

#: Gymnasium id of the SMDP view (KEEP-13).
GYM_ID = "xol/Keepaway-v0"


def parallel_env(render_mode: str | None = None, **config: Any) -> KeepawayParallelEnv:
    """The PettingZoo ParallelEnv of keepaway; keywords are config fields (KEEP-2, KEEP-12)."""
    return KeepawayParallelEnv(make_config(**config), render_mode=render_mode)


if GYM_ID not in gymnasium.registry:
    gymnasium.register(id=GYM_ID, entry_point="xol.sim.keepaway.env:KeepawayGymEnv")
