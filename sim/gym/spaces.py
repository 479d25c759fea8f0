"""Which Gymnasium spaces the training loop takes, and what the agent sees of them (GYM-1, GYM-11, GYM-12).

An XoL learner keeps one table row per observation (AG-8), so the loop
takes only discrete observation spaces: ``Discrete`` (the agent sees a
Python ``int``), ``MultiDiscrete`` and a ``Tuple`` of ``Discrete`` (the
agent sees a tuple of Python ``int``).  Actions must be ``Discrete``.
Anything else is refused with a :class:`~xol.ConfigError` that names a
discretising wrapper, since the loop cannot choose bins for you.

Each observation is checked against the space before the agent sees it
(GYM-11): an integer (a Python or numpy integer, or a 0-d integer array;
never a bool, a float, even ``3.0``, or a string) in range, of the space's
exact shape; a float observation in a ``Discrete`` space used to be
truncated by ``int()`` without a word.  A learner's table of a declared
``Discrete`` space is allocated at once, so spaces whose rules
(observations x actions) exceed :data:`MAX_RULES` are refused before any
allocation (GYM-12).
Spec ``spec/worlds.md`` section *Training on Gymnasium environments*.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import Any

import numpy as np
from gymnasium import spaces

from xol.errors import ConfigError

from .boundary import EnvError

__all__ = [
    "observation_reader",
    "action_set",
    "action_range",
    "declared_observations",
    "check_table_size",
    "WRAPPER_HINT",
    "MAX_RULES",
]

#: What the GYM-1 error suggests for a space the loop cannot take.
WRAPPER_HINT = (
    "wrap the environment in a discretising observation wrapper, e.g. "
    "gymnasium.wrappers.DiscretizeObservation(env, bins=10) for a Box"
)

#: The most rules (observations x actions) a learner's tables are allocated for (GYM-12):
#: the learners' tables take 8 to 25 bytes a rule (``agent.memory()``; PARP the most),
#: so at most about 0.25 GB.
MAX_RULES = 10**7


def _is_tuple_of_discrete(space: spaces.Space) -> bool:
    return (
        isinstance(space, spaces.Tuple)
        and len(space.spaces) > 0
        and all(isinstance(s, spaces.Discrete) for s in space.spaces)
    )


def _integer(x: Any) -> int | None:
    """``x`` as a Python ``int`` if it is an integer scalar (never a bool), else None."""
    if type(x) is int:  # the common case first
        return x
    if isinstance(x, np.integer) or (isinstance(x, int) and not isinstance(x, bool)):
        return int(x)
    if isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
        return int(x)
    return None


def _refuse(space: spaces.Space, what: str, obs: Any) -> EnvError:
    return EnvError("GYM-11", f"the environment's observation must lie in its observation space {space}: {what}", obs)


def _discrete_reader(space: spaces.Discrete) -> Callable[[Any], int]:
    low, n = int(space.start), int(space.n)
    high = low + n

    def read(obs: Any) -> int:
        v = _integer(obs)
        if v is None:
            raise _refuse(space, "an integer (a Python or numpy integer; not a bool, float or string)", obs)
        if not low <= v < high:
            raise _refuse(space, f"an integer in {low} .. {high - 1}", obs)
        return v

    return read


def _multi_discrete_reader(space: spaces.MultiDiscrete) -> Callable[[Any], tuple]:
    low = np.asarray(space.start)
    high = low + np.asarray(space.nvec)
    shape = space.shape
    wanted = f"an integer array of shape {shape} (or a list or tuple of {shape[0]} integers)"

    def read(obs: Any) -> tuple:
        if isinstance(obs, np.ndarray):
            if obs.shape != shape or not np.issubdtype(obs.dtype, np.integer):
                raise _refuse(space, wanted, obs)
            arr = obs
        elif isinstance(obs, (list, tuple)) and len(obs) == shape[0]:
            items = [_integer(x) for x in obs]  # item by item: numpy would make [1, True] an int array
            if any(v is None for v in items):
                raise _refuse(space, wanted, obs)
            arr = np.array(items, dtype=object)  # Python ints, compared exactly whatever their size
        else:
            raise _refuse(space, wanted, obs)
        if not (np.all(low <= arr) and np.all(arr < high)):
            raise _refuse(space, f"each entry in its range {low.tolist()} .. {(high - 1).tolist()}", obs)
        return tuple(int(x) for x in arr.tolist())

    return read


def _tuple_reader(space: spaces.Space) -> Callable[[Any], tuple]:
    parts: list[Any] = list(getattr(space, "spaces", ()))  # a Tuple of Discrete (_is_tuple_of_discrete)
    bounds = [(int(s.start), int(s.start) + int(s.n)) for s in parts]
    size = len(bounds)

    def read(obs: Any) -> tuple:
        if isinstance(obs, np.ndarray) and obs.ndim == 1:
            obs = tuple(obs)
        if not isinstance(obs, (tuple, list)) or len(obs) != size:
            raise _refuse(space, f"a tuple of {size} integers", obs)
        out = []
        for i, ((low, high), x) in enumerate(zip(bounds, obs)):
            v = _integer(x)
            if v is None or not low <= v < high:
                raise _refuse(space, f"entry {i} an integer in {low} .. {high - 1} (not a bool, float or string)", obs)
            out.append(v)
        return tuple(out)

    return read


def observation_reader(space: spaces.Space) -> Callable[[Any], Hashable]:
    """The function that checks one observation of ``space`` and turns it into what the agent is given (GYM-1, GYM-11).

    ``Discrete``: a Python ``int``; ``MultiDiscrete`` (one-dimensional) and
    a ``Tuple`` of ``Discrete``: a tuple of ``int``.  numpy integers become
    Python ints, so observations hash and compare as the agent's tables
    expect.  The reader raises :class:`~xol.sim.gym.boundary.EnvError`
    (GYM-11) for an observation outside the space: a bool, a float (even
    ``3.0``), NaN, a string, None, an array of another shape or a float
    dtype, a value out of range.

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
    >>> observation_reader(spaces.Discrete(4))(2.0)
    Traceback (most recent call last):
    ...
    xol.sim.gym.boundary.EnvError: [GYM-11] the environment's observation must lie in its observation space
    Discrete(4): an integer (a Python or numpy integer; not a bool, float or string); got 2.0
    """
    if isinstance(space, spaces.Discrete):
        return _discrete_reader(space)
    if isinstance(space, spaces.MultiDiscrete) and len(space.nvec.shape) == 1:
        return _multi_discrete_reader(space)
    if _is_tuple_of_discrete(space):
        return _tuple_reader(space)
    raise ConfigError(
        "GYM-1",
        f"the observation space must be Discrete, a one-dimensional MultiDiscrete "
        f"or a Tuple of Discrete; {WRAPPER_HINT}",
        space,
    )


def _check_action_space(space: spaces.Space) -> tuple[int, int]:
    if not isinstance(space, spaces.Discrete):
        raise ConfigError(
            "GYM-1",
            "the action space must be Discrete (an XoL learner selects among "
            "discrete actions); wrap it, e.g. gymnasium.wrappers.DiscretizeAction",
            space,
        )
    return int(space.start), int(space.n)


def action_range(space: spaces.Space) -> range:
    """The actions of a ``Discrete`` action space as a ``range``, built without listing them (GYM-1)."""
    start, n = _check_action_space(space)
    return range(start, start + n)


def _counted_actions(space: spaces.Space) -> range:
    actions = action_range(space)
    if len(actions) > MAX_RULES:
        raise ConfigError("GYM-12", f"an action space of more than MAX_RULES = {MAX_RULES:,} actions is refused", space)
    return actions


def action_set(space: spaces.Space) -> tuple[int, ...]:
    """The actions of a ``Discrete`` action space, ``start .. start + n - 1`` (GYM-1, GYM-12).

    Raises
    ------
    ConfigError
        GYM-1 for another space; GYM-12 for more than :data:`MAX_RULES` actions.

    >>> from gymnasium import spaces
    >>> action_set(spaces.Discrete(3, start=1))
    (1, 2, 3)
    """
    return tuple(_counted_actions(space))


def check_table_size(observation_space: spaces.Space, action_space: spaces.Space) -> None:
    """Refuse, before anything is allocated, a declared table of more than :data:`MAX_RULES` rules (GYM-12).

    Only a ``Discrete`` observation space is declared (its rows are
    allocated at once); tuple-valued spaces make rows on first sight.

    >>> from gymnasium import spaces
    >>> check_table_size(spaces.Discrete(2**40), spaces.Discrete(4))
    Traceback (most recent call last):
    ...
    xol.errors.ConfigError: [GYM-12] a learner's tables for Discrete(1099511627776) x 4 actions would hold
    4,398,046,511,104 rules, more than MAX_RULES = 10,000,000; build the learner with observations=None ...
    """
    n_actions = len(_counted_actions(action_space))
    if isinstance(observation_space, spaces.Discrete):
        rules = int(observation_space.n) * n_actions
        if rules > MAX_RULES:
            raise ConfigError(
                "GYM-12",
                f"a learner's tables for {observation_space} x {n_actions} actions would hold {rules:,} rules, "
                f"more than MAX_RULES = {MAX_RULES:,}; build the learner with observations=None "
                "(rows made on first sight) or discretise the space more coarsely",
                observation_space,
            )


def declared_observations(space: spaces.Space) -> int | list | None:
    """The ``observations`` to declare to a learner for ``space`` (AG-8, GYM-12).

    ``Discrete(n)``: ``n`` (or the list ``start .. start + n - 1``);
    tuple-valued spaces: ``None``, so rows are made on first sight and a
    large product space costs only the observations met.  A ``Discrete``
    of more than :data:`MAX_RULES` observations is refused (GYM-12).
    """
    observation_reader(space)  # GYM-1: refuse a space the loop cannot take
    if isinstance(space, spaces.Discrete):
        check_table_size(space, spaces.Discrete(1))
        start, n = int(space.start), int(space.n)
        return n if start == 0 else list(range(start, start + n))
    return None
