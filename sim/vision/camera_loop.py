"""The soccer pass env with the camera in the loop: the learners observe through rendered frames and the vision pipeline (VIS-12; paper §5.4, Fig. 16).

:func:`make_camera_env` is the entry point the reproduction's ``--camera``
uses.  The env is :class:`~xol.sim.soccer.env.SoccerPassEnv` unchanged
(physics, opponent, outcomes and rewards all use the true state); only the
learners' observations differ: at each decision the camera renders the true
poses with its noise, :class:`~xol.sim.vision.measure.Vision` measures them,
missing bodies are held at their latest value (VIS-11), and
:func:`~xol.sim.soccer.observation.observation_from_poses` bins the result.

>>> env = make_camera_env(decision_period=100, noise="none", seed=0)
>>> obs, infos = env.reset(seed=0)
>>> infos["learner_0"]["observation_tuple"] == infos["learner_0"]["true_observation_tuple"]
True
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pettingzoo import ParallelEnv

from xol.sim.soccer.config import LEARNERS, SoccerConfig, make_config
from xol.sim.soccer.env import SoccerPassEnv
from xol.sim.soccer.observation import _flatten, observation_from_poses

from .camera import Camera, CameraConfig, camera_config
from .latest import LatestPoses
from .measure import MeasuredPoses, Vision

__all__ = ["CameraPassEnv", "make_camera_env", "CAMERA_STREAM"]

#: ``reset(seed=s)`` re-seeds the camera's generator with ``[s, CAMERA_STREAM]``,
#: a stream apart from the env's own (``s``) and the trial runner's (``[s, 1]``).
CAMERA_STREAM = 8


class CameraPassEnv(ParallelEnv):
    """:class:`SoccerPassEnv` whose observations go through the camera pipeline (VIS-12).

    The API is the simulator's (SOC-15).  In each agent's info,
    ``observation_tuple`` is the camera-based observation the learners get,
    ``true_observation_tuple`` the simulator's own, and ``missing`` the
    bodies the vision did not find in this frame.

    Parameters
    ----------
    config : SoccerConfig, optional
    camera : CameraConfig, optional
    seed : int, optional
        Seeds the camera noise until the first ``reset(seed=...)``.
    render_mode : {None, "rgb_array"}
        ``"rgb_array"``: :meth:`render` returns the last camera frame.

    Attributes
    ----------
    env : SoccerPassEnv
        The wrapped simulator.
    frame : numpy.ndarray or None
        The last camera frame.
    measured : MeasuredPoses or None
        The last measurement.
    frames, missing_counts
        Frames measured, and how often each body was missing, since creation.
    """

    metadata = {"name": "soccer_pass_camera_v0", "render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, config: SoccerConfig | None = None, camera: CameraConfig | None = None, seed: Any = None,
                 render_mode: str | None = None) -> None:
        self.env = SoccerPassEnv(config)
        self.config = self.env.config
        self.render_mode = render_mode
        self.camera = Camera(self.config, camera)
        self.vision = Vision(self.camera)
        self.latest = LatestPoses(self.config)
        self.possible_agents = list(self.env.possible_agents)
        self._rng = np.random.default_rng(seed)
        self.frame: np.ndarray | None = None
        self.measured: MeasuredPoses | None = None
        self.frames = 0
        self.missing_counts = dict.fromkeys(("learner_0", "learner_1", "opponent", "ball"), 0)

    def observation_space(self, agent: str):
        return self.env.observation_space(agent)

    def action_space(self, agent: str):
        return self.env.action_space(agent)

    @property
    def agents(self) -> list[str]:
        return self.env.agents

    @property
    def outcome(self) -> str | None:
        return self.env.outcome

    @property
    def steps(self) -> int:
        return self.env.steps

    def poses(self):
        """The true poses (SOC-11)."""
        return self.env.poses()

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None):
        """Reset the simulator and, with ``seed``, the camera's generator; observe the first frame."""
        _, infos = self.env.reset(seed=seed, options=options)
        if seed is not None:
            self._rng = np.random.default_rng([seed, CAMERA_STREAM])
        self.latest.reset()
        return self._observe(infos)

    def step(self, actions: dict[str, int]):
        """Step the simulator with ``actions``; the observations come from the camera (VIS-12)."""
        _, rewards, terms, truncs, infos = self.env.step(actions)
        if not infos:
            return {}, {}, {}, {}, {}
        obs, infos = self._observe(infos)
        return obs, rewards, terms, truncs, infos

    def _observe(self, infos: dict):
        self.frame = self.camera.render(self.env.poses(), self._rng)
        self.measured = self.vision.measure(self.frame)
        self.frames += 1
        for name in self.measured.missing:
            self.missing_counts[name] += 1
        tuples = observation_from_poses(self.latest.update(self.measured), self.config)
        obs, out = {}, {}
        for agent, tup in zip(LEARNERS, tuples):
            info = dict(infos[agent])
            info["true_observation_tuple"] = info["observation_tuple"]
            info["observation_tuple"] = tup
            info["missing"] = self.measured.missing
            obs[agent] = _flatten(tup)
            out[agent] = info
        return obs, out

    def render(self):
        """The last camera frame, or None without ``render_mode``."""
        return self.frame if self.render_mode is not None else None

    def close(self) -> None:
        self.env.close()


def make_camera_env(config: SoccerConfig | None = None, noise: str | CameraConfig = "low", seed: Any = None, *,
                    render_mode: str | None = None, **overrides: Any) -> CameraPassEnv:
    """The soccer pass env with the camera in the loop, for ``xol reproduce --camera`` (VIS-12).

    Parameters
    ----------
    config : SoccerConfig, optional
        The simulator's configuration; ``overrides`` are applied to it
        (``make_config`` keys, e.g. ``decision_period=10``).
    noise : {"none", "low", "high"} or CameraConfig
        The camera (:data:`~xol.sim.vision.camera.NOISE_LEVELS`).  Default
        ``"low"``.
    seed : int, optional
        Seeds the camera noise until the first ``reset(seed=...)``, which
        re-seeds it with ``[seed, CAMERA_STREAM]``.
    render_mode : {None, "rgb_array"}

    Returns
    -------
    CameraPassEnv

    Raises
    ------
    ConfigError
        ``SOC-2`` for a bad simulator key or value; ``VIS-1``/``VIS-2`` for
        a bad camera.
    """
    config = make_config(config, **overrides)
    return CameraPassEnv(config, camera_config(noise), seed, render_mode)
