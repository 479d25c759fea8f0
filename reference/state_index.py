"""The observation index of a learner: observations to table rows, checked against the declared space.

Every learner keeps its learned state in tables with one row per
observation; :class:`StateIndex` gives each observation its row, made on
first sight for an undeclared space, fixed in advance for a declared one,
and refuses an observation outside a declared space or one that is not
hashable or not equal to itself.  Spec: ``spec/learners.md`` AG-8 and
``spec/core.md`` RULE-2.
"""

from __future__ import annotations

import numbers
from collections.abc import Hashable, Sequence
from typing import Any, Literal, overload

import numpy as np

from .errors import ConfigError, ObservationError, check_whole, is_whole

__all__ = ["StateIndex"]

#: numpy's integer scalar types (``numpy.int64`` and the rest): the observations
#: of most envs (Gymnasium's ``Discrete``, the soccer env), told apart by type
#: at every act without the slow ``numbers.Integral`` check.
_NUMPY_INTEGERS = frozenset(np.dtype(c).type for c in np.typecodes["AllInteger"])


class StateIndex:
    """Maps observations to table rows, and checks them against the declared space (AG-8).

    Parameters
    ----------
    observations : None, int or sequence
        ``None``: any hashable observation, rows made on first sight.  An int
        ``n``: the observations are the integers ``0 .. n-1`` and the row is the
        observation itself.  A sequence: exactly those observations, rows in
        its order.
    """

    def __init__(self, observations: Any = None) -> None:
        self.declared = observations is not None
        self._identity = 0
        self._rows: dict[Hashable, int] = {}
        self._obs: list[Hashable] = []
        if observations is None:
            return
        if is_whole(observations):
            self._identity = check_whole(observations, "AG-8", "the number of observations", low=1, error=ConfigError)
            return
        if isinstance(observations, (str, bytes)) or not isinstance(observations, Sequence):
            raise ConfigError("AG-8", "observations must be None, a count or a sequence", observations)
        for s in observations:
            try:
                hash(s)
            except TypeError:
                raise ConfigError("RULE-2", "an observation must be hashable", s) from None
            if s != s:
                raise ConfigError("RULE-2", "an observation must be equal to itself (not a NaN)", s)
            if s in self._rows:
                raise ConfigError("AG-8", "the observation space has a duplicate", s)
            self._rows[s] = len(self._obs)
            self._obs.append(s)
        if not self._obs:
            raise ConfigError("AG-8", "the observation space must not be empty", list(observations))

    @property
    def capacity(self) -> int:
        """Rows that tables must hold now: the declared size, or the observations seen."""
        return self._identity or len(self._obs)

    @overload
    def row(self, s: Hashable, create: Literal[True] = ...) -> int: ...
    @overload
    def row(self, s: Hashable, create: bool) -> int | None: ...
    def row(self, s: Hashable, create: bool = True) -> int | None:
        """The row of ``s``; ``None`` for an undeclared space's unseen ``s`` when not ``create``.

        Raises
        ------
        ObservationError
            AG-8 if ``s`` lies outside the declared space.
        """
        if self._identity:
            if type(s) is int and 0 <= s < self._identity:  # the common case, fast
                return s
            if type(s) in _NUMPY_INTEGERS and 0 <= (v := int(s)) < self._identity:  # type: ignore[call-overload]
                return v  # the next most common, told by type
            # a numpy integer: is_whole written out, as this runs at every act
            if isinstance(s, numbers.Integral) and not isinstance(s, bool) and 0 <= s < self._identity:
                return int(s)
            raise ObservationError("AG-8", f"observation outside the declared space 0..{self._identity - 1}", s)
        try:
            r = self._rows.get(s)
        except TypeError:
            raise ObservationError("RULE-2", "an observation must be hashable", s) from None
        if r is not None:
            return r
        if self.declared:
            raise ObservationError("AG-8", "observation outside the declared space", s)
        if s != s:  # a NaN would be a new state at every step (RULE-2)
            raise ObservationError("RULE-2", "an observation must be equal to itself (not a NaN)", s)
        if not create:
            return None
        self._rows[s] = r = len(self._obs)
        self._obs.append(s)
        return r

    def observation(self, row: int) -> Hashable:
        """The observation of a row."""
        return row if self._identity else self._obs[row]

    def tables(self) -> list:
        """The containers this index holds, for memory accounting (empty for a count)."""
        return [] if self._identity else [self._rows, self._obs]
