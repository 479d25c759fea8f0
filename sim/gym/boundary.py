"""What an environment hands the training loop, checked before anything acts on it (GYM-11).

Gymnasium's API is a contract: ``reset`` returns ``(observation, info)``,
``step`` returns the 5-tuple ``(observation, reward, terminated, truncated,
info)`` with a real reward, two bools and a dict.  An environment that
breaks it (the old gym 4-tuple, a NaN reward, a ``None`` flag) would
otherwise fail deep inside a learner with a bare ``TypeError``, or, worse,
be accepted: a NaN goal reward is neither ``> 0`` nor ``< 0``, so every
episode would end with no outcome.  Each check here raises one
:class:`EnvError` that names the environment and cites GYM-11; the
observation itself is checked against the observation space by the
reader of :mod:`xol.sim.gym.spaces`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from xol.errors import ObservationError, check_float

__all__ = ["EnvError", "StepCapWarning", "env_name", "check_reset", "check_step"]


class EnvError(ObservationError):
    """An environment returned a value outside Gymnasium's API or outside its own declared spaces (GYM-11).

    A :class:`~xol.ObservationError` (so a :class:`~xol.SpecError` and a
    ``ValueError``): code that caught the learner's AG-8 error for an
    observation out of its declared range catches this one too.
    """


class StepCapWarning(UserWarning):
    """An environment episode reached the loop's step cap with neither terminated nor truncated (GYM-10)."""


def env_name(env: Any) -> str:
    """The environment's registered id, else its class name: what messages call it."""
    env_id = getattr(getattr(env, "spec", None), "id", None)
    return env_id if isinstance(env_id, str) else type(env).__name__


def check_reset(result: Any, name: str) -> Any:
    """The observation of ``env.reset(...)``'s ``(observation, info)``, after checking its form (GYM-11).

    Raises
    ------
    EnvError
        GYM-11 for anything but a pair whose second item is a dict (the old
        gym API returned the observation alone).

    Examples
    --------
    >>> check_reset((3, {}), "Env")
    3
    >>> check_reset(3, "Env")
    Traceback (most recent call last):
    ...
    xol.sim.gym.boundary.EnvError: [GYM-11] Env.reset must return the gymnasium pair (observation, info); ...; got 3
    """
    if not isinstance(result, tuple) or len(result) != 2:
        raise EnvError(
            "GYM-11",
            f"{name}.reset must return the gymnasium pair (observation, info); an observation alone is the old gym API",
            result,
        )
    if not isinstance(result[1], dict):
        raise EnvError("GYM-11", f"the info of {name}.reset must be a dict (gymnasium API)", result[1])
    return result[0]


def check_step(result: Any, name: str) -> tuple[Any, Any, bool, bool, dict]:
    """``env.step(...)``'s 5-tuple with its reward, flags and info checked (GYM-11).

    The reward must be a finite real number (not a bool) that a float holds,
    ``terminated`` and ``truncated`` a ``bool`` or ``numpy.bool_`` (returned
    as ``bool``), ``info`` a dict.  The observation is returned as it is,
    for the observation space's reader to check.

    Raises
    ------
    EnvError
        GYM-11 naming what is wrong; a 4-tuple is named as the old gym API.

    Examples
    --------
    >>> check_step((1, 0.5, False, np.True_, {}), "Env")
    (1, 0.5, False, True, {})
    >>> check_step((1, 0.5, False, {}), "Env")
    Traceback (most recent call last):
    ...
    xol.sim.gym.boundary.EnvError: [GYM-11] gymnasium 5-tuple expected from Env.step: ... is the old gym API: ...
    """
    if not isinstance(result, tuple) or len(result) != 5:
        old = isinstance(result, tuple) and len(result) == 4
        raise EnvError(
            "GYM-11",
            f"gymnasium 5-tuple expected from {name}.step: (observation, reward, terminated, truncated, info)"
            + (
                "; a 4-tuple (observation, reward, done, info) is the old gym API: return terminated and "
                "truncated, or wrap the environment in shimmy's GymV21CompatibilityV0"
                if old
                else ""
            ),
            result,
        )
    obs, reward, terminated, truncated, info = result
    kind = type(reward)
    if not (kind is float and math.isfinite(reward) or kind is int and -_FLOAT_INT < reward < _FLOAT_INT):
        check_float(reward, "GYM-11", f"the reward of {name}.step", error=EnvError)  # the slow, general check
    if type(terminated) is not bool or type(truncated) is not bool:
        terminated = _flag(terminated, "terminated", name)
        truncated = _flag(truncated, "truncated", name)
    if not isinstance(info, dict):
        raise EnvError("GYM-11", f"the info of {name}.step must be a dict (gymnasium API)", info)
    return obs, reward, terminated, truncated, info


#: Every int of smaller magnitude converts to a finite float.
_FLOAT_INT = 2**1023


def _flag(flag: Any, what: str, name: str) -> bool:
    if not isinstance(flag, (bool, np.bool_)):
        raise EnvError("GYM-11", f"{what} of {name}.step must be a bool (gymnasium API)", flag)
    return bool(flag)
