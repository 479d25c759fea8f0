"""The pymunk world of one trial: a walled field, three round robots and a ball (SOC-3 … SOC-6).

No Python runs inside ``Space.step``: both the robots' drive and the ball's
rolling friction are force-limited pymunk joints (the "top-down friction"
idiom of pymunk's tank demo), so the solver applies them in C.

- A robot is a dynamic disc of infinite moment of inertia (contacts do not
  spin it).  It translates by a :class:`pymunk.PivotJoint` to a kinematic
  *control body* whose velocity is the commanded one; the joint has
  ``max_bias = 0`` (no position correction) and ``max_force =
  drive_max_force``, so the robot is pulled toward the commanded velocity by
  at most that force and is stopped by walls and other robots like any body.
- Its heading is set directly by a turn: turning a disc moves no geometry,
  so it cannot push anything through a wall.
- The ball has a :class:`pymunk.PivotJoint` to the static body with
  ``max_bias = 0`` and ``max_force = rolling_friction * ball_mass *
  gravity``: a constant deceleration ``rolling_friction * gravity`` until it
  stops, which is Coulomb rolling resistance (SOC-5).

The world is built anew for every trial (SOC-3): pymunk keeps a contact cache
in a space, and a reused space does not replay a trial bit for bit.  Because
it is built thousands of times in a run, the shapes', bodies' and joints'
properties are set by the Chipmunk calls their pymunk setters make
(``cpShapeSetElasticity`` for ``shape.elasticity = e``, and so on), which
skips pymunk's Python attribute machinery; the world is the same.
:class:`LeanWorld`, the fast env's, goes further: the parts nobody reads
(walls, control bodies, joints) are bare Chipmunk objects.  The fast step
reads and writes the bodies' position, velocity and angle in place
(:func:`body_view`).
"""

from __future__ import annotations

import math
import weakref
from typing import Any

import pymunk
from pymunk._chipmunk_cffi import ffi as _ffi
from pymunk._chipmunk_cffi import lib as _lib

from .config import SoccerConfig
from .geometry import Poses, ball_at_feet

__all__ = ["World", "LeanWorld", "chipmunk", "BODY_LAYOUT", "body_view"]


def _add(space: pymunk.Space, bodies: tuple, shapes: tuple, constraints: tuple) -> None:
    """``space.add(*bodies, *shapes, *constraints)`` for new objects of a world under construction.

    What pymunk's ``Space.add`` does for them (pymunk 7.4, ``Space._add_body``,
    ``_add_shape``, ``_add_constraint``: bodies first, then the rest in
    order), without its checks, which cost more than the Chipmunk calls here
    and cannot fail for a world built by :class:`World`.  An object that is
    not a pymunk one is a bare Chipmunk pointer (:class:`LeanWorld`) and is
    only added in C.  The tests hold the result equal to ``Space.add``'s: the
    same objects known to the space, the same trials.
    """
    ref = weakref.ref(space)
    cp_space = space._space
    # (objects, their pymunk class, the space's registry of them, the Chipmunk add, the pointer's attribute)
    groups: tuple[tuple[Any, type, dict[Any, None], Any, str], ...] = (
        (bodies, pymunk.Body, space._bodies, _lib.cpSpaceAddBody, "_body"),
        (shapes, pymunk.Shape, space._shapes, _lib.cpSpaceAddShape, "_shape"),
        (constraints, pymunk.Constraint, space._constraints, _lib.cpSpaceAddConstraint, "_constraint"),
    )
    for objects, kind, known, add, pointer in groups:
        for obj in objects:
            if isinstance(obj, kind):
                if kind is not pymunk.Constraint:  # a constraint keeps no reference to its space
                    _set_attribute(obj, "_space", ref)  # obj._space = ref, past pymunk's Python __setattr__
                known[obj] = None
                obj = getattr(obj, pointer)
            add(cp_space, obj)


_set_attribute = object.__setattr__


def _pointer(obj):
    """The Chipmunk pointer of a pymunk body, or ``obj`` itself if it is one already."""
    return obj._body if isinstance(obj, pymunk.Body) else obj


