"""A single-learner Gymnasium view of the soccer pass task (SOC-16).

Description
    One learner (``agent``, default ``learner_0``) is controlled through the
    Gymnasium API; the other follows ``partner_policy`` (see
    :mod:`xol.sim.soccer.policies`), and the opponent is built in.
    Registered as ``xol/SoccerPass-v0`` when :mod:`xol.sim.soccer` is
    imported.
Spaces, rewards, episode end
    As :class:`~xol.sim.soccer.env.SoccerPassEnv`: ``Discrete(9000)``
    observations (or the size of the config's ``observation_bins`` reading,
    SOC-10a), ``Discrete(7)`` actions, +1 / -1 / 0, terminated on every
    outcome, never truncated.
Arguments
    ``partner_policy``, ``agent``, ``render_mode`` and any field of
    :class:`~xol.sim.soccer.config.SoccerConfig`.

Examples
--------
>>> import gymnasium as gym
>>> import xol.sim.soccer
>>> env = gym.make("xol/SoccerPass-v0", decision_period=100)
>>> obs, info = env.reset(seed=1)
>>> info["observation_tuple"]
(0, 3, 1, 1, 1)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

from xol.errors import ConfigError, SpecError

from .config import LEARNERS, make_config
from .env import RENDER_MODES, SoccerPassEnv
from .geometry import Poses
from .policies import policy_for, stop_policy

__all__ = ["SoccerPassGymEnv"]

Policy = Callable[[int, np.random.Generator], int]


class SoccerPassGymEnv(gym.Env):
    """Gymnasium env of one learner, the other following ``partner_policy`` (SOC-16).

    Parameters
    ----------
    partner_policy : callable, optional
        ``partner_policy(observation, rng) -> action`` for the other learner;
        ``rng`` is this env's ``np_random``.  Default: always stop.  It gets
        flat observations in the config's reading of the bins (SOC-10a); a
        policy of :mod:`~xol.sim.soccer.policies` is told that reading
        (:func:`~xol.sim.soccer.policies.policy_for`).
    agent : {"learner_0", "learner_1"}
        The learner this env controls.
    render_mode : {None, "human", "rgb_array"}
    **config
        Fields of :class:`~xol.sim.soccer.config.SoccerConfig`.

    Raises
    ------
    ConfigError
        ``SOC-16`` for an unknown ``agent`` or a ``partner_policy`` that is not
        callable; ``SOC-2`` for a bad config key or value.
    """

    #: Gymnasium metadata: render modes and ``render_fps`` of the default config (each instance uses its own env's).
    metadata = {"render_modes": list(RENDER_MODES), "render_fps": SoccerPassEnv.metadata["render_fps"]}

    def __init__(
        self,
        partner_policy: Policy = stop_policy,
        agent: str = "learner_0",
        render_mode: str | None = None,
        **config: Any,
    ) -> None:
        if agent not in LEARNERS:
            raise ConfigError("SOC-16", f"agent must be one of {LEARNERS}", agent)
        if not callable(partner_policy):
            raise ConfigError("SOC-16", "partner_policy must be callable", partner_policy)
        self.env = SoccerPassEnv(make_config(**config), render_mode=render_mode)
        self.agent = agent
        self.partner = LEARNERS[1 - LEARNERS.index(agent)]
        self.partner_policy = policy_for(partner_policy, self.env.config)
        self.render_mode = render_mode
        # one frame per decision in simulated time, so RecordVideo plays in real time (SOC-17)
        self.metadata = {**type(self).metadata, "render_fps": self.env.metadata["render_fps"]}
        self._partner_obs = 0
        self._phase = "new"  # "new", "reset" or "closed"
        self.observation_space = self.env.observation_space(agent)
        self.action_space = self.env.action_space(agent)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start a trial; ``seed`` seeds both the physics noise and the partner's generator."""
        super().reset(seed=seed)
        # The inner env's seed is drawn from np_random, so one seed fixes both streams.
        obs, infos = self.env.reset(seed=int(self.np_random.integers(2**63)))
        self._partner_obs = obs[self.partner]
        self._phase = "reset"
        return obs[self.agent], infos[self.agent]

    def step(self, action: int):
        """One decision of this learner and its partner (SOC-16).

        Raises
        ------
        SpecError
            ``SOC-16`` before the first reset, after the episode has ended
            and after close.
        """
        if not self.env.agents:
            when = {"new": "before the first reset", "closed": "after close"}.get(
                self._phase, "after the episode ended"
            )
            raise SpecError("SOC-16", f"step() {when}; call reset() first", None, has_value=False)
        partner_action = self.partner_policy(self._partner_obs, self.np_random)
        obs, rewards, terms, truncs, infos = self.env.step({self.agent: action, self.partner: partner_action})
        self._partner_obs = obs[self.partner]
        a = self.agent
        return obs[a], rewards[a], terms[a], truncs[a], infos[a]

    def poses(self) -> Poses:
        """The true poses now (SOC-11)."""
        return self.env.poses()

    def render(self):
        """The frame of the underlying PettingZoo environment (its ``render_mode``; SOC-17)."""
        return self.env.render()

    def close(self) -> None:
        """Close the underlying environment; stepping afterwards is an error (SOC-15)."""
        self.env.close()
        self._phase = "closed"
