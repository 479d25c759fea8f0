"""The pymunk world of one trial: a walled field, three round robots and a ball (SOC-3 … SOC-6).

The world is the shared field model, :class:`xol.sim.field.Field`, with
the soccer constants (:func:`field_config`): the robots are its players,
discs pulled by force-limited pivot joints toward kinematic control bodies
(SOC-4); the ball is a disc with a force-limited pivot joint to the static
body, its rolling friction (SOC-5); four walls close the field.  No Python
runs inside a step.  What this module adds is the task's: a robot's heading,
set directly by a turn (turning a disc moves no geometry, so it cannot push
anything through a wall); the kick (SOC-6); the movement noise of a step
(SOC-7); and the poses (SOC-11).

The world is built anew for every trial (SOC-3): pymunk keeps a contact cache
in a space, and a reused space does not replay a trial bit for bit.
:class:`LeanWorld`, the fast env's, is built on :class:`xol.sim.field.LeanField`:
the parts nobody reads (walls, control bodies, joints) are bare Chipmunk
objects.  The fast step reads and writes the bodies' position, velocity and
angle in place (:func:`body_view`).
"""

from __future__ import annotations

import functools
import math

import pymunk
from pymunk._chipmunk_cffi import ffi as _ffi
from pymunk._chipmunk_cffi import lib as _lib

from xol.sim.field import Field, FieldConfig, LeanField

from .config import SoccerConfig
from .geometry import Poses, ball_at_feet

__all__ = ["World", "LeanWorld", "field_config", "chipmunk", "BODY_LAYOUT", "body_view"]


def field_config(config: SoccerConfig) -> FieldConfig:
    """The constants of the shared field model for ``config`` (SOC-3, SOC-4, SOC-5).

    The robots are the field's players; the ball's rolling friction is the
    force ``rolling_friction * ball_mass * gravity``; nothing damps.
    """
    last = _LAST_FIELD
    if last[0] is not config:  # an env resets with one config object: skip hashing it every time
        last[:] = [config, _field_config(config)]
    return last[1]


_LAST_FIELD: list = [None, None]


@functools.lru_cache(maxsize=64)
def _field_config(cfg: SoccerConfig) -> FieldConfig:
    return FieldConfig(
        player_radius=cfg.robot_radius,
        player_mass=cfg.robot_mass,
        drive_max_force=cfg.drive_max_force,
        player_elasticity=cfg.robot_elasticity,
        ball_mass=cfg.ball_mass,
        ball_radius=cfg.ball_radius,
        ball_elasticity=cfg.ball_elasticity,
        rolling_force=cfg.rolling_friction * cfg.ball_mass * cfg.gravity,
        contact_friction=cfg.contact_friction,
        walls=(cfg.field_length, cfg.field_width, cfg.wall_thickness),
        wall_elasticity=cfg.wall_elasticity,
        damping=1.0,
        collision_slop=cfg.collision_slop,
        iterations=cfg.solver_iterations,
    )


