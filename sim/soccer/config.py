"""The one frozen configuration of the soccer pass task (spec/soccer.md, SOC-2).

Every dimension, initial pose and constant of the simulator is a field of
:class:`SoccerConfig`, in SI units (metres, seconds, kilograms, newtons,
radians).  Values the paper gives (§4.1) are marked *paper*; the others are
documented choices, listed with their reasons under "Interpretations" in
``spec/soccer.md``.

Glossary: ``dt`` physics time step, ``r`` radius, ``θ`` heading (radians,
counter-clockwise from +x).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from xol.errors import ConfigError, check_positive, check_whole
from xol.sim.field.config import configure

__all__ = [
    "SoccerConfig",
    "make_config",
    "ACTIONS",
    "STOP",
    "FORWARD",
    "TURN_TO_BALL",
    "TURN_RIGHT",
    "TURN_LEFT",
    "DRIBBLE_KICK",
    "PASS_KICK",
    "LEARNERS",
    "OPPONENT",
    "OBSERVATION_BINS",
]

#: The seven actions of a learner (SOC-9), in the order of their index.
ACTIONS = ("stop", "forward", "turn_to_ball", "turn_right", "turn_left", "dribble_kick", "pass_kick")
#: Index of each action in :data:`ACTIONS`, the integer a learner's action is given as (SOC-9).
STOP, FORWARD, TURN_TO_BALL, TURN_RIGHT, TURN_LEFT, DRIBBLE_KICK, PASS_KICK = range(7)

#: Agent names: learner_0 starts with the ball (the passer), learner_1 receives.
LEARNERS = ("learner_0", "learner_1")
#: Name of the opponent robot, which is not a learner (SOC-8).
OPPONENT = "opponent"

#: The readings of the observation bins ``observation_bins`` selects (SOC-10a): Fig. 5 as SOC-10 reads
#: it, and a coarser and a finer one for a sensitivity study.
OBSERVATION_BINS = ("coarse", "fig5", "fine")

Pose = tuple[float, float, float]


@dataclass(frozen=True)
class SoccerConfig:
    """All constants of the soccer pass simulator (SOC-2).

    The field is the rectangle ``|x| <= field_length/2, |y| <= field_width/2``
    inside the walls, centred on the origin.  Construct through
    :func:`make_config` to get :class:`~xol.errors.ConfigError` for unknown
    keys; direct construction validates values the same way.

    Raises
    ------
    ConfigError
        ``SOC-2`` if a size, mass, speed, force or time step is not positive,
        a noise bound or tolerance is negative, ``decision_period`` is not a
        positive integer, or ``timeout`` is not a whole number of steps;
        ``SOC-3`` if an initial pose lies outside the field or overlaps
        another body, or if the ball could cross a wall in one step
        (:attr:`ball_top_speed` ``* dt > ball_radius + wall_thickness / 2``,
        interpretation SI-13).
        ``SOC-10a`` if ``observation_bins`` is not one of
        :data:`OBSERVATION_BINS`.
    """

    # --- time (SOC-1) ---------------------------------------------------
    #: Physics time step and sensing period, 3 ms (*paper* §4.1).
    dt: float = 0.003
    #: Physics steps per learner decision; 1 is the paper's setting.
    decision_period: int = 1
    #: Trial length before TimeOut, 12 000 ms (*paper* §4.1).
    timeout: float = 12.0

    # --- field ------------------------------------------------------------
    #: Length of the field along x, inside the walls.
    field_length: float = 3.0
    #: Width of the field along y, inside the walls.
    field_width: float = 2.0
    #: Thickness of the four walls (they lie outside the field rectangle).
    wall_thickness: float = 0.05

    # --- robots (round, Small Size League size) -----------------------
    #: SSL robots fit in a 180 mm diameter cylinder.
    robot_radius: float = 0.09
    #: Mass of each robot.
    robot_mass: float = 2.0
    #: Force limit of the drive joint: 2 kg at 5 m/s^2.
    drive_max_force: float = 10.0
    #: Speed commanded by the ``forward`` action.
    forward_speed: float = 0.5
    #: Heading change of one turn action, 5 degrees (*paper* §4.1).
    turn_angle: float = math.radians(5.0)
    #: Top speed of the opponent, slower than the learners (see spec).
    opponent_speed: float = 0.3
    #: Gain (1/s) of the opponent's approach: speed = min(top, gain * distance).
    opponent_gain: float = 5.0

    # --- ball ---------------------------------------------------------------
    #: Golf ball: 42.7 mm diameter, 46 g (SSL ball).
    ball_radius: float = 0.0215
    #: Mass of the ball, 46 g.
    ball_mass: float = 0.046
    #: Rolling-resistance coefficient: deceleration = coefficient * gravity.
    rolling_friction: float = 0.05
    #: Gravitational acceleration (m/s^2); used only for the ball's rolling resistance.
    gravity: float = 9.81
    #: Elasticity of the ball's shape; a contact's restitution is the product of both shapes' values.
    ball_elasticity: float = 0.6
    #: Elasticity of each robot's shape.
    robot_elasticity: float = 0.3
    #: Elasticity of the four walls.
    wall_elasticity: float = 0.7
    #: Coulomb friction between shapes (robot-ball, robot-wall, ...).
    contact_friction: float = 0.2

    # --- kicks (SOC-6) ------------------------------------------------------
    #: Ball speed after a dribble kick.
    dribble_speed: float = 0.5
    #: Ball speed after a pass kick.
    pass_speed: float = 2.5
    #: Largest gap between robot and ball surfaces at which a kick connects.
    kick_reach: float = 0.01
    #: Largest bearing of the ball from the heading at which a kick connects.
    kick_half_angle: float = math.radians(30.0)

    # --- outcomes (SOC-12) --------------------------------------------------
    #: The ball has "reached" a robot when the gap between their surfaces is
    #: at most this (contacts overlap by up to ``collision_slop``).
    contact_tolerance: float = 0.002
    #: Learners must be farther apart than this at a reception, 40 cm (*paper*).
    min_pass_distance: float = 0.40

    # --- noise (SOC-7), uniform in [-bound, +bound] --------------------------
    #: Movement noise per velocity component, 1/10 mm/s (*paper* §4.1).
    move_noise: float = 1e-4
    #: Turn and kick angle noise, 1/100 degree (*paper* §4.1).
    angle_noise: float = math.radians(0.01)

    # --- observation bins (SOC-10) -------------------------------------------
    #: Distance (m) splitting the "near" and "far" rings for ball and opponent.
    near_distance: float = 0.5
    #: Largest |angle| between heading and ball-to-mate direction that counts
    #: as "aligned" for the destination component.
    aligned_angle: float = math.radians(5.0)
    #: Reading of the bins (SOC-10a): ``"fig5"`` (SOC-10, 9000 observations), ``"coarse"`` (no
    #: distance rings, 2500) or ``"fine"`` (twice the angular resolution, 110,160).  Neutral (REP-3a).
    observation_bins: str = field(default="fig5", metadata={"neutral": True})

    # --- initial poses (x, y, θ) as near Fig. 4 as the text allows ----------
    #: Initial pose of learner_0, the passer, facing +x.
    learner_0_start: Pose = (-0.6, -0.3, 0.0)
    #: Initial pose of learner_1, the receiver, facing -x.
    learner_1_start: Pose = (0.6, 0.0, math.pi)
    #: Initial pose of the opponent, facing -y.
    opponent_start: Pose = (0.0, 0.6, -math.pi / 2)
    #: The ball starts 3 mm in front of learner_0.
    ball_start: tuple[float, float] = (-0.4855, -0.3)

    # --- solver (SOC-3) -----------------------------------------------------
    #: Allowed overlap of shapes; pymunk's default 0.1 is sized for pixels.
    collision_slop: float = 0.0005
    #: Iterations of the physics solver per step (pymunk's ``Space.iterations``).
    solver_iterations: int = 10

    # derived, not arguments
    #: Trial length in physics steps, ``timeout / dt``; derived, not an argument.
    timeout_steps: int = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        positive = (
            "dt",
            "timeout",
            "field_length",
            "field_width",
            "wall_thickness",
            "robot_radius",
            "robot_mass",
            "drive_max_force",
            "forward_speed",
            "turn_angle",
            "opponent_speed",
            "opponent_gain",
            "ball_radius",
            "ball_mass",
            "rolling_friction",
            "gravity",
            "dribble_speed",
            "pass_speed",
            "kick_half_angle",
            "min_pass_distance",
            "near_distance",
            "aligned_angle",
            "collision_slop",
        )
        non_negative = (
            "ball_elasticity",
            "robot_elasticity",
            "wall_elasticity",
            "contact_friction",
            "kick_reach",
            "contact_tolerance",
            "move_noise",
            "angle_noise",
        )
        for name in positive:
            check_positive(getattr(self, name), "SOC-2", name)
        for name in non_negative:
            check_positive(getattr(self, name), "SOC-2", name, zero=True)
        for name in ("decision_period", "solver_iterations"):
            check_whole(getattr(self, name), "SOC-2", name, low=1, error=ConfigError)
        steps = self.timeout / self.dt
        if abs(steps - round(steps)) > 1e-6:
            raise ConfigError("SOC-2", "timeout must be a whole number of time steps dt", self.timeout)
        object.__setattr__(self, "timeout_steps", int(round(steps)))
        if not isinstance(self.observation_bins, str) or self.observation_bins not in OBSERVATION_BINS:
            raise ConfigError("SOC-10a", f"observation_bins must be one of {OBSERVATION_BINS}", self.observation_bins)
        self._check_start()
        if self.ball_top_speed * self.dt > self.ball_radius + self.wall_thickness / 2:
            raise ConfigError(
                "SOC-3",
                "the ball could pass through a wall in one step: max(pass_speed, dribble_speed) + "
                "2 * max(forward_speed, opponent_speed) must be at most (ball_radius + wall_thickness / 2) / dt "
                f"= {(self.ball_radius + self.wall_thickness / 2) / self.dt:.6g} m/s (SI-13)",
                self.ball_top_speed,
            )

    def _check_start(self) -> None:
        starts = {
            "learner_0_start": (self.learner_0_start, 3, self.robot_radius),
            "learner_1_start": (self.learner_1_start, 3, self.robot_radius),
            "opponent_start": (self.opponent_start, 3, self.robot_radius),
            "ball_start": (self.ball_start, 2, self.ball_radius),
        }
        for name, (pose, length, r) in starts.items():
            if not isinstance(pose, tuple) or len(pose) != length or not all(map(_is_real, pose)):
                raise ConfigError("SOC-3", f"{name} must be a tuple of {length} finite numbers", pose)
            if abs(pose[0]) > self.field_length / 2 - r or abs(pose[1]) > self.field_width / 2 - r:
                raise ConfigError("SOC-3", f"{name} lies (partly) outside the field", pose)
        items = list(starts.items())
        for i, (name_a, (pa, _, ra)) in enumerate(items):
            for name_b, (pb, _, rb) in items[i + 1 :]:
                if math.hypot(pa[0] - pb[0], pa[1] - pb[1]) < ra + rb:
                    raise ConfigError("SOC-3", f"{name_a} overlaps {name_b}", (pa, pb))

    @property
    def ball_top_speed(self) -> float:
        """A bound on the ball's speed: the faster kick plus twice the faster robot (SI-13).

        A kick sets the ball's speed; a robot running into the ball adds at
        most ``(1 + e) <= 2`` times its own speed.
        """
        return max(self.pass_speed, self.dribble_speed) + 2 * max(self.forward_speed, self.opponent_speed)

    @property
    def decision_dt(self) -> float:
        """Seconds between two decisions of the learners."""
        return self.dt * self.decision_period


def _is_real(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def make_config(config: SoccerConfig | None = None, /, **overrides: Any) -> SoccerConfig:
    """Return a :class:`SoccerConfig` with ``overrides`` applied (SOC-2).

    Parameters
    ----------
    config : SoccerConfig, optional
        The base; the defaults if omitted.
    **overrides
        Field names and values.

    Raises
    ------
    ConfigError
        ``SOC-2`` for a key that is not a field, or any value check of
        :class:`SoccerConfig`.

    Examples
    --------
    >>> make_config(decision_period=10).decision_dt
    0.03
    >>> make_config(dtt=0.1)
    Traceback (most recent call last):
    ...
    xol.errors.ConfigError: [SOC-2] unknown config key; got 'dtt'
    """
    return configure(SoccerConfig, config, overrides, "SOC-2")