class World:
    """The bodies and the space of one trial.

    Parameters
    ----------
    config : SoccerConfig
    poses : Poses
        Initial poses; the ball starts at rest.

    Attributes
    ----------
    space : pymunk.Space
    robots : list of pymunk.Body
        ``[learner_0, learner_1, opponent]``.
    controls : list of pymunk.Body
        The kinematic body driving each robot through a force-limited pivot joint, in the order of ``robots``.
    ball : pymunk.Body
    """

    def __init__(self, config: SoccerConfig, poses: Poses) -> None:
        self.config = config
        space = pymunk.Space()
        space.solver_mode = pymunk.SolverMode.BASELINE  # explicit: a later default may differ
        space.iterations = config.solver_iterations
        space.collision_slop = config.collision_slop
        space.gravity = (0.0, 0.0)
        space.damping = 1.0
        self.space = space
        self._add_walls()
        self.robots: list[pymunk.Body] = []
        self.controls: list[pymunk.Body] = []
        for x, y, theta in poses[:3]:
            self._add_robot(x, y, theta)
        self.ball = self._add_ball(*poses.ball)
        #: commanded drive velocities (without noise), one per robot
        self.commands = [(0.0, 0.0)] * 3
        space._bodies_to_check.clear()  # what Space.step checks once: the masses above are valid
        self._cp = (
            space._space,
            *(b._body for b in self.robots),
            *(_pointer(c) for c in self.controls),
            self.ball._body,
        )

    def __del__(self) -> None:
        # drop the raw pointers before pymunk's objects go, so pymunk frees in its own order
        self._cp = ()

    # --- construction ---------------------------------------------------------
    def _add_walls(self) -> None:
        cfg = self.config
        h = cfg.wall_thickness / 2
        # the wall centre lines lie h outside the field; extending them by the
        # full thickness closes the corners
        X, Y = cfg.field_length / 2 + h, cfg.field_width / 2 + h
        X2, Y2 = X + h, Y + h
        static = self.space.static_body
        for a, b in (((-X2, -Y), (X2, -Y)), ((-X2, Y), (X2, Y)), ((-X, -Y2), (-X, Y2)), ((X, -Y2), (X, Y2))):
            _add(self.space, (), (self._wall(static, a, b, h),), ())  # self.space.add(wall)

    def _wall(self, static: pymunk.Body, a, b, h: float):
        """A wall segment of the static body, not yet added."""
        wall = pymunk.Segment(static, a, b, h)
        _lib.cpShapeSetElasticity(wall._shape, self.config.wall_elasticity)  # wall.elasticity = ...
        _lib.cpShapeSetFriction(wall._shape, self.config.contact_friction)  # wall.friction = ...
        return wall

    def _kinematic(self, x: float, y: float):
        """A kinematic body at ``(x, y)`` (a robot's control body), not yet added."""
        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        _lib.cpBodySetPosition(control._body, (x, y))  # control.position = (x, y)
        return control

    def _pivot(self, a, b: pymunk.Body, max_force: float):
        """A pivot joint of ``a`` and ``b`` at their centres, without bias, limited to ``max_force``; not yet added."""
        joint = pymunk.PivotJoint(a, b, (0.0, 0.0), (0.0, 0.0))
        _lib.cpConstraintSetMaxBias(joint._constraint, 0.0)  # joint.max_bias = 0.0
        _lib.cpConstraintSetMaxForce(joint._constraint, max_force)  # joint.max_force = ...
        return joint

    def _add_robot(self, x: float, y: float, theta: float) -> None:
        cfg = self.config
        body = pymunk.Body(cfg.robot_mass, math.inf)
        _lib.cpBodySetPosition(body._body, (x, y))  # body.position = (x, y)
        _lib.cpBodySetAngle(body._body, theta)  # body.angle = theta
        shape = pymunk.Circle(body, cfg.robot_radius)
        _lib.cpShapeSetElasticity(shape._shape, cfg.robot_elasticity)
        _lib.cpShapeSetFriction(shape._shape, cfg.contact_friction)
        control = self._kinematic(x, y)
        drive = self._pivot(control, body, cfg.drive_max_force)
        _add(self.space, (body, control), (shape,), (drive,))  # self.space.add(body, shape, control, drive)
        self.robots.append(body)
        self.controls.append(control)

    def _add_ball(self, x: float, y: float) -> pymunk.Body:
        cfg = self.config
        body = pymunk.Body(cfg.ball_mass, math.inf)
        _lib.cpBodySetPosition(body._body, (x, y))
        shape = pymunk.Circle(body, cfg.ball_radius)
        _lib.cpShapeSetElasticity(shape._shape, cfg.ball_elasticity)
        _lib.cpShapeSetFriction(shape._shape, cfg.contact_friction)
        friction = self._pivot(self.space.static_body, body, cfg.rolling_friction * cfg.ball_mass * cfg.gravity)
        _add(self.space, (body,), (shape,), (friction,))  # self.space.add(body, shape, friction)
        return body

    # --- commands ---------------------------------------------------------------
    def drive(self, robot: int, vx: float, vy: float) -> None:
        """Command robot ``robot`` to move at ``(vx, vy)``, force-limited (SOC-4)."""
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
        self.ball.velocity = (speed * math.cos(direction), speed * math.sin(direction))
        return True

    def step(self, noise: list[float]) -> None:
        """Advance one time step ``dt`` with movement noise (SOC-1, SOC-7).

        Parameters
        ----------
        noise : list of float
            Eight velocity perturbations in m/s: ``(vx, vy)`` for each robot's
            drive, then for the ball.
        """
        for control, (vx, vy), i in zip(self.controls, self.commands, (0, 2, 4)):
            control.velocity = (vx + noise[i], vy + noise[i + 1])
        v = self.ball.velocity
        self.ball.velocity = (v.x + noise[6], v.y + noise[7])
        self.space.step(self.config.dt)

    # --- the fast twin's handles -----------------------------------------------
    def handles(self) -> tuple:
        """The Chipmunk pointers the env's fast step passes to :data:`chipmunk` functions.

        ``(space, learner_0, learner_1, opponent, control_0, control_1,
        control_2, ball)``.  Calling Chipmunk directly (``cpBodySetVelocity``
        is exactly what the ``Body.velocity`` setter calls, ``cpSpaceStep``
        what ``Space.step`` calls) skips pymunk's per-call checks; the world
        is the same.  Use them only while this world lives and never keep
        them: pymunk frees the C objects in an order of its own when the
        world goes, and a pointer held elsewhere breaks it (Chipmunk aborts);
        the world drops its own copy first (``__del__``).  Only for a world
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
    """:class:`World` with the parts nobody reads as bare Chipmunk objects: the fast env's world (SOC-3).

    Building a world is most of a reset, and most of that is pymunk's Python
    around each object.  Here the four walls, the three control bodies and
    the four pivot joints are made, set and added by the very Chipmunk calls
    pymunk's constructors and setters make (``cpSegmentShapeNew``,
    ``cpBodyNewKinematic``, ``cpPivotJointNew2``, ...; only pymunk's user
    data pointer is not set: Chipmunk never reads it), in the same order, so
    the simulation is the same bit for bit (the tests run it against
    :class:`World`).  The space, the static body, the robots and the ball
    are pymunk objects as in :class:`World`; ``controls`` holds the bare
    ``cpBody`` pointers, and ``space.shapes``, ``space.bodies`` and
    ``space.constraints`` list the pymunk objects only.  The bare objects are
    removed and freed with the world, before pymunk frees its own.
    """

    def __init__(self, config: SoccerConfig, poses: Poses) -> None:
        self._bare: list[tuple] = []  # (remove, free, pointer), in the order made
        super().__init__(config, poses)

    def __del__(self) -> None:
        self._cp = ()
        bare = getattr(self, "_bare", None)
        space = getattr(self, "space", None)
        if not bare or space is None:
            return
        cp_space = space._space
        # the reverse of the order made: a joint goes before the bodies it joins
        for remove, free, pointer in reversed(bare):
            remove(cp_space, pointer)
            free(pointer)
        self._bare = []

    def _wall(self, static: pymunk.Body, a, b, h: float):
        wall = _lib.cpSegmentShapeNew(static._body, a, b, h)
        _lib.cpShapeSetElasticity(wall, self.config.wall_elasticity)
        _lib.cpShapeSetFriction(wall, self.config.contact_friction)
        self._bare.append((_lib.cpSpaceRemoveShape, _lib.cpShapeFree, wall))
        return wall

    def _kinematic(self, x: float, y: float):
        control = _lib.cpBodyNewKinematic()
        _lib.cpBodySetPosition(control, (x, y))
        self._bare.append((_lib.cpSpaceRemoveBody, _lib.cpBodyFree, control))
        return control

    def _pivot(self, a, b: pymunk.Body, max_force: float):
        joint = _lib.cpPivotJointNew2(_pointer(a), b._body, (0.0, 0.0), (0.0, 0.0))
        _lib.cpConstraintSetMaxBias(joint, 0.0)
        _lib.cpConstraintSetMaxForce(joint, max_force)
        self._bare.append((_lib.cpSpaceRemoveConstraint, _lib.cpConstraintFree, joint))
        return joint

    def step(self, noise: list[float]) -> None:
        """:meth:`World.step`, the control bodies' velocities set by ``cpBodySetVelocity`` (what the setter calls)."""
        for control, (vx, vy), i in zip(self.controls, self.commands, (0, 2, 4)):
            _lib.cpBodySetVelocity(control, (vx + noise[i], vy + noise[i + 1]))
        v = self.ball.velocity
        self.ball.velocity = (v.x + noise[6], v.y + noise[7])
        self.space.step(self.config.dt)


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
