"""The real-robot perception of paper §5 against the simulator (spec/vision.md).

A camera view, colour-threshold vision and the host/vision split over UDP.

>>> import numpy as np
>>> from xol.sim.soccer import SoccerPassEnv
>>> from xol.sim.vision import Camera, Vision, camera_config
>>> env = SoccerPassEnv()
>>> _ = env.reset(seed=0)
>>> camera = Camera(env.config, camera_config("low"))        # 640 x 480, pixel noise and lighting
>>> frame = camera.render(env.poses(), np.random.default_rng(0))
>>> seen = Vision(camera).measure(frame)                     # MeasuredPoses, None where missing
>>> frame.shape, seen.missing, [round(v, 2) for v in seen.learner_1]
((480, 640, 3), (), [0.6, 0.0, 3.14])

:func:`make_camera_env` builds, and :func:`camera_env` wraps, the soccer env
whose learners observe through the camera; :mod:`xol.sim.vision.split` runs vision and host as separate
processes speaking the datagrams of :mod:`xol.sim.vision.protocol`.
"""

from __future__ import annotations

from .camera import NOISE_LEVELS, Camera, CameraConfig, camera_config
from .colours import CLASS_ID, PRIORITY, RENDER_COLOURS, THRESHOLDS, check_colour, check_frame, classify, classify_pixel
from .markers import ROBOTS, RobotMarkers, marker_pairs, robot_pose
from .measure import BODIES, MeasuredPoses, Vision
from .segment import Blob, find_blobs

__all__ = [
    "Camera",
    "CameraConfig",
    "camera_config",
    "NOISE_LEVELS",
    "THRESHOLDS",
    "PRIORITY",
    "CLASS_ID",
    "RENDER_COLOURS",
    "check_colour",
    "classify",
    "classify_pixel",
    "ROBOTS",
    "RobotMarkers",
    "robot_pose",
    "marker_pairs",
    "MeasuredPoses",
    "Vision",
    "BODIES",
    "Blob",
    "check_frame",
    "find_blobs",
    "make_camera_env",
    "camera_env",
    "CameraPassEnv",
]


def __getattr__(name: str):
    # the env wrapper pulls in pettingzoo; load it on first use
    if name in ("make_camera_env", "camera_env", "CameraPassEnv"):
        from . import camera_loop

        return getattr(camera_loop, name)
    raise AttributeError(name)
