"""Which robot wears which markers, and a robot's pose from them (VIS-7..VIS-9; paper §5.2, §5.3).

Table 1 gives the markers, Eq. 2 the pose from a robot's two markers.

Table 1 gives each robot a pair of colours.  Robots 1 and 2 share yellow
and robots 1 and 3 share light green, so one marker never names a robot;
the pair does (VIS-7).  The mapping onto the simulator's bodies
(interpretation VI-3) is the one the top-view renderer of the simulator
already uses:

=======  ============  ==============  ===============
paper    simulator     centre marker   outside marker
=======  ============  ==============  ===============
robot 1  ``learner_0``  yellow          light green
robot 2  ``learner_1``  yellow          cyan
robot 3  ``opponent``   blue            light green
=======  ============  ==============  ===============
"""

from __future__ import annotations

import math
from typing import NamedTuple

__all__ = ["RobotMarkers", "ROBOTS", "robot_pose", "marker_pairs"]


class RobotMarkers(NamedTuple):
    """One row of Table 1: the paper's robot number, the simulator's body and its two marker colours."""

    number: int
    body: str
    centre: str
    outside: str


#: Table 1, in the order of the simulator's ``Poses`` (VIS-7, VI-3).
ROBOTS = (
    RobotMarkers(1, "learner_0", "yellow", "light_green"),
    RobotMarkers(2, "learner_1", "yellow", "cyan"),
    RobotMarkers(3, "opponent", "blue", "light_green"),
)


def robot_pose(centre: tuple[float, float], outside: tuple[float, float]) -> tuple[float, float, float]:
    """A robot's pose from the centres of gravity of its two markers, in field coordinates (VIS-8; Eq. 2).

    The position is the centre of gravity of the two markers (Fig. 13a):
    the mean of the two marker centroids.  The orientation is
    ``θ = atan2(dy, dx)`` with ``dx = x_outside - x_centre`` and
    ``dy = y_outside - y_centre`` (Eq. 2), in ``(-π, π]``.  The points are
    field coordinates (y up), so θ is counter-clockwise from +x like the
    simulator's heading; applied to image coordinates (v down) the same
    formula would give ``-θ``.

    Examples
    --------
    >>> robot_pose((0.0, 0.0), (0.0, 0.1))
    (0.0, 0.05, 1.5707963267948966)
    """
    (xc, yc), (xo, yo) = centre, outside
    return ((xc + xo) / 2.0, (yc + yo) / 2.0, math.atan2(yo - yc, xo - xc))


def marker_pairs(blobs: dict[str, list[tuple[float, float]]], spacing: float, tolerance: float) -> dict:
    """Assign marker blobs to robots by their colour pair and spacing (VIS-7, VIS-9).

    Parameters
    ----------
    blobs : dict
        ``{colour: [(x, y), ...]}``, the marker centroids found of each
        colour, in field coordinates.
    spacing : float
        The distance between a robot's two marker centres.
    tolerance : float
        A centre and an outside blob of a robot's colours form a candidate
        pair when their distance is within ``tolerance`` of ``spacing``.

    Returns
    -------
    dict
        ``{body: (centre_xy, outside_xy)}`` for every robot whose pair was
        found; a robot without a pair is absent: its pose is missing and is
        never guessed from one marker (VIS-9).

    Notes
    -----
    Candidates of all robots are taken in order of increasing
    ``|distance - spacing|`` (ties by robot then blob order), each robot and
    each blob used at most once.  With the default marker layout the
    markers of two different robots are at least ``1.2 r`` apart and a
    robot's own at ``0.8 r``, so a tolerance below ``0.2 r`` cannot pair
    markers across robots in a noiseless frame.
    """
    candidates = []
    for k, robot in enumerate(ROBOTS):
        for i, c in enumerate(blobs.get(robot.centre, ())):
            for j, o in enumerate(blobs.get(robot.outside, ())):
                error = abs(math.hypot(o[0] - c[0], o[1] - c[1]) - spacing)
                if error <= tolerance:
                    candidates.append((error, k, i, j))
    candidates.sort()
    found, used = {}, set()
    for _, k, i, j in candidates:
        robot = ROBOTS[k]
        if robot.body in found or (robot.centre, i) in used or (robot.outside, j) in used:
            continue
        used.update({(robot.centre, i), (robot.outside, j)})
        found[robot.body] = (blobs[robot.centre][i], blobs[robot.outside][j])
    return found
