"""Keepaway as a PettingZoo ParallelEnv and as a single-agent SMDP Gymnasium env (KEEP-12, KEEP-13).

Description
    Three keepers keep the ball from two takers in a 20 m x 20 m region
    (SSK05); the takers and the keepers without the ball follow fixed
    policies, and the keeper holding the ball decides.
Action space
    ``Discrete(n_keepers)``: 0 HoldBall, ``k`` PassBall(k) to the k-th
    closest teammate (KEEP-7).
Observation space
    ``Box(13,)`` of ``float32`` (19 for 4 vs 3): the state variables of
    :func:`~xol.sim.keepaway.state.state_variables` with the holder as K1
    (KEEP-6); distances in metres, angles in degrees.
Rewards
    The seconds simulated since the previous decision (SSK05: the SMDP's
    reward is the time elapsed); the episode's duration is their sum.
Episode end
    ``terminated`` when the referee ends the episode (``"taken"`` or
    ``"out"``, in ``info["outcome"]``); never truncated.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from xol.errors import ConfigError, ObservationError, SpecError

from .config import KeepawayConfig, make_config
from .game import Game

__all__ = ["KeepawayParallelEnv", "KeepawayGymEnv", "RENDER_MODES", "observation_space"]

#: The render modes of both environments: a pygame window, or an ``(H, W, 3)`` frame (KEEP-11).
RENDER_MODES = ("human", "rgb_array")


def observation_space(config: KeepawayConfig) -> spaces.Box:
    """The Box of the state variables: distances in [0, 2 x diagonal], angles in [0, 180] (KEEP-12)."""
    n = config.n_keepers
    diag = 2.0 * float(np.hypot(config.length, config.width))
    high = np.full(config.n_state, diag, dtype=np.float32)
    high[-(n - 1) :] = 180.0
    return spaces.Box(low=np.zeros(config.n_state, dtype=np.float32), high=high, dtype=np.float32)


def _check_action(action: Any, n: int) -> int:
    if isinstance(action, (bool, np.bool_)) or not isinstance(action, (int, np.integer)) or not 0 <= action < n:
        raise ObservationError("KEEP-7", f"an action is an integer in range({n})", action)
    return int(action)


class _Episode:
    """What both envs share: the game, its generator, the observation and the rendering."""

    def __init__(self, config: KeepawayConfig, render_mode: str | None) -> None:
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ConfigError("KEEP-12", f"render_mode must be None or one of {RENDER_MODES}", render_mode)
        self.config = config
        self.render_mode = render_mode
        self.game = Game(config)
        self.space = observation_space(config)
        self.rng: np.random.Generator | None = None
        self.started = False
        self.window = None

    def reset(self, seed: int | None) -> tuple[np.ndarray, dict]:
        if seed is not None or self.rng is None:
            self.rng = np.random.default_rng(seed)
        self.game.reset(self.rng)
        self.started = True
        return self.observe(), self.info(0.0)

    def observe(self) -> np.ndarray:
        state, _ = self.game.state()
        return np.clip(np.asarray(state, dtype=np.float32), self.space.low, self.space.high)

    def info(self, elapsed: float) -> dict:
        g = self.game
        return {
            "outcome": g.outcome,
            "holder": g.holder,
            "cycles": g.cycles,
            "seconds": g.cycles * self.config.cycle,
            "elapsed": elapsed,
        }

    def decide(self, action: int) -> tuple[np.ndarray, float, bool, dict]:
        before = self.game.cycles
        self.game.advance(action)
        elapsed = (self.game.cycles - before) * self.config.cycle
        return self.observe(), elapsed, self.game.outcome is not None, self.info(elapsed)

    def render(self):
        """An ``(H, W, 3)`` frame in ``rgb_array`` mode; in ``human`` mode the frame shown in a window, and None."""
        from xol.sim.field.render import HumanWindow

        from .render import render_frame

        if self.render_mode is None or not self.started:
            return None
        frame = render_frame(self.game, self.config)
        if self.render_mode == "rgb_array":
            return frame
        if self.window is None:
            self.window = HumanWindow(frame.shape, 1.0 / self.config.cycle, "xol keepaway")
        self.window.show(frame)
        return None

    def close(self) -> None:
        """Close the window of ``human`` mode, if one is open."""
        if self.window is not None:
            self.window.close()
            self.window = None


class KeepawayParallelEnv(ParallelEnv):
    """PettingZoo ParallelEnv of keepaway: the keepers are the agents (KEEP-12).

    Every agent observes the same state vector; one step is one decision,
    taken by the keeper holding the ball (``info[agent]["holder"]``); the
    actions given for the other keepers are checked and not used.  Every
    keeper gets the seconds elapsed as its reward.

    Parameters
    ----------
    config : KeepawayConfig, optional
    render_mode : {None, "human", "rgb_array"}
    """

    #: PettingZoo's metadata: the environment's name, its render modes and frames per simulated second.
    metadata = {"name": "keepaway_v0", "render_modes": list(RENDER_MODES), "render_fps": 10.0}

    def __init__(self, config: KeepawayConfig | None = None, render_mode: str | None = None) -> None:
        self.config = config if config is not None else KeepawayConfig()
        self._episode = _Episode(self.config, render_mode)
        self.render_mode = render_mode
        self.possible_agents = [f"keeper_{i}" for i in range(self.config.n_keepers)]
        #: The keepers of the episode under way (PettingZoo's live agents); empty before a reset and after the end.
        self.agents: list[str] = []
        self._action_space = spaces.Discrete(self.config.n_actions)

    def observation_space(self, agent: str) -> spaces.Box:
        """The state variables' Box, the same object for every keeper (KEEP-12)."""
        return self._episode.space

    def action_space(self, agent: str) -> spaces.Discrete:
        """``Discrete(n_keepers)``: HoldBall and the passes (KEEP-7)."""
        return self._action_space

    def _infos(self, info: dict) -> dict:
        holder = info["holder"]
        return {a: {**info, "acting": holder == i} for i, a in enumerate(self.possible_agents)}

    def reset(self, seed: int | None = None, options: dict | None = None):
        """Start an episode at the referee's positions (KEEP-5), run to the first decision."""
        obs, info = self._episode.reset(seed)
        self.agents = list(self.possible_agents)
        if self.render_mode == "human":
            self.render()
        return {a: obs for a in self.agents}, self._infos(info)

    def step(self, actions: dict[str, Any]):
        """The holder's decision; cycles run to the next decision or the episode's end (KEEP-12).

        Raises
        ------
        ObservationError
            ``KEEP-7`` for an action that is not an integer in range, or an
            unknown agent; ``KEEP-12`` if the holder has no action.
        SpecError
            ``KEEP-12`` before the first reset.
        """
        if not self.agents:
            if not self._episode.started:
                raise SpecError("KEEP-12", "call reset() before step()", None, has_value=False)
            if actions:
                raise ObservationError("KEEP-12", "the episode has ended; no agent is live", sorted(actions))
            return {}, {}, {}, {}, {}
        for agent, a in actions.items():
            if agent not in self.agents:
                raise ObservationError("KEEP-12", "not a live agent", agent)
            _check_action(a, self.config.n_actions)
        holder = self.possible_agents[self._episode.game.holder]  # type: ignore[index]
        if holder not in actions:
            raise ObservationError("KEEP-12", "the keeper holding the ball has no action", holder)
        obs, elapsed, done, info = self._episode.decide(int(actions[holder]))
        agents = self.agents
        observations = {a: obs for a in agents}
        rewards = {a: elapsed for a in agents}
        terms = {a: done for a in agents}
        truncs = {a: False for a in agents}
        infos = self._infos(info)
        if done:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terms, truncs, infos

    def state(self) -> np.ndarray:
        """The state variables (the same vector every keeper observes)."""
        return self._episode.observe()

    def render(self):
        """An ``(H, W, 3)`` frame in ``rgb_array`` mode; a pygame window in ``human`` mode."""
        return self._episode.render()

    def close(self) -> None:
        """Close the window of ``human`` mode, if one is open."""
        self._episode.close()


