"""The soccer pass task as a PettingZoo ParallelEnv (SOC-15; paper §4).

Description
    Two learners, ``learner_0`` (starting with the ball) and ``learner_1``,
    try to pass the ball from one to the other while a built-in opponent
    (SOC-8) tries to cut the pass off, on a walled field simulated with
    pymunk in steps of 3 ms.
Action space
    ``Discrete(7)`` per learner: stop, forward, turn 5° toward the ball,
    turn right 5°, turn left 5°, dribble kick, pass kick (SOC-9).
Observation space
    ``Discrete(9000)`` per learner: the flat index of the 5-tuple of bins of
    :mod:`xol.sim.soccer.observation`; the tuple itself is in
    ``info[agent]["observation_tuple"]`` (SOC-10).
Rewards
    Both learners get +1 on success, -1 on any penalty (intercept, timeout,
    short pass), 0 otherwise (SOC-13).
Episode end
    Every outcome terminates the episode for both learners
    (``terminated=True``); ``truncated`` is always False, because the
    12 s TimeOut is a penalty of the task, not an external cut (SOC-13).
    ``info[agent]["outcome"]`` names the outcome and ``info[agent]["event"]``
    is ``"reward"`` or ``"penalty"``.
Arguments
    ``render_mode`` (None or ``"rgb_array"``) and any field of
    :class:`~xol.sim.soccer.config.SoccerConfig`.

Examples
--------
>>> from xol.sim.soccer import parallel_env
>>> env = parallel_env(decision_period=100)
>>> obs, infos = env.reset(seed=0)
>>> sorted(obs), infos["learner_0"]["observation_tuple"]
(['learner_0', 'learner_1'], (0, 3, 1, 1, 1))
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from xol.errors import ConfigError, ObservationError

from .config import (
    ACTIONS, DRIBBLE_KICK, FORWARD, LEARNERS, PASS_KICK, TURN_LEFT, TURN_RIGHT, TURN_TO_BALL,
    SoccerConfig, make_config,
)
from .geometry import Poses, bearing
from .observation import N_OBSERVATIONS, _flatten, learner_observation
from .opponent import opponent_velocity
from .outcome import PENALTIES, judge_outcome
from .physics import World

__all__ = ["SoccerPassEnv", "RENDER_MODES"]

RENDER_MODES = ("rgb_array",)
# Columns of the per-step noise table (SOC-7): 8 movement components
# (vx, vy of learner_0, learner_1, opponent, ball), then turn noise and kick
# noise of learner_0 and learner_1.
_N_MOVE, _TURN, _KICK = 8, 8, 10


class SoccerPassEnv(ParallelEnv):
    """PettingZoo ParallelEnv of the soccer pass task; see the module docstring (SOC-15).

    Parameters
    ----------
    config : SoccerConfig, optional
    render_mode : {None, "rgb_array"}

    Raises
    ------
    ConfigError
        ``SOC-15`` for an unknown ``render_mode``.
    """

    metadata = {"name": "soccer_pass_v0", "render_modes": list(RENDER_MODES), "render_fps": 30}

    def __init__(self, config: SoccerConfig | None = None, render_mode: str | None = None) -> None:
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ConfigError("SOC-15", f"render_mode must be None or one of {RENDER_MODES}", render_mode)
        self.config = config if config is not None else SoccerConfig()
        self.render_mode = render_mode
        self.possible_agents = list(LEARNERS)
        self.agents: list[str] = []
        self._observation_space = spaces.Discrete(N_OBSERVATIONS)
        self._action_space = spaces.Discrete(len(ACTIONS))
        self._rng: np.random.Generator | None = None
        self.world: World | None = None
        self.outcome: str | None = None
        self._steps = 0
        cfg = self.config
        self._bounds = np.array([cfg.move_noise] * _N_MOVE + [cfg.angle_noise] * 4)

    # One space object for both learners, returned on every call (pettingzoo
    # requires the same object each time).
    def observation_space(self, agent: str) -> spaces.Discrete:
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._action_space

    # --- episode ------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start a trial from the configured initial poses in a new world (SOC-3, SOC-14).

        ``seed`` re-seeds the environment's generator; without it the
        generator continues (or, on the very first reset, is seeded from the
        operating system).  ``options`` is accepted for the PettingZoo API and
        not used.
        """
        if seed is not None or self._rng is None:
            self._rng = np.random.default_rng(seed)
        cfg = self.config
        start = Poses(cfg.learner_0_start, cfg.learner_1_start, cfg.opponent_start, cfg.ball_start)
        self.world = World(cfg, start)
        # All noise of the trial, drawn now in one fixed order (SOC-7).
        table = self._rng.uniform(-1.0, 1.0, size=(cfg.timeout_steps, 12)) * self._bounds
        self._noise = table.tolist()
        self._steps = 0
        self._poses = start
        self.outcome = None
        self.agents = list(self.possible_agents)
        obs, infos = {}, {}
        for i, agent in enumerate(LEARNERS):
            tup = learner_observation(start, cfg, i)
            obs[agent] = _flatten(tup)
            infos[agent] = {"observation_tuple": tup, "outcome": None, "event": None, "steps": 0}
        return obs, infos

    def step(self, actions: dict[str, int]):
        """Apply one decision of both learners and simulate ``decision_period`` steps (SOC-9, SOC-12, SOC-13).

        Raises
        ------
        ObservationError
            ``SOC-9`` if an action is not an integer in ``range(7)``, an agent
            is unknown, or a live learner has no action.
        """
        if not self.agents:
            if actions:
                raise ObservationError("SOC-9", "the trial has ended; no agent is live", sorted(actions))
            return {}, {}, {}, {}, {}
        cfg, world, poses = self.config, self.world, self._poses
        chosen = _check_actions(actions, self.agents)
        noise = self._noise[self._steps]
        for i, a in enumerate(chosen):
            self._act(i, a, poses, noise)
        vx, vy = opponent_velocity(poses, cfg)
        world.drive(2, vx, vy)
        if vx or vy:
            world.robots[2].angle = math.atan2(vy, vx)
        outcome = None
        for _ in range(cfg.decision_period):
            world.step(self._noise[self._steps])
            self._steps += 1
            poses = world.poses()
            outcome = judge_outcome(poses, cfg, self._steps)
            if outcome is not None:
                break
        self._poses = poses
        self.outcome = outcome
        if outcome is None:
            reward, event, done = 0.0, None, False
        elif outcome in PENALTIES:
            reward, event, done = -1.0, "penalty", True
        else:
            reward, event, done = 1.0, "reward", True
        obs, rewards, terms, truncs, infos = {}, {}, {}, {}, {}
        for i, agent in enumerate(LEARNERS):
            tup = learner_observation(poses, cfg, i)
            obs[agent] = _flatten(tup)
            rewards[agent] = reward
            terms[agent] = done
            truncs[agent] = False
            infos[agent] = {"observation_tuple": tup, "outcome": outcome, "event": event, "steps": self._steps}
        if done:
            self.agents = []
        return obs, rewards, terms, truncs, infos

    def _act(self, i: int, a: int, poses: Poses, noise: list[float]) -> None:
        """Turn the action ``a`` of learner ``i`` into drive, turn and kick commands (SOC-9).

        Actions do not persist: every action but ``forward`` commands the
        drive to stand still for the decision interval.
        """
        cfg, world = self.config, self.world
        me = poses[i]
        if a == FORWARD:
            world.drive(i, cfg.forward_speed * math.cos(me[2]), cfg.forward_speed * math.sin(me[2]))
            return
        world.drive(i, 0.0, 0.0)
        if a == TURN_LEFT:
            world.turn(i, cfg.turn_angle + noise[_TURN + i])
        elif a == TURN_RIGHT:
            world.turn(i, -cfg.turn_angle + noise[_TURN + i])
        elif a == TURN_TO_BALL:
            beta = bearing(me, *poses.ball)
            world.turn(i, math.copysign(min(cfg.turn_angle, abs(beta)), beta) + noise[_TURN + i])
        elif a == DRIBBLE_KICK:
            world.kick(i, cfg.dribble_speed, noise[_KICK + i])
        elif a == PASS_KICK:
            world.kick(i, cfg.pass_speed, noise[_KICK + i])

    # --- state and rendering --------------------------------------------------------
    def poses(self) -> Poses:
        """The true poses now (SOC-11); the input of ``observation_from_poses``."""
        if self.world is None:
            raise ObservationError("SOC-15", "call reset() before poses()", None, has_value=False)
        return self._poses

    @property
    def steps(self) -> int:
        """Physics steps simulated in this trial."""
        return self._steps

    def render(self):
        """A top view of the field as an RGB array (SOC-17), or None without ``render_mode``."""
        if self.render_mode is None or self.world is None:
            return None
        from .render import render_top_view

        return render_top_view(self._poses, self.config)

    def close(self) -> None:
        self.world = None


def _check_actions(actions: dict[str, Any], agents: list[str]) -> list[int]:
    unknown = set(actions) - set(agents)
    if unknown:
        raise ObservationError("SOC-9", "actions for agents that are not live", sorted(unknown))
    chosen = []
    for agent in LEARNERS:
        if agent not in actions:
            raise ObservationError("SOC-9", f"no action for live agent {agent}", actions)
        a = actions[agent]
        if isinstance(a, (bool, np.bool_)) or not isinstance(a, (int, np.integer)) or not 0 <= a < len(ACTIONS):
            raise ObservationError("SOC-9", f"an action is an integer in range({len(ACTIONS)})", a)
        chosen.append(int(a))
    return chosen


def make_env(render_mode: str | None = None, **config: Any) -> SoccerPassEnv:
    """Build :class:`SoccerPassEnv` from config keywords (SOC-2, SOC-15)."""
    return SoccerPassEnv(make_config(**config), render_mode=render_mode)
