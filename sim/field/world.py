"""The pymunk world of one episode: round players, a ball and, if the task has them, walls (KEEP-3, SOC-3 … SOC-5).

Glossary: ``dt`` one physics step (s), ``r`` radius (m), ``v`` velocity (m/s).

- A player is a dynamic disc of infinite moment of inertia (contacts do not
  spin it).  It translates by a :class:`pymunk.PivotJoint` to a kinematic
  *control body* whose velocity is the commanded one; the joint has
  ``max_bias = 0`` (no position correction) and ``max_force =
  drive_max_force``, so the player is pulled toward the commanded velocity
  with at most that force and is stopped by walls and other players like
  any body.  No Python runs inside a step: the solver applies the joint in C.
- The ball is a body of ``ball_mass``.  With ``ball_radius = 0`` it has no
  shape: it touches nobody (keepaway's players reach it by kicking, which
  sets its velocity).  With ``ball_radius > 0`` it is a disc that bounces
  off players and walls (the soccer pass task).  With ``rolling_force > 0``
  it has a pivot joint to the static body, without bias and limited to that
  force: a constant deceleration until it stops, Coulomb rolling resistance
  (the "top-down friction" idiom of pymunk's tank demo; SOC-5).
- Every body slows by the space's ``damping``, a fraction of its velocity
  kept per second, which is how the RoboCup soccer server's ``ball_decay``
  acts per cycle; the players' drive joints make up for it within the force
  limit.
- ``walls = (length, width, thickness)`` closes the rectangle ``|x| <=
  length / 2, |y| <= width / 2`` by four static segments lying outside it.
- The world is built anew for every episode: a pymunk space keeps a contact
  cache, and a reused space does not replay an episode bit for bit.  The
  solver mode is set explicitly and the collision slop is in metres.  The
  old one is emptied by :meth:`Field.close` before it goes, not left to the
  order in which pymunk and the garbage collector free it.

Chipmunk moves the bodies by their velocities before it solves the joints
and contacts of a step, so a new command shows in the positions from the
second step on: a lag of one step, which a task keeps small with substeps.

Because a world is built thousands of times in a run, the shapes', bodies'
and joints' properties are set by the Chipmunk calls their pymunk setters
make (``cpShapeSetElasticity`` for ``shape.elasticity = e``, and so on),
and the objects are added by ``_add``, which skips pymunk's checks; the
world is the same.  :class:`LeanField` goes further: the parts nobody reads
(walls, control bodies, joints) are bare Chipmunk objects.  The order in
which the objects are made and added (walls, then each player, then the
ball) fixes the ids Chipmunk gives them, and so the order its solver visits
contacts in: changing it changes the trajectories.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import pymunk
from pymunk._chipmunk_cffi import lib as _lib

__all__ = ["Field", "FieldConfig", "LeanField"]

XY = tuple[float, float]


@dataclass(frozen=True)
class FieldConfig:
    """The physical constants of a field (SI units); the defaults are keepaway's open field.

    A task builds it from its own configuration, which checks every value
    (KEEP-2, SOC-2, SOC-3); it is not checked again here.
    """

    #: Radius of every player's disc.
    player_radius: float = 0.3
    #: Mass of every player.
    player_mass: float = 60.0
    #: Force limit of the drive joint (N).
    drive_max_force: float = 3600.0
    #: Elasticity of a player's shape; a contact's restitution is the product of both shapes' values.
    player_elasticity: float = 0.0
    #: Mass of the ball (without a shape, only a kick's bookkeeping sees it).
    ball_mass: float = 0.45
    #: Radius of the ball's disc; 0: the ball has no shape and touches nobody.
    ball_radius: float = 0.0
    #: Elasticity of the ball's shape (with ``ball_radius > 0``).
    ball_elasticity: float = 0.0
    #: Force limit of the ball's joint to the static body (N), its rolling resistance; 0: no joint.
    rolling_force: float = 0.0
    #: Coulomb friction of every shape (players, ball, walls).
    contact_friction: float = 0.0
    #: ``(length, width, thickness)`` of the walls closing the field; None: an open field.
    walls: tuple[float, float, float] | None = None
    #: Elasticity of the walls.
    wall_elasticity: float = 0.0
    #: Fraction of every body's velocity kept after one second (pymunk's ``Space.damping``).
    damping: float = 1.0
    #: Allowed overlap of shapes, in metres; pymunk's default 0.1 is sized for pixels.
    collision_slop: float = 0.005
    #: Iterations of the solver per step.
    iterations: int = 10


def _add(space: pymunk.Space, bodies: tuple, shapes: tuple, constraints: tuple) -> None:
    """``space.add(*bodies, *shapes, *constraints)`` for new objects of a field under construction.

    What pymunk's ``Space.add`` does for them (pymunk 7.4, ``Space._add_body``,
    ``_add_shape``, ``_add_constraint``: bodies first, then the rest in
    order), without its checks, which cost more than the Chipmunk calls here
    and cannot fail for a field built by :class:`Field`.  An object that is
    not a pymunk one is a bare Chipmunk pointer (:class:`LeanField`) and is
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


