"""The soccer pass env with the camera in the loop (VIS-12; paper §5.4, Fig. 16).

The learners observe through rendered frames and the vision pipeline.

:func:`make_camera_env` builds one and :func:`camera_env` wraps an existing
simulator (the hook ``f(env, rng)`` of the reproduction's ``--camera``).  The
env is :class:`~xol.sim.soccer.env.SoccerPassEnv` unchanged
(physics, opponent, outcomes and rewards all use the true state); only the
learners' observations differ: at each decision the camera renders the true
poses with its noise, :class:`~xol.sim.vision.measure.Vision` measures them,
missing bodies are held at their latest value (VIS-11), and
:func:`~xol.sim.soccer.observation.observation_from_poses` bins the result
(in the simulator's reading of the bins, ``observation_bins``, SOC-10a).

>>> env = make_camera_env(decision_period=100, noise="none", seed=0)
>>> obs, infos = env.reset(seed=0)
>>> infos["learner_0"]["observation_tuple"] == infos["learner_0"]["true_observation_tuple"]
True
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pettingzoo import ParallelEnv

from xol.errors import ConfigError
from xol.sim.soccer.config import LEARNERS, SoccerConfig, make_config
from xol.sim.soccer.env import SoccerPassEnv
from xol.sim.soccer.observation import _flatten_over, observation_from_poses, sizes

from .camera import Camera, CameraConfig, camera_config
from .latest import LatestPoses
from .measure import MeasuredPoses, Vision

__all__ = ["CameraPassEnv", "make_camera_env", "camera_env", "CAMERA_STREAM"]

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
    env : SoccerPassEnv, optional
        The simulator to wrap; a default one if omitted.
    camera : CameraConfig, optional
    rng : numpy.random.Generator, optional
        If given, all camera noise is drawn from it, and ``reset(seed=...)``
        does not re-seed it: the caller owns the stream.
    seed : int, optional
        Without ``rng``: seeds the camera noise until the first
        ``reset(seed=s)``, which re-seeds it with ``[s, CAMERA_STREAM]`` so
        that every seeded trial can be replayed on its own.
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
    metadata : dict
        PettingZoo metadata: the env's name, ``"rgb_array"`` as the only render mode, and 30 frames per second.
    """

    metadata = {"name": "soccer_pass_camera_v0", "render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        env: SoccerPassEnv | None = None,
        camera: CameraConfig | None = None,
        rng: np.random.Generator | None = None,
        *,
        seed: Any = None,
        render_mode: str | None = None,
    ) -> None:
        if env is not None and not isinstance(env, SoccerPassEnv):
            raise ConfigError("VIS-12", "the camera wraps a SoccerPassEnv", type(env).__name__)
        if rng is not None and not isinstance(rng, np.random.Generator):
            raise ConfigError("VIS-12", "rng must be a numpy.random.Generator", rng)
        self.env = env if env is not None else SoccerPassEnv()
        self.config = self.env.config
        self.render_mode = render_mode
        self.camera = Camera(self.config, camera)
        self.vision = Vision(self.camera)
        self.latest = LatestPoses(self.config)
        self._sizes = sizes(self.config)  # the simulator's reading of the bins (SOC-10a)
        self.possible_agents = list(self.env.possible_agents)
        self._reseed = rng is None
        self._rng = rng if rng is not None else np.random.default_rng(seed)
        self.frame: np.ndarray | None = None
        self.measured: MeasuredPoses | None = None
        self.frames = 0
        self.missing_counts = dict.fromkeys(("learner_0", "learner_1", "opponent", "ball"), 0)

    def observation_space(self, agent: str):
        """The simulator's observation space of ``agent`` (the camera changes the values, not the space)."""
        return self.env.observation_space(agent)

    def action_space(self, agent: str):
        """The simulator's action space of ``agent``."""
        return self.env.action_space(agent)

    @property
    def agents(self) -> list[str]:
        """The learners still acting in the current trial (empty once it has ended)."""
        return self.env.agents

    @property
    def outcome(self) -> str | None:
        """How the trial ended, or None while it runs (SOC-12).

        One of ``success``, ``intercept``, ``timeout``, ``short_pass``.
        """
        return self.env.outcome

    @property
    def steps(self) -> int:
        """Physics steps since the trial began."""
        return self.env.steps

    def poses(self):
        """The true poses (SOC-11)."""
        return self.env.poses()

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None):
        """Reset the simulator and, with ``seed``, the camera's generator; observe the first frame."""
        _, infos = self.env.reset(seed=seed, options=options)
        if seed is not None and self._reseed:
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
            obs[agent] = _flatten_over(tup, self._sizes)
            out[agent] = info
        return obs, out

    def render(self):
        """The last camera frame, or None without ``render_mode``."""
        return self.frame if self.render_mode is not None else None

    def close(self) -> None:
        """Close the simulator under the camera."""
        self.env.close()


def make_camera_env(
    config: SoccerConfig | None = None,
    noise: str | CameraConfig = "low",
    seed: Any = None,
    *,
    render_mode: str | None = None,
    **overrides: Any,
) -> CameraPassEnv:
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
    env = SoccerPassEnv(make_config(config, **overrides))
    return CameraPassEnv(env, camera_config(noise), seed=seed, render_mode=render_mode)


def camera_env(env: SoccerPassEnv, rng: np.random.Generator, noise: str | CameraConfig = "low") -> CameraPassEnv:
    """Wrap an existing simulator so that its learners observe through the camera (VIS-12).

    The hook form ``f(env, rng) -> env`` of the reproduction
    (``xol.sim.reproduce.camera``): all camera noise is drawn from ``rng``.

    Parameters
    ----------
    env : SoccerPassEnv
    rng : numpy.random.Generator
    noise : {"none", "low", "high"} or CameraConfig
        Default ``"low"``.
    """
    return CameraPassEnv(env, camera_config(noise), rng)
