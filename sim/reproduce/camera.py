"""Observations through the simulated camera, run side (REP-14; paper §5, issue 8).

``xol reproduce --camera`` runs the learners on observations that went
through :mod:`xol.sim.vision` (a simulated overhead camera and the
colour-threshold vision of the paper's Table 2) instead of the true state.
:func:`camera_env` wraps a job's soccer env with
:func:`xol.sim.vision.camera_loop.camera_env`, imported when first needed;
if that cannot be imported, :class:`CameraUnavailable` says so and why.
The camera run's report section is :func:`xol.sim.reproduce.report.write_comparison`.
"""

from __future__ import annotations

from typing import Any

from xol.errors import ConfigError

__all__ = ["camera_env", "require_camera", "CameraUnavailable"]


class CameraUnavailable(ConfigError):
    """The camera pipeline (:mod:`xol.sim.vision`) cannot be loaded, so a camera job cannot run (REP-14)."""


def require_camera():
    """The camera wrapper ``camera_env(env, rng) -> env`` of :mod:`xol.sim.vision.camera_loop`.

    Raises
    ------
    CameraUnavailable
        REP-14, naming the import that failed (e.g. a missing ``pettingzoo``).
    """
    try:
        from xol.sim.vision.camera_loop import camera_env as wrap
    except ImportError as exc:
        raise CameraUnavailable(
            "REP-14",
            f"the camera is not available: xol.sim.vision.camera_loop cannot be imported ({exc})",
            None,
            has_value=False,
        ) from exc
    return wrap


def camera_env(env: Any, rng: Any) -> Any:
    """``env`` with every learner's observation measured through the camera pipeline.

    Its noise is drawn from ``rng`` (REP-14).
    """
    return require_camera()(env, rng)
