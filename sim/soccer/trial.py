"""Run one trial of the pass task with a fixed policy per learner (SOC-15), and draw one as a GIF (SOC-17).

Used by the CLI, the benchmark and the tests; the learning code of xol
drives the env itself (:func:`xol.sim.reproduce.jobs.run_trials`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from xol.sim.field.render import write_gif

from .config import LEARNERS
from .policies import policy_for
from .render import render_top_view

if TYPE_CHECKING:
    from .env import SoccerPassEnv

__all__ = ["TrialResult", "run_trial", "write_trial_gif"]

Policy = Callable[[int, np.random.Generator], int]


@dataclass(frozen=True)
class TrialResult:
    """How a trial ended.

    Attributes
    ----------
    outcome : str
        One of ``OUTCOMES``.
    steps : int
        Physics steps simulated.
    decisions : int
        Env steps (decisions of the learners).
    """

    outcome: str
    steps: int
    decisions: int


def run_trial(
    env: SoccerPassEnv,
    policies: tuple[Policy, Policy],
    seed: int | None,
    *,
    on_step: Callable[[SoccerPassEnv], None] | None = None,
) -> TrialResult:
    """Reset ``env`` with ``seed`` and run it to its outcome.

    Parameters
    ----------
    env : SoccerPassEnv
    policies : (policy, policy)
        For ``learner_0`` and ``learner_1``; each is called as
        :func:`~xol.sim.soccer.policies.policy_for` gives it for the env's
        config, so the fixed policies read its reading of the bins (SOC-10a).
    seed : int or None
        Seeds the env; the policies draw from a generator seeded with
        ``[seed, 1]`` (or from the operating system when ``seed`` is None).
    on_step : callable, optional
        Called with the env after the reset and after every step.
    """
    policies = (policy_for(policies[0], env.config), policy_for(policies[1], env.config))
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(None if seed is None else [seed, 1])
    if on_step is not None:
        on_step(env)
    decisions = 0
    infos: dict = {}
    while env.agents:
        actions = {agent: policy(obs[agent], rng) for agent, policy in zip(LEARNERS, policies)}
        obs, _, _, _, infos = env.step(actions)
        decisions += 1
        if on_step is not None:
            on_step(env)
    return TrialResult(infos[LEARNERS[0]]["outcome"], env.steps, decisions)


def write_trial_gif(
    env: SoccerPassEnv,
    policies: tuple[Policy, Policy],
    path: str | Path,
    seed: int | None = None,
    *,
    fps: float = 30.0,
    scale: float = 100.0,
) -> TrialResult:
    """Run one trial and write it to ``path`` as a GIF at about real time (SOC-17).

    A frame is drawn every ``1 / fps`` simulated seconds (rounded to whole
    decisions), plus the last one.
    """
    every = max(1, round(1.0 / (fps * env.config.decision_dt)))
    frames: list[np.ndarray] = []
    count = [0]

    def grab(e: SoccerPassEnv) -> None:
        if count[0] % every == 0 or not e.agents:
            frames.append(render_top_view(e.poses(), e.config, scale))
        count[0] += 1

    result = run_trial(env, policies, seed, on_step=grab)
    write_gif(frames, path, fps=1.0 / (every * env.config.decision_dt))
    return result
