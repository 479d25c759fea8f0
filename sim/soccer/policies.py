"""Small fixed policies of a learner, for the partner in the Gym wrapper, the CLI and tests.

A *policy* is a callable ``policy(observation, rng) -> action``: it takes a
flat observation (an ``int`` in ``range(9000)``) and a
:class:`numpy.random.Generator`, and returns an action in ``range(7)``.
"""

from __future__ import annotations

import numpy as np

from .config import ACTIONS, PASS_KICK, STOP, TURN_LEFT, TURN_RIGHT
from .observation import unflatten

__all__ = ["stop_policy", "random_policy", "pass_policy", "POLICIES"]


def stop_policy(observation: int, rng: np.random.Generator) -> int:
    """Always ``stop``."""
    return STOP


def random_policy(observation: int, rng: np.random.Generator) -> int:
    """A uniformly random action, drawn from ``rng`` (the paper's "random walk")."""
    return int(rng.integers(len(ACTIONS)))


def pass_policy(observation: int, rng: np.random.Generator) -> int:
    """Turn until a kick would go toward the mate, then pass; stop if the ball is not at the feet.

    Uses the observation only: the ``ball`` bin 0 (at feet) and the
    ``destination`` bin (0 aligned, 1 left, 2 right, 3 behind).
    """
    ball, _, _, dest, _ = unflatten(observation)
    if ball != 0:
        return STOP
    if dest == 0:
        return PASS_KICK
    return TURN_RIGHT if dest == 2 else TURN_LEFT


#: Policies by name, as the CLI offers them.
POLICIES = {"random": random_policy, "stop": stop_policy, "pass": pass_policy}