class World:
    """The bodies and the space of one trial.

    Parameters
    ----------
    config : SoccerConfig
    poses : Poses
        Initial poses; the ball starts at rest.

    Attributes
    ----------
    field : xol.sim.field.Field
        The shared field model the trial is played on.
    space : pymunk.Space
    robots : list of pymunk.Body
        ``[learner_0, learner_1, opponent]``: the field's players.
    controls : list of pymunk.Body
        The kinematic body driving each robot through a force-limited pivot joint, in the order of ``robots``.
    ball : pymunk.Body
    """

    #: The field model the world is built on.
    _field_class: type[Field] = Field

    def __init__(self, config: SoccerConfig, poses: Poses) -> None:
        self.config = config
        robots = poses[:3]
        self.field = field = self._field_class(
            field_config(config), [(x, y) for x, y, _ in robots], poses.ball, [theta for _, _, theta in robots]
        )
        self.space = field.space
        self.robots = field.players
        self.controls = field.controls
        self.ball = field.ball
        #: commanded drive velocities (without noise), one per robot
        self.commands = [(0.0, 0.0)] * 3
        self._cp = (field._cp_space, *field._cp_players, *field._cp_controls, field._cp_ball)

    def close(self) -> None:
        """Take the world apart now (SOC-3): the raw pointers dropped, the field closed.

        :meth:`xol.sim.field.Field.close` empties its space.

        The env calls it when a reset replaces the world; afterwards the world
        is not stepped again.
        """
        self._cp = ()
        field = self.__dict__.get("field")
        if field is not None:
            field.close()

    def __del__(self) -> None:
        # the fallback for a world nobody closed
        self.close()

    # --- commands ---------------------------------------------------------------
    def drive(self, robot: int, vx: float, vy: float) -> None:
        """Command robot ``robot`` to move at ``(vx, vy)``, force-limited (SOC-4); :meth:`step` applies it."""
        self.commands[robot] = (vx, vy)

    def turn(self, robot: int, angle: float) -> None:
        """Turn robot ``robot`` by ``angle`` radians (SOC-4)."""
        self.robots[robot].angle += angle

    def kick(self, robot: int, speed: float, angle_noise: float) -> bool:
        """Kick the ball along the heading (plus ``angle_noise``) at ``speed`` if at feet (SOC-6).

        Returns whether the kick connected.  A connecting kick sets the ball's
        velocity, so repeated kicks do not add up.
        """
        body = self.robots[robot]
        pose = (body.position.x, body.position.y, body.angle)
        ball = self.ball.position
        if not ball_at_feet(pose, (ball.x, ball.y), self.config):
            return False
        direction = body.angle + angle_noise
        self.field.set_ball_velocity(speed * math.cos(direction), speed * math.sin(direction))
        return True

    def step(self, noise: list[float]) -> None:
        """Advance one time step ``dt`` with movement noise (SOC-1, SOC-7).

        Parameters
        ----------
        noise : list of float
            Eight velocity perturbations in m/s: ``(vx, vy)`` for each robot's
            drive, then for the ball.
        """
        field = self.field
        for i, (vx, vy) in enumerate(self.commands):
            field.drive(i, vx + noise[2 * i], vy + noise[2 * i + 1])
        vx, vy = field.ball_v()
        field.set_ball_velocity(vx + noise[6], vy + noise[7])
        field.step(self.config.dt)

    # --- the fast twin's handles -----------------------------------------------
    def handles(self) -> tuple:
        """The Chipmunk pointers the env's fast step passes to :data:`chipmunk` functions.

        ``(space, learner_0, learner_1, opponent, control_0, control_1,
        control_2, ball)``.  Calling Chipmunk directly (``cpBodySetVelocity``
        is exactly what the ``Body.velocity`` setter calls, ``cpSpaceStep``
        what ``Space.step`` calls) skips pymunk's per-call checks; the world
        is the same.  Use them only while this world lives and never keep
        them: :meth:`close` frees the bare objects, and a space pointer held
        past the space lets pymunk free its bodies in an order Chipmunk
        refuses (it aborts); the world drops its own copy when it closes.  Only for a world
        without callbacks or bodies added during a step (this one has none).
        """
        return self._cp

    def views(self) -> tuple[tuple, tuple[int, int, int]]:
        """Views of the bodies' state for the env's fast step, and their layout ``(P, V, A)``.

        ``(learner_0, learner_1, opponent, control_0, control_1, control_2,
        ball)``, each :func:`body_view` of its body, indexed as
        :data:`BODY_LAYOUT` says; where that is None (a pymunk build whose
        layout was not recognised), ``CallView`` objects, which do the
        same through Chipmunk calls.  The same rules as for :meth:`handles`:
        only while this world lives, never kept.
        """
        if BODY_LAYOUT is None:
            return tuple(CallView(b) for b in self._cp[1:]), CallView.LAYOUT
        return tuple(body_view(b) for b in self._cp[1:]), BODY_LAYOUT

    # --- state ------------------------------------------------------------------
    def poses(self) -> Poses:
        """The true poses of the four bodies now (SOC-11)."""
        (a, b, c), ball = self.robots, self.ball.position
        pa, pb, pc = a.position, b.position, c.position
        return Poses((pa.x, pa.y, a.angle), (pb.x, pb.y, b.angle), (pc.x, pc.y, c.angle), (ball.x, ball.y))


class LeanWorld(World):
    """:class:`World` on :class:`xol.sim.field.LeanField`: the fast env's world (SOC-3).

    The walls, the three control bodies and the four pivot joints are bare
    Chipmunk objects, made and added by the calls pymunk's constructors and
    setters make, in the same order, so the simulation is the same bit for
    bit (the tests run it against :class:`World`); ``controls`` holds the
    bare ``cpBody`` pointers.  :meth:`~World.close` removes and frees the
    bare objects, before pymunk's own leave the space.
    """

    _field_class = LeanField


