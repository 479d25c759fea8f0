"""The pymunk world of one episode on an open field: round players and a ball (KEEP-3).

Glossary: ``dt`` one physics step (s), ``r`` radius (m), ``v`` velocity (m/s).

- A player is a dynamic disc of infinite moment of inertia.  It translates
  by a :class:`pymunk.PivotJoint` to a kinematic *control body* whose
  velocity is the commanded one; the joint has ``max_bias = 0`` (no position
  correction) and ``max_force = drive_max_force``, so the player is pulled
  toward the commanded velocity with at most that force and is stopped by
  other players like any body: the soccer simulator's drive.
- The ball is a body without a shape: it touches nobody (players reach it by
  kicking, which sets its velocity) and slows by the space's ``damping``, a
  fraction of its velocity kept per second, which is how the RoboCup soccer
  server's ``ball_decay`` acts per cycle.  The players feel the same damping;
  their drive joints make up for it within the force limit.
- The world is built anew for every episode: a pymunk space keeps a contact
  cache, and a reused space does not replay an episode bit for bit.  The
  solver mode is set explicitly and the collision slop is in metres.

Chipmunk moves the bodies by their velocities before it solves the joints
and contacts of a step, so a new command shows in the positions from the
second step on: a lag of one step, which a task keeps small with substeps.

A task that wants walls or a ball with a shape adds them to the field's ``space``;
this module owns only what every task on the field shares.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import pymunk
from pymunk._chipmunk_cffi import lib as _lib

from xol.errors import ConfigError, check_positive, check_whole

__all__ = ["Field", "FieldConfig"]

XY = tuple[float, float]


@dataclass(frozen=True)
class FieldConfig:
    """The physical constants of a field (SI units).

    Raises
    ------
    ConfigError
        ``KEEP-2`` if a radius, mass, force or the slop is not positive,
        ``damping`` is not in (0, 1], or ``iterations`` is not a positive integer.
    """

    #: Radius of every player's disc.
    player_radius: float = 0.3
    #: Mass of every player.
    player_mass: float = 60.0
    #: Force limit of the drive joint (N).
    drive_max_force: float = 3600.0
    #: Mass of the ball (it has no shape, so only a kick's bookkeeping sees it).
    ball_mass: float = 0.45
    #: Fraction of every body's velocity kept after one second (pymunk's ``Space.damping``).
    damping: float = 1.0
    #: Allowed overlap of shapes, in metres; pymunk's default 0.1 is sized for pixels.
    collision_slop: float = 0.005
    #: Iterations of the solver per step.
    iterations: int = 10

    def __post_init__(self) -> None:
        for name in ("player_radius", "player_mass", "drive_max_force", "ball_mass", "collision_slop"):
            check_positive(getattr(self, name), "KEEP-2", name)
        if not (0.0 < check_positive(self.damping, "KEEP-2", "damping") <= 1.0):
            raise ConfigError("KEEP-2", "damping must lie in (0, 1]", self.damping)
        check_whole(self.iterations, "KEEP-2", "iterations", low=1, error=ConfigError)


class Field:
    """The bodies and the space of one episode.

    Parameters
    ----------
    config : FieldConfig
    players : sequence of (x, y)
        The players' initial positions, at rest.
    ball : (x, y)
        The ball's initial position, at rest.

    Attributes
    ----------
    space : pymunk.Space
    players : list of pymunk.Body
    controls : list of pymunk.Body
        The kinematic body driving each player, in the order of ``players``.
    ball : pymunk.Body
    """

    def __init__(self, config: FieldConfig, players: Sequence[XY], ball: XY) -> None:
        self.config = config
        space = pymunk.Space()
        space.solver_mode = pymunk.SolverMode.BASELINE  # explicit: a later default may differ
        space.iterations = config.iterations
        space.collision_slop = config.collision_slop
        space.gravity = (0.0, 0.0)
        space.damping = config.damping
        self.space = space
        self.players: list[pymunk.Body] = []
        self.controls: list[pymunk.Body] = []
        for x, y in players:
            self._add_player(float(x), float(y))
        self.ball = pymunk.Body(config.ball_mass, math.inf)
        self.ball.position = (float(ball[0]), float(ball[1]))
        space.add(self.ball)
        # raw Chipmunk handles for the per-cycle calls (what the pymunk setters and getters call)
        self._cp_controls = [c._body for c in self.controls]
        self._cp_players = [p._body for p in self.players]
        self._cp_ball = self.ball._body
        self._cp_space = space._space

    def _add_player(self, x: float, y: float) -> None:
        cfg = self.config
        body = pymunk.Body(cfg.player_mass, math.inf)
        body.position = (x, y)
        shape = pymunk.Circle(body, cfg.player_radius)
        shape.friction = 0.0
        shape.elasticity = 0.0
        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        control.position = (x, y)
        drive = pymunk.PivotJoint(control, body, (0.0, 0.0), (0.0, 0.0))
        drive.max_bias = 0.0
        drive.max_force = cfg.drive_max_force
        self.space.add(body, shape, control, drive)
        self.players.append(body)
        self.controls.append(control)

    def __del__(self) -> None:
        # drop the raw pointers before pymunk's objects go
        self._cp_controls = self._cp_players = []

    # --- commands -------------------------------------------------------------
    def drive(self, player: int, vx: float, vy: float) -> None:
        """Command ``player`` to move at ``(vx, vy)`` m/s, force-limited (KEEP-3)."""
        _lib.cpBodySetVelocity(self._cp_controls[player], (vx, vy))  # controls[player].velocity = ...

    def set_ball_velocity(self, vx: float, vy: float) -> None:
        """Set the ball's velocity: what a kick does (KEEP-7)."""
        _lib.cpBodySetVelocity(self._cp_ball, (vx, vy))

    def step(self, dt: float, substeps: int = 1) -> None:
        """Advance ``dt`` seconds in ``substeps`` equal physics steps."""
        h = dt / substeps
        step = _lib.cpSpaceStep
        space = self._cp_space
        for _ in range(substeps):
            step(space, h)

    # --- state ------------------------------------------------------------------
    def player_xy(self, player: int) -> XY:
        """The position of ``player`` now."""
        p = _lib.cpBodyGetPosition(self._cp_players[player])
        return (p.x, p.y)

    def player_v(self, player: int) -> XY:
        """The velocity of ``player`` now."""
        v = _lib.cpBodyGetVelocity(self._cp_players[player])
        return (v.x, v.y)

    def ball_xy(self) -> XY:
        """The ball's position now."""
        p = _lib.cpBodyGetPosition(self._cp_ball)
        return (p.x, p.y)

    def ball_v(self) -> XY:
        """The ball's velocity now."""
        v = _lib.cpBodyGetVelocity(self._cp_ball)
        return (v.x, v.y)

    def state(self) -> tuple[list[float], list[float], list[float], list[float], XY, XY]:
        """``(xs, ys, vxs, vys, ball_xy, ball_v)`` of every player and the ball, read at once."""
        get_p, get_v = _lib.cpBodyGetPosition, _lib.cpBodyGetVelocity
        xs, ys, vxs, vys = [], [], [], []
        for b in self._cp_players:
            p, v = get_p(b), get_v(b)
            xs.append(p.x)
            ys.append(p.y)
            vxs.append(v.x)
            vys.append(v.y)
        bp, bv = get_p(self._cp_ball), get_v(self._cp_ball)
        return xs, ys, vxs, vys, (bp.x, bp.y), (bv.x, bv.y)
