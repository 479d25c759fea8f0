"""Small fixed policies of a learner, for the partner in the Gym wrapper, the CLI and tests.

A *policy* is a callable ``policy(observation, rng) -> action``: it takes a
flat observation (an ``int`` in ``range(9000)``, or in the range of the
config's reading of the bins, SOC-10a) and a
:class:`numpy.random.Generator`, and returns an action in ``range(7)``.
A policy that decodes the observation reads the fig5 bins unless told the
reading's sizes; :func:`policy_for` tells it.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np

from .config import ACTIONS, PASS_KICK, STOP, TURN_LEFT, TURN_RIGHT, SoccerConfig
from .observation import SIZES, sizes, unflatten

__all__ = ["stop_policy", "random_policy", "pass_policy", "policy_for", "POLICIES"]

Policy = Callable[[int, np.random.Generator], int]


def stop_policy(observation: int, rng: np.random.Generator) -> int:
    """Always ``stop``."""
    return STOP


def random_policy(observation: int, rng: np.random.Generator) -> int:
    """A uniformly random action, drawn from ``rng`` (the paper's "random walk")."""
    return int(rng.integers(len(ACTIONS)))


def pass_policy(observation: int, rng: np.random.Generator, sizes: tuple[int, ...] = SIZES) -> int:
    """Turn until a kick would go toward the mate, then pass; stop if the ball is not at the feet.

    Uses the observation only: the ``ball`` bin 0 (at feet) and the
    ``destination`` bin (0 aligned, 1 left, 2 right, 3 behind), which every
    reading of the bins has (SOC-10a); ``sizes`` are the reading's
    (:func:`policy_for` binds them).
    """
    ball, _, _, dest, _ = unflatten(observation, sizes)
    if ball != 0:
        return STOP
    if dest == 0:
        return PASS_KICK
    return TURN_RIGHT if dest == 2 else TURN_LEFT


#: The policies of this module that decode the flat observation, and so take the reading's ``sizes``.
_DECODING = (pass_policy,)


def policy_for(policy: Policy, config: SoccerConfig) -> Policy:
    """``policy`` as it is to be called on the flat observations of ``config``'s reading (SOC-10a).

    A policy of this module that decodes the observation (:func:`pass_policy`)
    gets the reading's sizes bound; any other policy, and every policy under
    the reading ``"fig5"``, is returned as it is.  The Gymnasium view and
    :func:`~xol.sim.soccer.trial.run_trial` call it on their policies; a policy
    of one's own that decodes observations must follow the reading itself.
    """
    if config.observation_bins == "fig5" or not any(policy is p for p in _DECODING):
        return policy
    return functools.partial(policy, sizes=sizes(config))  # type: ignore[call-arg]


#: Policies by name, as the CLI offers them.
POLICIES = {"random": random_policy, "stop": stop_policy, "pass": pass_policy}