class Field:
    """The bodies and the space of one episode.

    Parameters
    ----------
    config : FieldConfig
    players : sequence of (x, y)
        The players' initial positions, at rest.
    ball : (x, y)
        The ball's initial position, at rest.
    headings : sequence of float, optional
        The players' initial headings (radians); without it Chipmunk's 0.

    Attributes
    ----------
    space : pymunk.Space
    players : list of pymunk.Body
    controls : list
        The kinematic body driving each player, in the order of ``players``:
        a ``pymunk.Body`` (a bare ``cpBody`` pointer in :class:`LeanField`).
    ball : pymunk.Body

    A field is taken apart by :meth:`close` when the episode is over.
    """

    #: Whether :meth:`close` has run.
    _closed = False
    #: Chipmunk, for :meth:`close`.
    _chipmunk = _lib

    def __init__(
        self, config: FieldConfig, players: Sequence[XY], ball: XY, headings: Sequence[float] | None = None
    ) -> None:
        self.config = config
        space = pymunk.Space()
        space.solver_mode = pymunk.SolverMode.BASELINE  # explicit: a later default may differ
        space.iterations = config.iterations
        space.collision_slop = config.collision_slop
        space.gravity = (0.0, 0.0)
        space.damping = config.damping
        self.space = space
        self._space_ref = weakref.ref(space)  # dead only while the collector frees the space (close)
        if config.walls is not None:
            self._add_walls(*config.walls)
        self.players: list[pymunk.Body] = []
        self.controls: list = []
        for i, (x, y) in enumerate(players):
            self._add_player(float(x), float(y), None if headings is None else headings[i])
        self.ball = self._add_ball(float(ball[0]), float(ball[1]))
        space._bodies_to_check.clear()  # what Space.step checks once: the masses above are valid
        # raw Chipmunk handles for the per-step calls (what the pymunk setters and getters call)
        self._cp_space = space._space
        self._cp_players = [p._body for p in self.players]
        self._cp_controls = [_pointer(c) for c in self.controls]
        self._cp_ball = self.ball._body

    def close(self) -> None:
        """Take the field apart now: every object out of the space, the raw pointers dropped (KEEP-3, SOC-3).

        The joints go first, then the shapes, then the bodies (the static
        body too), each by the Chipmunk removal ``Space.remove`` makes, so at
        no point does the space hold an object naming one that has left
        (:class:`LeanField`'s bare objects first, in the reverse of the order
        made).  Both tasks call it when they replace a field, and ``__del__``
        when a field goes without it.  Afterwards the space is empty and the
        field is not stepped or read again (its pymunk bodies keep their last
        state); closing twice does nothing.

        Why not leave it to pymunk: pymunk's bodies, shapes and joints sit
        in reference cycles, freed by the garbage collector, and pymunk frees
        a space by walking it with the space locked, running Python for every
        object it finds.  When the space's raw pointer outlived the space
        object (a field's own handle did, and the fast step's handles may),
        its bodies were garbage by the time the walk ran, so a collection
        starting inside the walk freed a body of the very space, whose
        removal Chipmunk refuses in a locked space: it aborted the process.
        An empty space is walked without running Python.

        A field the collector frees (one in a reference cycle) may find its
        space's objects freed already, in any order: then only what no pymunk
        object owns (:class:`LeanField`'s bare objects) is removed, each if
        still in the space, and pymunk frees the rest, which nothing else
        runs inside then (collections do not nest).
        """
        if self._closed:
            return
        self._closed = True
        self._cp_controls = self._cp_players = []
        self._cp_space = self._cp_ball = None
        space = self.__dict__.get("space")
        if space is None:  # __init__ failed before the space was made
            return
        self._remove_bare(space._space)
        alive = self._space_ref() is space  # dead: the collector is freeing the space, pymunk's objects are its
        if not alive:
            return
        # a live space holds its pymunk objects, so none of them has been freed
        self._remove_pymunk(space)

    def _remove_pymunk(self, space: pymunk.Space) -> None:
        """``space.remove(*constraints)``, then ``(*shapes)``, then ``(*bodies)``, and the static body out too.

        What pymunk's ``Space.remove`` does for a field's objects (pymunk 7.4,
        ``Space._remove_constraint``, ``_remove_shape``, ``_remove_body``),
        without its checks and its record of removed shapes, which only a next
        step reads: the objects in the space's registries are the ones
        ``_add`` added, in the space.  The static body (made only if a wall or
        the ball's joint asked for it) is in no registry.  The tests hold the
        result to an empty space.  Chipmunk is reached through the class, which
        outlives the module's globals at interpreter exit.
        """
        cp, cp_space, set_attribute = self._chipmunk, space._space, object.__setattr__
        groups: tuple[tuple[dict[Any, None], Any, str], ...] = (
            (space._constraints, cp.cpSpaceRemoveConstraint, "_constraint"),
            (space._shapes, cp.cpSpaceRemoveShape, "_shape"),
            (space._bodies, cp.cpSpaceRemoveBody, "_body"),
        )
        for known, remove, pointer in groups:
            for obj in known:
                if pointer != "_constraint":  # a constraint keeps no reference to its space
                    set_attribute(obj, "_space", None)  # obj._space = None, past pymunk's Python __setattr__
                remove(cp_space, getattr(obj, pointer))
            known.clear()
        space._bodies_to_check.clear()
        static = space._static_body
        if static is not None and cp.cpSpaceContainsBody(cp_space, static._body):
            cp.cpSpaceRemoveBody(cp_space, static._body)
            set_attribute(static, "_space", None)

    def _remove_bare(self, cp_space) -> None:
        """Remove and free the objects no pymunk object owns; :class:`Field` has none."""

    def __del__(self) -> None:
        # the fallback for a field nobody closed; it runs before any of the field's attributes is freed
        self.close()

    # --- construction ---------------------------------------------------------
    def _add_walls(self, length: float, width: float, thickness: float) -> None:
        h = thickness / 2
        # the wall centre lines lie h outside the field; extending them by the
        # full thickness closes the corners
        X, Y = length / 2 + h, width / 2 + h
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
        """A kinematic body at ``(x, y)`` (a player's control body), not yet added."""
        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        _lib.cpBodySetPosition(control._body, (x, y))  # control.position = (x, y)
        return control

    def _pivot(self, a, b: pymunk.Body, max_force: float):
        """A pivot joint of ``a`` and ``b`` at their centres, without bias, limited to ``max_force``; not yet added."""
        joint = pymunk.PivotJoint(a, b, (0.0, 0.0), (0.0, 0.0))
        _lib.cpConstraintSetMaxBias(joint._constraint, 0.0)  # joint.max_bias = 0.0
        _lib.cpConstraintSetMaxForce(joint._constraint, max_force)  # joint.max_force = ...
        return joint

    def _add_player(self, x: float, y: float, heading: float | None) -> None:
        cfg = self.config
        body = pymunk.Body(cfg.player_mass, math.inf)
        _lib.cpBodySetPosition(body._body, (x, y))  # body.position = (x, y)
        if heading is not None:
            _lib.cpBodySetAngle(body._body, heading)  # body.angle = heading
        shape = pymunk.Circle(body, cfg.player_radius)
        _lib.cpShapeSetElasticity(shape._shape, cfg.player_elasticity)
        _lib.cpShapeSetFriction(shape._shape, cfg.contact_friction)
        control = self._kinematic(x, y)
        drive = self._pivot(control, body, cfg.drive_max_force)
        _add(self.space, (body, control), (shape,), (drive,))  # self.space.add(body, shape, control, drive)
        self.players.append(body)
        self.controls.append(control)

    def _add_ball(self, x: float, y: float) -> pymunk.Body:
        cfg = self.config
        body = pymunk.Body(cfg.ball_mass, math.inf)
        _lib.cpBodySetPosition(body._body, (x, y))
        shapes: tuple = ()
        if cfg.ball_radius > 0:
            shape = pymunk.Circle(body, cfg.ball_radius)
            _lib.cpShapeSetElasticity(shape._shape, cfg.ball_elasticity)
            _lib.cpShapeSetFriction(shape._shape, cfg.contact_friction)
            shapes = (shape,)
        joints: tuple = ()
        if cfg.rolling_force > 0:
            joints = (self._pivot(self.space.static_body, body, cfg.rolling_force),)
        _add(self.space, (body,), shapes, joints)  # self.space.add(body, *shapes, *joints)
        return body

    # --- commands -------------------------------------------------------------
    def drive(self, player: int, vx: float, vy: float) -> None:
        """Command ``player`` to move at ``(vx, vy)`` m/s, force-limited (KEEP-3, SOC-4)."""
        _lib.cpBodySetVelocity(self._cp_controls[player], (vx, vy))  # controls[player].velocity = ...

    def set_ball_velocity(self, vx: float, vy: float) -> None:
        """Set the ball's velocity: what a kick does (KEEP-7, SOC-6)."""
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


