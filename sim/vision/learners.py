"""The three learners of the paper's Fig. 16, built the same way for the host and the camera-in-the-loop runs (paper §5.4).

Improved PARP with γ = 0.8, Q-learning and random, each a :class:`xol.Agent`
over the seven actions and the 9000 observations of the soccer task, with
its defaults otherwise.
"""

from __future__ import annotations

from typing import Any

__all__ = ["METHODS", "make_learner", "step_outcome"]

#: The methods of Fig. 16 and the γ each uses (None: no γ).
METHODS = {"improved_parp": 0.8, "q_learning": None, "random": None}


def make_learner(method: str, gamma: float | None, seed: Any, n_observations: int):
    """A learner of ``method`` (a key of :data:`METHODS`) seeded with ``seed``.

    Raises
    ------
    ConfigError
        ``VIS-12`` for an unknown method.
    """
    from xol import ImprovedPARP, ImprovedPARPConfig, QLearning, RandomAgent
    from xol.errors import ConfigError

    if method == "improved_parp":
        config = ImprovedPARPConfig(gamma=METHODS[method] if gamma is None else gamma)
        return ImprovedPARP(7, config, seed=_rng(seed), observations=n_observations)
    if method == "q_learning":
        return QLearning(7, seed=_rng(seed), observations=n_observations)
    if method == "random":
        return RandomAgent(7, seed=_rng(seed), observations=n_observations)
    raise ConfigError("VIS-12", f"method must be one of {sorted(METHODS)}", method)


def _rng(seed: Any):
    import numpy as np

    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def step_outcome(learners, outcome: str) -> None:
    """End each learner's episode: a reward on ``"success"``, else a penalty of that kind (paper §4.1).

    A learner that selected nothing since the last outcome (all its frames
    were lost) has no episode to end and is left alone.
    """
    event = "reward" if outcome == "success" else "penalty"
    for learner in learners:
        if learner.episode:
            learner.end_episode(event, kind=None if event == "reward" else outcome)