class KeepawayGymEnv(gym.Env):
    """The SMDP of the keeper with the ball, as one Gymnasium agent (KEEP-13).

    One step is one decision of whichever keeper holds the ball (the keepers
    share the one policy, as SSK05's learners each learn the same task); the
    reward is the seconds until the next decision or the episode's end.
    Keywords are config fields.
    """

    #: Gymnasium's metadata: the render modes and frames per simulated second.
    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 10.0}

    def __init__(self, render_mode: str | None = None, **config: Any) -> None:
        self.config = make_config(**config)
        self._episode = _Episode(self.config, render_mode)
        self.render_mode = render_mode
        self.observation_space = self._episode.space
        self.action_space = spaces.Discrete(self.config.n_actions)
        self._done = True

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode; ``seed`` seeds the env's generator through Gymnasium's ``np_random``."""
        super().reset(seed=seed)
        fresh = seed is not None or self._episode.rng is None
        obs, info = self._episode.reset(int(self.np_random.integers(2**63)) if fresh else None)
        self._done = False
        return obs, info

    def step(self, action: Any):
        """One decision; raises ``SpecError`` (KEEP-13) after the episode has ended or before reset."""
        if self._done:
            raise SpecError("KEEP-13", "step() before reset() or after the episode ended", None, has_value=False)
        obs, elapsed, done, info = self._episode.decide(_check_action(action, self.config.n_actions))
        self._done = done
        return obs, elapsed, done, False, info

    def render(self):
        """An ``(H, W, 3)`` frame in ``rgb_array`` mode; a pygame window in ``human`` mode."""
        return self._episode.render()

    def close(self) -> None:
        """Close the window of ``human`` mode, if one is open."""
        self._episode.close()
