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
    :mod:`xol.sim.soccer.observation`, a ``numpy.int64`` (the dtype of the
    space, as PettingZoo's ``api_test`` requires); the tuple itself is in
    ``info[agent]["observation_tuple"]`` (SOC-10).  Under the config's
    ``observation_bins = "coarse"`` or ``"fine"`` the tuple, the index and the
    space (``Discrete(2500)``, ``Discrete(110160)``) are that reading's
    (SOC-10a).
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
    ``render_mode`` (None, ``"human"``: a pygame window, or
    ``"rgb_array"``) and any field of
    :class:`~xol.sim.soccer.config.SoccerConfig`.
Speed
    :class:`SoccerPassEnv` is the fast form: one step is written out over
    plain floats and reads and writes the bodies' state in place
    (:func:`~xol.sim.soccer.physics.body_view`), and its world is a
    :class:`~xol.sim.soccer.physics.LeanWorld` (walls, control bodies and
    joints as bare Chipmunk objects).  :class:`SoccerPassSpecEnv`
    is the readable form, step by step as the clauses say (``World.step``,
    ``World.poses``, ``learner_observation``, ``judge_outcome``, the whole
    noise table at reset); the tests hold the two equal bit for bit.
    Under ``observation_bins = "coarse"`` the fast env looks its fig5
    observation up in a table; under ``"fine"`` it computes the observation
    through the spec form from the poses
    (``observation.pair_observer``), which costs that
    reading some speed.

Examples
--------
>>> from xol.sim.soccer import parallel_env
>>> env = parallel_env(decision_period=100)
>>> obs, infos = env.reset(seed=0)
>>> sorted(obs), infos["learner_0"]["observation_tuple"]
(['learner_0', 'learner_1'], (0, 3, 1, 1, 1))
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from xol.errors import ConfigError, ObservationError, SpecError

from .config import (
    ACTIONS,
    DRIBBLE_KICK,
    FORWARD,
    LEARNERS,
    PASS_KICK,
    TURN_LEFT,
    TURN_RIGHT,
    TURN_TO_BALL,
    SoccerConfig,
    make_config,
)
from .geometry import Poses, bearing
from .noise import KICK as _KICK
from .noise import TURN as _TURN
from .noise import NoiseRows, noise_bounds, noise_table_spec
from .observation import (
    N_OBSERVATIONS,
    _flatten_over,
    learner_observation,
    n_observations,
    observation_constants,
    pair_observer,
    sizes,
)
from .opponent import opponent_velocity
from .outcome import PENALTIES, judge_outcome
from .physics import LeanWorld, World, chipmunk

__all__ = ["SoccerPassEnv", "SoccerPassSpecEnv", "RENDER_MODES", "make_env"]

#: The render modes the envs accept besides None (SOC-15).
RENDER_MODES = ("human", "rgb_array")
#: The flat observations as numpy scalars of the space's dtype, made once.
_OBS = tuple(np.int64(i) for i in range(N_OBSERVATIONS))
_PI, _TWO_PI = math.pi, 2.0 * math.pi
_STILL = (0.0, 0.0)


@functools.cache
def _scalars(n: int) -> np.ndarray:
    """``range(n)`` as ``numpy.int64``, indexed to numpy scalars: the flat observations beyond ``_OBS``."""
    return np.arange(n, dtype=np.int64)


class SoccerPassEnv(ParallelEnv):
    """PettingZoo ParallelEnv of the soccer pass task; see the module docstring (SOC-15).

    Parameters
    ----------
    config : SoccerConfig, optional
    render_mode : {None, "human", "rgb_array"}

    Raises
    ------
    ConfigError
        ``SOC-15`` for an unknown ``render_mode``.

    Notes
    -----
    ``metadata["render_fps"]`` is one frame per decision in simulated time,
    ``1 / (dt * decision_period)`` (333.3 at the paper's 3 ms), so a video
    of one frame per step plays in real time (SOC-17).
    """

    #: PettingZoo metadata: env name, render modes and ``render_fps`` of the default config
    #: (each instance replaces ``render_fps`` with its own config's, see Notes).
    metadata = {
        "name": "soccer_pass_v0",
        "render_modes": list(RENDER_MODES),
        "render_fps": 1.0 / SoccerConfig().decision_dt,
    }

    def __init__(self, config: SoccerConfig | None = None, render_mode: str | None = None) -> None:
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ConfigError("SOC-15", f"render_mode must be None or one of {RENDER_MODES}", render_mode)
        self.config = config if config is not None else SoccerConfig()
        self.render_mode = render_mode
        self.metadata = {**type(self).metadata, "render_fps": 1.0 / self.config.decision_dt}
        self.possible_agents = list(LEARNERS)
        #: The learners still acting in the current trial: both after ``reset``, none once it has ended.
        self.agents: list[str] = []
        self._observation_space = spaces.Discrete(n_observations(self.config))
        self._action_space = spaces.Discrete(len(ACTIONS))
        self._rng: np.random.Generator | None = None
        self._noise_rows: NoiseRows | None = None
        # What step() reads of the current trial: its world, the world's space and its noise rows, and
        # World.views() of the world; () before reset and after close.
        self._trial: tuple = ()
        self._views: tuple = ()
        self._layout: tuple[int, int, int] = (0, 0, 0)  # the layout (P, V, A) of those views, set by reset
        self._poses: Poses | None = None
        #: The physics of the current trial (:class:`~xol.sim.soccer.physics.World`; a
        #: :class:`~xol.sim.soccer.physics.LeanWorld` in the fast env), None before ``reset``.
        self.world: World | None = None
        #: How the trial ended (``success``, ``intercept``, ``timeout``, ``short_pass``; SOC-12), None while it runs.
        self.outcome: str | None = None
        self._steps = 0
        self._closed = False
        self._window = None
        cfg = self.config
        self._obs_consts = observation_constants(cfg)
        # both learners' observations in the config's reading, and their flat indices as numpy
        # scalars: observe_pair and _OBS for fig5 and coarse (2500 < 9000), an array for fine
        self._observe = pair_observer(cfg)
        n = n_observations(cfg)
        self._scalars: Any = _OBS if n <= len(_OBS) else _scalars(n)
        self._sizes = sizes(cfg)
        self._noise_bounds = noise_bounds(cfg)
        self._reach = cfg.robot_radius + cfg.ball_radius + cfg.contact_tolerance
        self._feet = cfg.robot_radius, cfg.ball_radius, cfg.kick_reach, cfg.kick_half_angle
        self._step_consts = cfg.dt, self._reach, cfg.min_pass_distance, cfg.timeout_steps, cfg.decision_period
        self._opponent_speed, self._opponent_gain = cfg.opponent_speed, cfg.opponent_gain

    # One space object for both learners, returned on every call (pettingzoo
    # requires the same object each time).
    def observation_space(self, agent: str) -> spaces.Discrete:
        """The observation space of ``agent``: ``Discrete(9000)``, or the size of the config's reading (SOC-10a).

        The same object for both learners and every call (SOC-10).
        """
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Discrete:
        """The action space of ``agent``: ``Discrete(7)``, the paper's seven actions (SOC-9)."""
        return self._action_space

    # --- episode ------------------------------------------------------------------
    def _new_generator(self, seed) -> np.random.Generator:
        """The generator of this reset: seeded anew, or the one that continues (SOC-7)."""
        if seed is not None or self._rng is None:
            self._rng = np.random.default_rng(seed)
        elif self._noise_rows is not None:
            self._noise_rows.finish()  # as if the last trial had drawn its whole table
        self._noise_rows = None
        return self._rng

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start a trial from the configured initial poses in a new world (SOC-3, SOC-7, SOC-14).

        ``seed`` re-seeds the environment's generator; without it the
        generator continues (or, on the very first reset, is seeded from the
        operating system).  ``options`` is accepted for the PettingZoo API and
        not used.  A closed env may be reset and used again.
        """
        rng = self._new_generator(seed)
        cfg = self.config
        start = Poses(cfg.learner_0_start, cfg.learner_1_start, cfg.opponent_start, cfg.ball_start)
        self._drop_world()
        self.world = world = LeanWorld(cfg, start)
        views, self._layout = world.views()
        self._closed = False
        self._noise_rows = noise_rows = NoiseRows(rng, cfg, self._noise_bounds)
        self._trial = (world, world._cp[0], noise_rows)
        self._views = views
        (ax, ay, at), (bx, by, bt), (ox, oy, ot), (qx, qy) = start
        self._state = (ax, ay, at, bx, by, bt, ox, oy, ot, qx, qy)
        self._poses = start
        self._steps = 0
        self.outcome = None
        self.agents = list(self.possible_agents)
        t0, t1, f0, f1 = self._observe(ax, ay, at, bx, by, bt, ox, oy, qx, qy, self._obs_consts)
        infos = {
            "learner_0": {"observation_tuple": t0, "outcome": None, "event": None, "steps": 0},
            "learner_1": {"observation_tuple": t1, "outcome": None, "event": None, "steps": 0},
        }
        if self.render_mode == "human":
            self.render()
        scalars = self._scalars
        return {"learner_0": scalars[f0], "learner_1": scalars[f1]}, infos

    def _ended(self, actions) -> tuple:
        """``step`` when no agent is live: before any reset, after close, or after the trial's outcome."""
        if self._closed:
            raise SpecError("SOC-15", "the env is closed; call reset() before step()", None, has_value=False)
        if self.world is None:
            raise SpecError("SOC-15", "call reset() before step()", None, has_value=False)
        if actions:
            raise ObservationError("SOC-9", "the trial has ended; no agent is live", sorted(actions))
        return {}, {}, {}, {}, {}

    def step(self, actions: dict[str, int]):
        """Apply one decision of both learners and simulate ``decision_period`` steps (SOC-9, SOC-12, SOC-13).

        The fast form of :meth:`SoccerPassSpecEnv.step`: the same
        arithmetic in the same order, written out over plain floats.

        Raises
        ------
        ObservationError
            ``SOC-9`` if an action is not an integer in ``range(7)``, an agent
            is unknown, or a live learner has no action.
        SpecError
            ``SOC-15`` before the first reset and after close.
        """
        if not self.agents:
            return self._ended(actions)
        try:
            a0, a1 = actions["learner_0"], actions["learner_1"]
            plain = len(actions) == 2 and type(a0) is int and type(a1) is int and 0 <= a0 < 7 and 0 <= a1 < 7
        except (KeyError, TypeError):
            plain = False
        if not plain:
            a0, a1 = _check_actions(actions, self.agents)
        # the bodies' state read and written in place (physics.body_view): p, v, a at P, V, A
        world, space, noise_rows = self._trial
        w0, w1, w2, u0, u1, u2, wb = self._views
        ax, ay, at, bx, by, bt, ox, oy, ot, qx, qy = self._state
        k = self._steps
        rows = noise_rows.rows
        if k >= len(rows):
            rows = noise_rows.more(k)
        noise = rows[k]
        # the learners' actions, learner_0 first (SOC-9, SOC-6); stop commands standing still
        c0 = c1 = _STILL
        if a0:
            c0 = self._act_fast(0, a0, ax, ay, at, qx, qy, noise, w0, wb)
        if a1:
            c1 = self._act_fast(1, a1, bx, by, bt, qx, qy, noise, w1, wb)
        # the opponent (SOC-8), from the poses before the actions, as the learners
        hypot = math.hypot
        mx, my = (ax + bx) / 2, (ay + by) / 2
        if hypot(qx - ox, qy - oy) < hypot(mx - ox, my - oy):
            dx, dy = qx - ox, qy - oy
        else:
            dx, dy = mx - ox, my - oy
        d = hypot(dx, dy)
        if d == 0.0:
            vx = vy = 0.0
        else:
            speed = min(self._opponent_speed, self._opponent_gain * d)
            vx, vy = speed * dx / d, speed * dy / d
        P, V, A = self._layout
        if vx or vy:
            w2[A] = math.atan2(vy, vx)  # as a turn in _act_fast
        world.commands = [c0, c1, (vx, vy)]  # what World.drive records, for inspection
        c0x, c0y = c0
        c1x, c1y = c1
        P1, V1 = P + 1, V + 1
        step = chipmunk.cpSpaceStep
        dt, reach_ball, min_pass, timeout, period = self._step_consts
        outcome = None
        while True:
            # SOC-7: each drive command and the ball's velocity, perturbed; then one step (World.step)
            u0[V] = c0x + noise[0]
            u0[V1] = c0y + noise[1]
            u1[V] = c1x + noise[2]
            u1[V1] = c1y + noise[3]
            u2[V] = vx + noise[4]
            u2[V1] = vy + noise[5]
            wb[V] = wb[V] + noise[6]
            wb[V1] = wb[V1] + noise[7]
            step(space, dt)
            k += 1
            ax = w0[P]
            ay = w0[P1]
            bx = w1[P]
            by = w1[P1]
            ox = w2[P]
            oy = w2[P1]
            qx = wb[P]
            qy = wb[P1]
            # SOC-12, in judge_outcome's order
            if hypot(ox - qx, oy - qy) <= reach_ball:
                outcome = "intercept"
                break
            if hypot(bx - qx, by - qy) <= reach_ball:
                outcome = "success" if hypot(ax - bx, ay - by) > min_pass else "short_pass"
                break
            if k >= timeout:
                outcome = "timeout"
                break
            period -= 1
            if not period:
                break
            if k >= len(rows):
                rows = noise_rows.more(k)
            noise = rows[k]
        at, bt, ot = w0[A], w1[A], w2[A]
        self._state = (ax, ay, at, bx, by, bt, ox, oy, ot, qx, qy)
        self._poses = None
        self._steps = k
        self.outcome = outcome
        t0, t1, f0, f1 = self._observe(ax, ay, at, bx, by, bt, ox, oy, qx, qy, self._obs_consts)
        scalars = self._scalars
        if outcome is None:
            i0 = {"observation_tuple": t0, "outcome": None, "event": None, "steps": k}
            i1 = {"observation_tuple": t1, "outcome": None, "event": None, "steps": k}
            if self.render_mode == "human":
                self.render()
            return (
                {"learner_0": scalars[f0], "learner_1": scalars[f1]},
                {"learner_0": 0.0, "learner_1": 0.0},
                {"learner_0": False, "learner_1": False},
                {"learner_0": False, "learner_1": False},
                {"learner_0": i0, "learner_1": i1},
            )
        if outcome in PENALTIES:
            reward, event = -1.0, "penalty"
        else:
            reward, event = 1.0, "reward"
        i0 = {"observation_tuple": t0, "outcome": outcome, "event": event, "steps": k}
        i1 = {"observation_tuple": t1, "outcome": outcome, "event": event, "steps": k}
        self.agents = []
        if self.render_mode == "human":
            self.render()
        return (
            {"learner_0": scalars[f0], "learner_1": scalars[f1]},
            {"learner_0": reward, "learner_1": reward},
            {"learner_0": True, "learner_1": True},
            {"learner_0": False, "learner_1": False},
            {"learner_0": i0, "learner_1": i1},
        )

    def _act_fast(self, i, a, x, y, t, qx, qy, noise, body, ball):
        """Action ``a`` (not stop) of learner ``i`` at pose ``(x, y, t)``: turn or kick now, return its drive command.

        The fast form of :meth:`SoccerPassSpecEnv._act` (SOC-9, SOC-6).  ``body``
        and ``ball`` are the views (``physics.body_view``) of the learner and
        the ball: a turn writes the angle, a kick the ball's velocity, in place.
        That skips the transform ``cpBodySetAngle`` computes besides, which
        Chipmunk computes again from the angle when the next step moves the
        body, before anything reads it.
        """
        cfg = self.config
        P, V, A = self._layout
        if a == FORWARD:
            return (cfg.forward_speed * math.cos(t), cfg.forward_speed * math.sin(t))
        if a == TURN_LEFT:
            body[A] = t + (cfg.turn_angle + noise[_TURN + i])
        elif a == TURN_RIGHT:
            body[A] = t + (-cfg.turn_angle + noise[_TURN + i])
        elif a == TURN_TO_BALL:
            beta = (math.atan2(qy - y, qx - x) - t + _PI) % _TWO_PI - _PI
            body[A] = t + (math.copysign(min(cfg.turn_angle, abs(beta)), beta) + noise[_TURN + i])
        else:  # a kick; it connects only with the ball at the feet (ball_at_feet)
            rr, rb, reach, half = self._feet
            beta = (math.atan2(qy - y, qx - x) - t + _PI) % _TWO_PI - _PI
            if math.hypot(x - qx, y - qy) - rr - rb <= reach and abs(beta) <= half:
                speed = cfg.dribble_speed if a == DRIBBLE_KICK else cfg.pass_speed
                direction = t + noise[_KICK + i]
                ball[V] = speed * math.cos(direction)
                ball[V + 1] = speed * math.sin(direction)
        return _STILL

    # --- state and rendering --------------------------------------------------------
    def poses(self) -> Poses:
        """The true poses now (SOC-11); the input of ``observation_from_poses``."""
        if self.world is None:
            raise ObservationError("SOC-15", "call reset() before poses()", None, has_value=False)
        if self._poses is None:
            ax, ay, at, bx, by, bt, ox, oy, ot, qx, qy = self._state
            self._poses = Poses((ax, ay, at), (bx, by, bt), (ox, oy, ot), (qx, qy))
        return self._poses

    @property
    def steps(self) -> int:
        """Physics steps simulated in this trial."""
        return self._steps

    def render(self):
        """Draw the field (SOC-17).

        ``"rgb_array"``: a top view as an RGB array.  ``"human"``: the same
        view in a pygame window, shown at real time (one frame per decision,
        ``metadata["render_fps"]``); returns None.  Without a render mode, or
        before the first reset, None.
        """
        if self.render_mode is None or self.world is None:
            return None
        from .render import render_top_view

        frame = render_top_view(self.poses(), self.config)
        if self.render_mode == "rgb_array":
            return frame
        from xol.sim.field.render import HumanWindow

        if self._window is None:
            self._window = HumanWindow(frame.shape, self.metadata["render_fps"], "xol soccer pass")
        self._window.show(frame)
        return None

    def close(self) -> None:
        """Release the world and the window; ``step`` then raises until the next ``reset``."""
        self._drop_world()
        self.agents = []
        self._closed = True
        if self._window is not None:
            self._window.close()
            self._window = None

    def _drop_world(self) -> None:
        """Forget the last trial's handles and close its world (SOC-3): it is emptied before it goes."""
        self._trial = self._views = ()
        if self.world is not None:
            self.world.close()
            self.world = None


class SoccerPassSpecEnv(SoccerPassEnv):
    """The readable form of :class:`SoccerPassEnv`, step by step as the clauses say (SOC-7, SOC-9, SOC-12).

    Same interface and, bit for bit, the same trials as the fast form
    (``tests/sim/test_soccer_fast.py``); several times slower.
    """

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start a trial from the initial poses, as :meth:`SoccerPassEnv.reset` does (SOC-3, SOC-7, SOC-15)."""
        rng = self._new_generator(seed)
        cfg = self.config
        start = Poses(cfg.learner_0_start, cfg.learner_1_start, cfg.opponent_start, cfg.ball_start)
        self._drop_world()
        self.world = World(cfg, start)
        self._closed = False
        # All noise of the trial, drawn now in one fixed order (SOC-7).
        self._noise = noise_table_spec(rng, cfg)
        self._steps = 0
        self._poses = start
        self.outcome = None
        self.agents = list(self.possible_agents)
        obs, infos = {}, {}
        for i, agent in enumerate(LEARNERS):
            tup = learner_observation(start, cfg, i)
            obs[agent] = np.int64(_flatten_over(tup, self._sizes))
            infos[agent] = {"observation_tuple": tup, "outcome": None, "event": None, "steps": 0}
        if self.render_mode == "human":
            self.render()
        return obs, infos

    def step(self, actions: dict[str, int]):
        """Apply one decision of both learners, as :meth:`SoccerPassEnv.step` does (SOC-12, SOC-15)."""
        if not self.agents:
            return self._ended(actions)
        cfg, world, poses = self.config, self.world, self._poses
        if world is None or poses is None:  # not reached: agents are live only between reset and close
            raise SpecError("SOC-15", "call reset() before step()", None, has_value=False)
        chosen = _check_actions(actions, self.agents)
        noise = self._noise[self._steps]
        for i, a in enumerate(chosen):
            self._act(world, i, a, poses, noise)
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
            obs[agent] = np.int64(_flatten_over(tup, self._sizes))
            rewards[agent] = reward
            terms[agent] = done
            truncs[agent] = False
            infos[agent] = {"observation_tuple": tup, "outcome": outcome, "event": event, "steps": self._steps}
        if done:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return obs, rewards, terms, truncs, infos

    def _act(self, world: World, i: int, a: int, poses: Poses, noise: list[float]) -> None:
        """Turn the action ``a`` of learner ``i`` into drive, turn and kick commands (SOC-9).

        Actions do not persist: every action but ``forward`` commands the
        drive to stand still for the decision interval.
        """
        cfg = self.config
        me = poses.learner_1 if i else poses.learner_0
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

    def poses(self) -> Poses:
        """The true poses now (SOC-11); a ``SpecError`` citing SOC-15 before :meth:`reset`."""
        if self.world is None or self._poses is None:
            raise ObservationError("SOC-15", "call reset() before poses()", None, has_value=False)
        return self._poses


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
