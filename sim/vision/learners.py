"""The host's learners, built the same way for the host and the camera-in-the-loop runs (paper §5.4).

Any learner of :data:`xol.registry.LEARNERS` (Fig. 16's are Improved PARP with the
paper's γ, Q-learning and random) over the seven actions and the 9000
observations of the soccer task, with its defaults otherwise.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import xol
from xol.errors import ConfigError

__all__ = ["make_learner", "step_outcome"]


def make_learner(method: str, gamma: float | None, seed: Any, n_observations: int):
    """A learner of ``method`` (a key of :data:`xol.registry.LEARNERS`) seeded with ``seed`` (:func:`xol.make_learner`).

    ``gamma`` is given to a learner that takes one, :data:`xol.improved_parp.PAPER_GAMMA` if None.

    Raises
    ------
    ConfigError
        ``VIS-12`` for an unknown method.
    """
    entry = xol.LEARNERS.get(method)
    if entry is None:
        raise ConfigError("VIS-12", f"method must be one of {sorted(xol.LEARNERS)}", method)
    config = {"gamma": xol.PAPER_GAMMA if gamma is None else gamma} if entry.takes_gamma else {}
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)  # seed: e.g. [seed, i]
    return xol.make_learner(method, 7, seed=rng, observations=n_observations, **config)


def step_outcome(learners, outcome: str) -> None:
    """End each learner's episode: a reward on ``"success"``, else a penalty of that kind (paper §4.1).

    A learner that selected nothing since the last outcome (all its frames
    were lost) has no episode to end and is left alone.
    """
    event = "reward" if outcome == "success" else "penalty"
    for learner in learners:
        if learner.episode:
            learner.end_episode(event, kind=None if event == "reward" else outcome)
