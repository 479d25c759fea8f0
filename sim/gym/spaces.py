"""Which Gymnasium spaces the training loop takes, and what the agent sees of them (GYM-1).

An XoL learner keeps one table row per observation (AG-8), so the loop
takes only discrete observation spaces: ``Discrete`` (the agent sees a
Python ``int``), ``MultiDiscrete`` and a ``Tuple`` of ``Discrete`` (the
agent sees a tuple of Python ``int``).  Actions must be ``Discrete``.
Anything else is refused with a :class:`~xol.ConfigError` that names a
discretising wrapper, since the loop cannot choose bins for you.
Spec ``spec/worlds.md`` section *Training on Gymnasium environments*.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import Any

import numpy as np
from gymnasium import spaces

from xol.errors import ConfigError

__all__ = ["observation_reader", "action_set", "declared_observations", "WRAPPER_HINT"]

#: What the GYM-1 error suggests for a space the loop cannot take.
WRAPPER_HINT = (
    "wrap the environment in a discretising observation wrapper, e.g. "
    "gymnasium.wrappers.DiscretizeObservation(env, bins=10) for a Box"
)


def _is_tuple_of_discrete(space: spaces.Space) -> bool:
    return (
        isinstance(space, spaces.Tuple)
        and len(space.spaces) > 0
        and all(isinstance(s, spaces.Discrete) for s in space.spaces)
    )


def observation_reader(space: spaces.Space) -> Callable[[Any], Hashable]:
    """The function that turns one observation of ``space`` into what the agent is given (GYM-1).

    ``Discrete``: ``int(obs)``; ``MultiDiscrete`` (one-dimensional) and a
    ``Tuple`` of ``Discrete``: a tuple of ``int``.  numpy integers become
    Python ints, so observations hash and compare as the agent's tables expect.

    Raises
    ------
    ConfigError
        GYM-1 for any other space, naming a discretising wrapper.

    Examples
    --------
    >>> from gymnasium import spaces
    >>> read = observation_reader(spaces.Tuple((spaces.Discrete(32), spaces.Discrete(2))))
    >>> read((np.int64(14), 1))
    (14, 1)
    """
    if isinstance(space, spaces.Discrete):
        return int
    if isinstance(space, spaces.MultiDiscrete) and len(space.nvec.shape) == 1:
        return lambda obs: tuple(int(x) for x in np.asarray(obs).reshape(-1))
    if _is_tuple_of_discrete(space):
        return lambda obs: tuple(int(x) for x in obs)
    raise ConfigError(
        "GYM-1",
        f"the observation space must be Discrete, a one-dimensional MultiDiscrete "
        f"or a Tuple of Discrete; {WRAPPER_HINT}",
        space,
    )


def action_set(space: spaces.Space) -> tuple[int, ...]:
    """The actions of a ``Discrete`` action space, ``start .. start + n - 1`` (GYM-1).

    >>> from gymnasium import spaces
    >>> action_set(spaces.Discrete(3, start=1))
    (1, 2, 3)
    """
    if not isinstance(space, spaces.Discrete):
        raise ConfigError(
            "GYM-1",
            "the action space must be Discrete (an XoL learner selects among "
            "discrete actions); wrap it, e.g. gymnasium.wrappers.DiscretizeAction",
            space,
        )
    start = int(space.start)
    return tuple(range(start, start + int(space.n)))


def declared_observations(space: spaces.Space) -> int | list | None:
    """The ``observations`` to declare to a learner for ``space`` (AG-8).

    ``Discrete(n)``: ``n`` (or the list ``start .. start + n - 1``);
    tuple-valued spaces: ``None``, so rows are made on first sight and a
    large product space costs only the observations met.
    """
    observation_reader(space)  # GYM-1: refuse a space the loop cannot take
    if isinstance(space, spaces.Discrete):
        start, n = int(space.start), int(space.n)
        return n if start == 0 else list(range(start, start + n))
    return None
