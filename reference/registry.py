"""The learner registry: one table of the learners, read by everything that builds one (REG-1).

Each learner has one entry, :class:`LearnerEntry`: its key (``"improved_parp"``),
its class, the name tables and plots give it (``"Improved PARP"``), its
configuration class, whether it takes the cut γ (decided by its
configuration: a ``gamma`` field) and the fixed number that keys its random
streams in the reproduction (REP-4; None for a learner the reproduction
does not run).  :data:`LEARNERS` maps key to entry; :func:`make_learner`
builds any of them.  ``xol compare``, ``xol reproduce``, the conformance
adapter, the camera experiments and the benchmarks all read this table, so
a learner registered here (:func:`register`, or :func:`registered` for the
span of a ``with`` block, as the tests do) is available to all of them.

>>> LEARNERS["improved_parp"].name, LEARNERS["improved_parp"].takes_gamma, LEARNERS["paps"].takes_gamma
('Improved PARP', True, False)
>>> make_learner("improved_parp", 3, seed=0, gamma=0.5).config.gamma
0.5
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Iterator
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from .agent import Agent
from .errors import ConfigError
from .improved_parp import ImprovedPARP
from .paps import PAPS
from .parp import PARP
from .profit_sharing_agent import ProfitSharing
from .q_learning import QLearning
from .random_agent import RandomAgent
from .rpm import RPM

__all__ = ["LearnerEntry", "LEARNERS", "learner", "make_learner", "register", "unregister", "registered"]


@dataclass(frozen=True)
class LearnerEntry:
    """One learner of the registry (REG-1).

    Attributes
    ----------
    key : str
        The learner's key: lower case, words joined by ``_`` (``"q_learning"``);
        the conformance family of its vectors is ``learner_<key>``.
    cls : type
        The learner's class, a subclass of :class:`xol.Agent`; its name is the
        learner's name in the conformance protocol (``create``).
    name : str
        The name tables and plots give it (``"Q-learning"``); ``xol compare
        --agents`` takes these names.
    code : int or None
        The reproduction's method code, which keys the learner's random
        streams (REP-4); None if the reproduction does not run it.
    """

    key: str
    cls: type[Agent]
    name: str
    code: int | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.key, str) or not self.key.isidentifier() or self.key != self.key.lower():
            raise ConfigError("REG-1", "a learner's key must be a lower-case identifier", self.key)
        if not (isinstance(self.cls, type) and issubclass(self.cls, Agent)):
            raise ConfigError("REG-1", "a learner's class must be a subclass of xol.Agent", self.cls)
        if self.code is not None and (isinstance(self.code, bool) or not isinstance(self.code, int) or self.code < 1):
            raise ConfigError("REG-1", "a learner's stream code must be a whole number >= 1 or None", self.code)

    @property
    def config(self) -> type:
        """The learner's configuration class (``cls.Config``)."""
        return self.cls.Config

    @property
    def takes_gamma(self) -> bool:
        """Whether the learner takes the cut γ: whether its configuration has a ``gamma`` field."""
        return any(f.name == "gamma" for f in dataclasses.fields(self.config))


# The order is the one of spec/learners.md; the codes are the ones REP-4 fixes.
_LEARNERS: dict[str, LearnerEntry] = {
    e.key: e
    for e in (
        LearnerEntry("profit_sharing", ProfitSharing, "PS"),
        LearnerEntry("rpm", RPM, "RPM"),
        LearnerEntry("parp", PARP, "PARP", code=3),
        LearnerEntry("paps", PAPS, "PAPS", code=2),
        LearnerEntry("improved_parp", ImprovedPARP, "Improved PARP", code=1),
        LearnerEntry("q_learning", QLearning, "Q-learning", code=4),
        LearnerEntry("random", RandomAgent, "random", code=5),
    )
}

#: Key -> :class:`LearnerEntry`, read-only; :func:`register` adds to it.
LEARNERS = MappingProxyType(_LEARNERS)


def learner(key: str) -> LearnerEntry:
    """The entry of ``key``.

    Raises
    ------
    ConfigError
        REG-1 for a key that is not registered.
    """
    # Keys are strings: anything else is refused before it is hashed (a hostile __hash__ may raise anything).
    if isinstance(key, str) and key in _LEARNERS:
        return _LEARNERS[key]
    raise ConfigError("REG-1", f"unknown learner; choose from {sorted(_LEARNERS)}", key)


def check_config_fields(cls: Any, fields: Any) -> None:
    """Refuse a configuration field that learner ``cls`` does not have, citing AG-9b.

    The fields are those of the learner's row of the configuration table
    (``spec/learners.md`` section 1), which are its configuration
    dataclass's fields; ``kinds`` is Improved PARP's alone (KIND-2).

    >>> try:
    ...     check_config_fields(RandomAgent, {"gamma": 0.5})
    ... except ConfigError as e:
    ...     print(e.clause, "gamma" in str(e))
    AG-9b True
    """
    have = {f.name for f in dataclasses.fields(cls.Config)}
    unknown = sorted(set(fields) - have)
    if unknown:
        raise ConfigError(
            "AG-9b", f"{cls.__name__} has no configuration field {unknown[0]!r}; its fields are {sorted(have)}", fields
        )


def make_learner(key: str, actions: Any, *, seed: Any, observations: Any = None, **config: Any) -> Agent:
    """A learner of ``key`` over ``actions``: its class with ``Config(**config)`` (its defaults for the rest).

    ``seed`` is the learner's generator or seed (AG-7), ``observations`` its
    declared observation space (AG-8).  A field the configuration does not
    have is refused citing AG-9b, a value out of range by the configuration (AG-9).
    """
    entry = learner(key)
    check_config_fields(entry.cls, config)
    return entry.cls(actions, entry.config(**config), seed=seed, observations=observations)


def register(entry: LearnerEntry) -> LearnerEntry:
    """Add ``entry`` to :data:`LEARNERS` and return it.

    Raises
    ------
    ConfigError
        REG-1 if its key, its class's name, its display name or its stream
        code is already taken.
    """
    if not isinstance(entry, LearnerEntry):
        raise ConfigError("REG-1", "register takes a LearnerEntry", entry)
    for other in _LEARNERS.values():
        for what, mine, theirs in (
            ("key", entry.key, other.key),
            ("class name", entry.cls.__name__, other.cls.__name__),
            ("name", entry.name, other.name),
            ("stream code", entry.code, other.code),
        ):
            if mine is not None and mine == theirs:
                raise ConfigError("REG-1", f"the {what} is taken by learner {other.key!r}", mine)
    _LEARNERS[entry.key] = entry
    return entry


def unregister(key: str) -> LearnerEntry:
    """Remove the learner of ``key`` from :data:`LEARNERS` and return its entry (REG-1 if unknown)."""
    entry = learner(key)
    del _LEARNERS[key]
    return entry


@contextlib.contextmanager
def registered(entry: LearnerEntry) -> Iterator[LearnerEntry]:
    """Register ``entry`` for the span of a ``with`` block, then remove it again."""
    register(entry)
    try:
        yield entry
    finally:
        _LEARNERS.pop(entry.key, None)
