"""Top views of the field like the paper's Fig. 4, and animated GIFs of frames (SOC-17).

A trial drawn as a GIF is :func:`xol.sim.soccer.trial.write_trial_gif`; the GIF
writer and the pygame window of ``render_mode="human"`` are the field's
(:mod:`xol.sim.field.render`), shared with keepaway.

Colours follow Table 2 of the paper (green field, white walls, black robots,
orange ball) and the robot markers Table 1: ``learner_0`` yellow and light
green, ``learner_1`` yellow and cyan, the opponent blue and light green.
Each colour lies inside its Table 2 box (the colours the camera of
:mod:`xol.sim.vision` paints, ``RENDER_COLOURS``), so the project's own
vision finds every body in a rendered frame.  The markers are placed as the
camera places them (spec/vision.md, VI-2): two discs of radius
``0.25 r``, the centre marker ``0.4 r`` behind the robot's centre and the
outside marker ``0.4 r`` ahead of it, so that their centre of gravity is the
robot's centre and the direction between them its heading (Fig. 13a, Eq. 2).
"""

from __future__ import annotations

import math

import numpy as np
from PIL import Image, ImageDraw

from .config import SoccerConfig
from .geometry import Poses

__all__ = ["render_top_view"]

# Inside the Table 2 boxes, as xol.sim.vision.colours.RENDER_COLOURS (a test holds them equal).
FIELD, WALL, ROBOT, BALL = (25, 88, 52), (255, 255, 255), (10, 10, 10), (165, 110, 65)
YELLOW, BLUE, LIGHT_GREEN, CYAN = (215, 220, 150), (70, 35, 140), (85, 180, 110), (150, 190, 215)
MARKERS = ((YELLOW, LIGHT_GREEN), (YELLOW, CYAN), (BLUE, LIGHT_GREEN))
#: Marker radius and marker offset from the centre, as fractions of the robot radius (VI-2).
MARKER_RADIUS, MARKER_OFFSET = 0.25, 0.4


def render_top_view(poses: Poses, config: SoccerConfig, scale: float = 160.0) -> np.ndarray:
    """Draw the field seen from above as an ``(H, W, 3)`` uint8 array (SOC-17).

    Parameters
    ----------
    poses : Poses
    config : SoccerConfig
    scale : float
        Pixels per metre.
    """
    w = config.wall_thickness
    width = round((config.field_length + 2 * w) * scale)
    height = round((config.field_width + 2 * w) * scale)
    image = Image.new("RGB", (width, height), WALL)
    draw = ImageDraw.Draw(image)

    def px(x: float, y: float) -> tuple[float, float]:  # field metres -> pixels, y up
        return ((x + config.field_length / 2 + w) * scale, (config.field_width / 2 + w - y) * scale)

    def disc(x: float, y: float, r: float, colour) -> None:
        cx, cy = px(x, y)
        draw.ellipse((cx - r * scale, cy - r * scale, cx + r * scale, cy + r * scale), fill=colour)

    draw.rectangle(
        (*px(-config.field_length / 2, config.field_width / 2), *px(config.field_length / 2, -config.field_width / 2)),
        fill=FIELD,
    )
    draw.line((*px(0, config.field_width / 2), *px(0, -config.field_width / 2)), fill=WALL, width=1)
    r = config.robot_radius
    for (x, y, theta), (centre, outside) in zip(poses[:3], MARKERS):
        c, s = MARKER_OFFSET * r * math.cos(theta), MARKER_OFFSET * r * math.sin(theta)
        disc(x, y, r, ROBOT)
        disc(x - c, y - s, MARKER_RADIUS * r, centre)
        disc(x + c, y + s, MARKER_RADIUS * r, outside)
    disc(*poses.ball, config.ball_radius, BALL)
    return np.asarray(image)