class LeanField(Field):
    """:class:`Field` with the parts nobody reads as bare Chipmunk objects: the faster one to build.

    Building a field is most of a reset, and most of that is pymunk's Python
    around each object.  Here the walls, the control bodies and the pivot
    joints are made, set and added by the very Chipmunk calls pymunk's
    constructors and setters make (``cpSegmentShapeNew``,
    ``cpBodyNewKinematic``, ``cpPivotJointNew2``, ...; only pymunk's user
    data pointer is not set: Chipmunk never reads it), in the same order, so
    the simulation is the same bit for bit (the tests run soccer's
    ``LeanWorld`` against its ``World``).  The space, the static body, the
    players and the ball are pymunk objects as in :class:`Field`;
    ``controls`` holds the bare ``cpBody`` pointers, and ``space.shapes``,
    ``space.bodies`` and ``space.constraints`` list the pymunk objects only.
    :meth:`~Field.close` removes and frees the bare objects before it
    removes pymunk's own.
    """

    def __init__(
        self, config: FieldConfig, players: Sequence[XY], ball: XY, headings: Sequence[float] | None = None
    ) -> None:
        self._bare: list[tuple] = []  # (contains, remove, free, pointer), in the order made
        super().__init__(config, players, ball, headings)

    def _remove_bare(self, cp_space) -> None:
        # before pymunk's objects, in the reverse of the order made: a joint goes before the bodies it joins;
        # each only if still in the space (pymunk's destructors, run first by the collector, may have removed it)
        bare, self._bare = self._bare, []
        for contains, remove, free, pointer in reversed(bare):
            if contains(cp_space, pointer):
                remove(cp_space, pointer)
            free(pointer)

    def _wall(self, static: pymunk.Body, a, b, h: float):
        wall = _lib.cpSegmentShapeNew(static._body, a, b, h)
        _lib.cpShapeSetElasticity(wall, self.config.wall_elasticity)
        _lib.cpShapeSetFriction(wall, self.config.contact_friction)
        self._bare.append((_lib.cpSpaceContainsShape, _lib.cpSpaceRemoveShape, _lib.cpShapeFree, wall))
        return wall

    def _kinematic(self, x: float, y: float):
        control = _lib.cpBodyNewKinematic()
        _lib.cpBodySetPosition(control, (x, y))
        self._bare.append((_lib.cpSpaceContainsBody, _lib.cpSpaceRemoveBody, _lib.cpBodyFree, control))
        return control

    def _pivot(self, a, b: pymunk.Body, max_force: float):
        joint = _lib.cpPivotJointNew2(_pointer(a), b._body, (0.0, 0.0), (0.0, 0.0))
        _lib.cpConstraintSetMaxBias(joint, 0.0)
        _lib.cpConstraintSetMaxForce(joint, max_force)
        self._bare.append((_lib.cpSpaceContainsConstraint, _lib.cpSpaceRemoveConstraint, _lib.cpConstraintFree, joint))
        return joint
