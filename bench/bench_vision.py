"""Speed of the vision (spec/vision.md, VIS-14): frames per second measured, and rendered, at 640 x 480.

``python -m bench vision``.  Each figure is the median over repeats of
a batch of frames, in wall-clock and in CPU time of this process (one
thread; CPU time is the fairer figure on a busy machine).  Printed, never
asserted.
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

from xol.sim.soccer import SoccerConfig
from xol.sim.vision import Camera, Vision, camera_config
from xol.sim.vision.accuracy import random_poses


def _rate(fn, items, repeats: int = 3) -> tuple[float, float]:
    """Items per second of ``fn`` over ``items``: (wall, CPU), medians over ``repeats``."""
    walls, cpus = [], []
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        for item in items:
            fn(item)
        walls.append(len(items) / (time.perf_counter() - w0))
        cpus.append(len(items) / (time.process_time() - c0))
    return statistics.median(walls), statistics.median(cpus)


def measure_rate(noise: str = "low", frames: int = 100, seed: int = 0) -> tuple[float, float]:
    """Frames per second of :meth:`Vision.measure` on pre-rendered 640 x 480 frames of random scenes."""
    config = SoccerConfig()
    camera = Camera(config, camera_config(noise))
    vision = Vision(camera)
    rng = np.random.default_rng(seed)
    batch = [camera.render(random_poses(config, rng), rng) for _ in range(frames)]
    return _rate(vision.measure, batch)


def render_rate(noise: str = "low", frames: int = 30, seed: int = 0) -> tuple[float, float]:
    """Frames per second of :meth:`Camera.render` (not part of VIS-14: the camera, not the vision)."""
    config = SoccerConfig()
    camera = Camera(config, camera_config(noise))
    rng = np.random.default_rng(seed)
    scenes = [random_poses(config, rng) for _ in range(frames)]
    return _rate(lambda p: camera.render(p, rng), scenes)


def main() -> None:
    print(f"vision at 640 x 480, one thread, pid {os.getpid()}")
    for noise in ("none", "low", "high"):
        wall, cpu = measure_rate(noise)
        print(
            f"  measure, noise {noise:4s}: {wall:7.0f} frames/s wall ({1000 / wall:.2f} ms), "
            f"{cpu:7.0f} frames/s CPU ({1000 / cpu:.2f} ms)"
        )
    for noise in ("none", "low"):
        wall, cpu = render_rate(noise)
        print(
            f"  render,  noise {noise:4s}: {wall:7.0f} frames/s wall ({1000 / wall:.2f} ms), "
            f"{cpu:7.0f} frames/s CPU ({1000 / cpu:.2f} ms)"
        )


if __name__ == "__main__":
    main()
