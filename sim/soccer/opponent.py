"""The opponent's built-in policy (SOC-8; paper §4.1, "The opponent agent").

The opponent has two policies: reach the ball, or reach the midpoint of the
two learners to block the pass.  It chases the ball when the ball is closer to
it than the midpoint is, and blocks otherwise (ties block).
"""

from __future__ import annotations

import math

from .config import SoccerConfig
from .geometry import Poses

__all__ = ["opponent_target", "opponent_velocity"]


def opponent_target(poses: Poses) -> tuple[float, float]:
    """The point the opponent heads for: the ball or the learners' midpoint (SOC-8).

    Examples
    --------
    >>> p = Poses((-1, 0, 0), (1, 0, 0), (0, 1, 0), (0.2, 0.9))
    >>> opponent_target(p)          # ball 0.22 m away, midpoint 1 m away
    (0.2, 0.9)
    >>> opponent_target(p._replace(ball=(-1.0, -0.5)))
    (0.0, 0.0)
    """
    (ax, ay, _), (bx, by, _), (ox, oy, _), ball = poses
    mx, my = (ax + bx) / 2, (ay + by) / 2
    if math.hypot(ball[0] - ox, ball[1] - oy) < math.hypot(mx - ox, my - oy):
        return (ball[0], ball[1])
    return (mx, my)


def opponent_velocity(poses: Poses, config: SoccerConfig) -> tuple[float, float]:
    """The drive command of the opponent: toward its target at ``min(top speed, gain * distance)``.

    Slowing down near the target keeps the force-limited drive from
    overshooting the midpoint back and forth.
    """
    tx, ty = opponent_target(poses)
    ox, oy, _ = poses.opponent
    dx, dy = tx - ox, ty - oy
    d = math.hypot(dx, dy)
    if d == 0.0:
        return (0.0, 0.0)
    speed = min(config.opponent_speed, config.opponent_gain * d)
    return (speed * dx / d, speed * dy / d)