#: The Chipmunk library under pymunk (its C functions through cffi), for the env's fast step.
chipmunk = _lib

# --- the bodies' state as memory --------------------------------------------------
# Each Chipmunk call through cffi costs a few hundred nanoseconds, most of it
# converting the cpVect struct to and from Python; the fast step makes a dozen
# per physics step.  A cpBody keeps its position, velocity and angle as plain
# doubles (``p``, ``v``, ``a`` of chipmunk_structs.h), so a memoryview over
# the struct reads and writes them directly, at the cost of an index.  The
# struct is opaque to pymunk's cffi, so the offsets are found once at import
# by setting known values through the API and locating them (and checked
# with a second set); if they are not found, :data:`BODY_LAYOUT` is None and
# the env calls Chipmunk instead.  Writing ``v`` or ``a`` directly skips what
# ``cpBodySetVelocity`` and ``cpBodySetAngle`` do besides: ``cpBodyActivate``
# (resetting sleep timers, which nothing reads while sleeping is off, as it is
# here: the space's ``sleep_time_threshold`` stays infinite) and, for the
# angle, the body's transform, which the next step recomputes from ``p`` and
# ``a`` when it moves the body, before any shape or joint reads it.
_PROBE_DOUBLES = 24


def _probe_layout() -> tuple[int, int, int] | None:
    """The offsets, in doubles, of a cpBody's ``p``, ``v`` and ``a``, or None if they cannot be located."""
    try:
        found: tuple[int, int, int] | None = None
        for px, py, vx, vy, a in ((1.25, -2.5, 3.75, 4.125, 0.3125), (-7.0625, 0.5625, -0.875, 6.5, -1.8125)):
            body = pymunk.Body(1.0, math.inf)
            _lib.cpBodySetPosition(body._body, (px, py))
            _lib.cpBodySetVelocity(body._body, (vx, vy))
            _lib.cpBodySetAngle(body._body, a)
            view = body_view(body._body)
            values = list(view)
            P, V, A = offsets = (values.index(px), values.index(vx), values.index(a))
            if values[P + 1] != py or values[V + 1] != vy or found not in (None, offsets):
                return None
            view[V] = vy  # a write lands where the API reads
            if _lib.cpBodyGetVelocity(body._body).x != vy:
                return None
            found = offsets
        return found
    except (ValueError, TypeError, AttributeError):  # pragma: no cover - another pymunk build
        return None


def body_view(cp_body) -> memoryview[float]:
    """The first doubles of the cpBody ``cp_body`` as a writable memoryview (see :data:`BODY_LAYOUT`)."""
    return memoryview(_ffi.buffer(_ffi.cast("char *", cp_body), _PROBE_DOUBLES * 8)).cast("d")


class CallView:
    """What :func:`body_view` gives, through ``cpBodyGet*`` and ``cpBodySet*`` calls: the fallback.

    Indexed by :attr:`LAYOUT`: 0 and 1 the position (read only), 2 and 3 the
    velocity, 4 the angle.
    """

    __slots__ = ("_body",)
    #: ``(P, V, A)`` of this view.
    LAYOUT = (0, 2, 4)

    def __init__(self, cp_body) -> None:
        self._body = cp_body

    def __getitem__(self, i: int) -> float:
        if i == 4:
            return _lib.cpBodyGetAngle(self._body)
        v = (_lib.cpBodyGetPosition if i < 2 else _lib.cpBodyGetVelocity)(self._body)
        return v.y if i % 2 else v.x

    def __setitem__(self, i: int, value: float) -> None:
        if i == 4:
            _lib.cpBodySetAngle(self._body, value)
            return
        if i not in (2, 3):
            raise IndexError("the position is not written through a view")
        v = _lib.cpBodyGetVelocity(self._body)
        _lib.cpBodySetVelocity(self._body, (v.x, value) if i == 3 else (value, v.y))


#: ``(P, V, A)``: the indices in :func:`body_view` of a body's position ``x`` (``y`` follows),
#: velocity ``x`` (``y`` follows) and angle; None if this pymunk build's layout was not recognised.
BODY_LAYOUT = _probe_layout()
