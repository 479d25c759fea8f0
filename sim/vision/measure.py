"""Measured poses from one camera frame: the image-processing PC of §5.3 (VIS-7..VIS-10).

:class:`Vision` turns a frame into :class:`MeasuredPoses`: each robot's pose
from its Table 1 marker pair (position the markers' centre of gravity,
orientation by Eq. 2) and the ball's position from the largest orange blob.
A body whose blobs are not found is ``None``: missing, never guessed
(VIS-9).

>>> from xol.sim.soccer import SoccerConfig, Poses
>>> from xol.sim.vision import Camera, Vision
>>> camera = Camera()
>>> true = Poses((-0.6, -0.3, 0.0), (0.6, 0.0, 3.14159), (0.0, 0.6, -1.5708), (-0.4855, -0.3))
>>> seen = Vision(camera).measure(camera.render(true))
>>> seen.missing
()
>>> [round(v, 2) for v in seen.learner_0[:2]], abs(seen.learner_0[2]) < 0.02
([-0.6, -0.3], True)
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .camera import Camera
from .markers import ROBOTS, marker_pairs, robot_pose
from .segment import find_blobs

__all__ = ["MeasuredPoses", "Vision", "BODIES"]

#: The four bodies in the order of :class:`~xol.sim.soccer.geometry.Poses`.
BODIES = ("learner_0", "learner_1", "opponent", "ball")


class MeasuredPoses(NamedTuple):
    """Poses as measured by the camera, in the fields and units of ``Poses``; ``None`` where missing (VIS-9)."""

    learner_0: tuple[float, float, float] | None
    learner_1: tuple[float, float, float] | None
    opponent: tuple[float, float, float] | None
    ball: tuple[float, float] | None

    @property
    def missing(self) -> tuple[str, ...]:
        """The names of the bodies not found, in ``BODIES`` order."""
        return tuple(name for name, p in zip(BODIES, self) if p is None)


class Vision:
    """The vision pipeline of one camera (VIS-4..VIS-10).

    Parameters
    ----------
    camera : Camera
        Gives the frame shape, the pixel-to-field mapping and the marker
        layout.
    min_fraction : float
        A blob counts only if its area is at least this fraction of the
        nominal area of a marker (or of the ball); smaller ones are noise.
    tolerance : float
        A marker pair is accepted when its spacing is within this fraction
        of the robot radius of the nominal ``2 * marker_offset * r``.
    """

    def __init__(self, camera: Camera, *, min_fraction: float = 0.3, tolerance: float = 0.15) -> None:
        self.camera = camera
        cfg, cam = camera.config, camera.camera
        marker_area = math.pi * camera.marker_px**2
        ball_area = math.pi * (cfg.ball_radius * camera.scale) ** 2
        self.min_area = max(1, int(min_fraction * min(marker_area, ball_area)))
        self.spacing = 2.0 * cam.marker_offset * cfg.robot_radius
        self.tolerance = tolerance * cfg.robot_radius
        self.shape = (cam.height, cam.width)

    def measure(self, frame: np.ndarray) -> MeasuredPoses:
        """The poses seen in ``frame`` (VIS-8, VIS-9, VIS-10).

        Raises
        ------
        ObservationError
            ``VIS-6`` if ``frame`` is not a ``(height, width, 3)`` uint8 array
            of this camera.
        """
        blobs = find_blobs(frame, self.min_area, self.shape)
        to_field = self.camera.to_field
        points: dict[str, list[tuple[float, float]]] = {}
        ball, ball_area = None, 0
        for b in blobs:
            if b.colour == "ball":
                # the largest orange blob is the ball (VIS-10)
                if b.area > ball_area:
                    ball, ball_area = to_field(b.u, b.v), b.area
            else:
                points.setdefault(b.colour, []).append(to_field(b.u, b.v))
        pairs = marker_pairs(points, self.spacing, self.tolerance)
        robots = [robot_pose(*pairs[r.body]) if r.body in pairs else None for r in ROBOTS]
        return MeasuredPoses(robots[0], robots[1], robots[2], ball)
