"""Poses of the robots and the ball, and the plane geometry shared by physics and observation.

A *pose* of a robot is ``(x, y, θ)``: centre in metres, heading in radians
counter-clockwise from +x.  The ball has no heading: ``(x, y)``.  A *bearing*
is the direction of a point as seen from a robot, relative to its heading,
wrapped into ``[-π, π)``.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from xol.errors import ObservationError

from .config import SoccerConfig

__all__ = ["Poses", "wrap_angle", "bearing", "distance", "ball_at_feet", "check_poses"]

TWO_PI = 2.0 * math.pi


class Poses(NamedTuple):
    """The true poses of the four bodies (SOC-11); plain data, hashable.

    This is what a camera (§5.3 of the paper) measures, so observations are
    built from it alone.
    """

    learner_0: tuple[float, float, float]
    learner_1: tuple[float, float, float]
    opponent: tuple[float, float, float]
    ball: tuple[float, float]


def wrap_angle(angle: float) -> float:
    """Return ``angle`` wrapped into ``[-π, π)``.

    Examples
    --------
    >>> wrap_angle(math.pi)
    -3.141592653589793
    >>> round(wrap_angle(3 * math.pi / 2), 12)
    -1.570796326795
    """
    return (angle + math.pi) % TWO_PI - math.pi


def bearing(robot: tuple[float, float, float], x: float, y: float) -> float:
    """Direction of the point ``(x, y)`` from ``robot``, relative to its heading, in ``[-π, π)``."""
    return wrap_angle(math.atan2(y - robot[1], x - robot[0]) - robot[2])


def distance(a: tuple[float, ...], b: tuple[float, ...]) -> float:
    """Distance between the centres of two poses."""
    return math.hypot(a[0] - b[0], a[1] - b[1])


def ball_at_feet(robot: tuple[float, float, float], ball: tuple[float, float], config: SoccerConfig) -> bool:
    """Whether a kick by ``robot`` connects with the ball (SOC-6).

    True when the gap between the robot's and the ball's surfaces is at most
    ``config.kick_reach`` and the ball's bearing is within
    ``±config.kick_half_angle`` of the heading.  The same predicate gives the
    "ball at feet" bin of the observation (SOC-10).
    """
    gap = distance(robot, ball) - config.robot_radius - config.ball_radius
    return gap <= config.kick_reach and abs(bearing(robot, ball[0], ball[1])) <= config.kick_half_angle


def check_poses(poses: object) -> Poses:
    """Return ``poses`` as :class:`Poses`, or raise.

    Raises
    ------
    ObservationError
        ``SOC-11`` if ``poses`` is not four entries (three robot poses of
        three finite numbers and a ball of two).
    """
    given: Any = poses  # anything; unpacked under the try
    try:
        l0, l1, opp, b = given
        robots = tuple(tuple(float(v) for v in p) for p in (l0, l1, opp))
        ball = tuple(float(v) for v in b)
    except (TypeError, ValueError):
        raise ObservationError("SOC-11", "poses must be (learner_0, learner_1, opponent, ball)", poses) from None
    if any(len(p) != 3 for p in robots) or len(ball) != 2:
        raise ObservationError("SOC-11", "robot poses are (x, y, θ) and the ball is (x, y)", poses)
    if not all(math.isfinite(v) for p in (*robots, ball) for v in p):
        raise ObservationError("SOC-11", "poses must be finite", poses)
    (x0, y0, t0), (x1, y1, t1), (x2, y2, t2) = robots
    return Poses((x0, y0, t0), (x1, y1, t1), (x2, y2, t2), (ball[0], ball[1]))
