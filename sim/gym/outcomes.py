"""From a Gymnasium step to an XoL outcome: a reward, a penalty (with a kind), or nothing (GYM-2, GYM-3).

An XoL learner takes an order of outcomes, not reward values (paper §1), so
every step of an environment is mapped to ``"reward"``, ``"penalty"``,
``("penalty", kind)`` or ``None`` (go on) by a function
``outcome(reward, terminated, truncated, info)``.  Any callable of that
signature will do; :class:`StepMapping` is the one the presets use: a
*rule* ``(reward, terminated) -> (outcome, kind)`` and what to do with a
truncation that the rule gives no outcome:

- ``truncation="discard"`` (default): nothing; the loop discards the
  agent's unfinished episode (AG-1), since Gymnasium's truncation is a
  time limit outside the task (interpretation W-2);
- ``truncation="penalty"``: a penalty of kind ``"timeout"``, the paper's
  TimeOut (§4.1).

The default mapping, :func:`sparse`, serves sparse tasks: a terminated
step with a positive reward is a reward, with a negative reward a penalty,
anything else nothing.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass
from typing import Any

from xol.agent import Outcome
from xol.errors import ConfigError, SpecError

__all__ = [
    "StepMapping",
    "sparse",
    "sparse_rule",
    "normalize",
    "TRUNCATION",
]

#: The two readings of a truncation the rule gives no outcome (GYM-3).
TRUNCATION = ("discard", "penalty")

Rule = Callable[[float, bool], tuple[str | None, Hashable]]


def sparse_rule(reward: float, terminated: bool) -> tuple[str | None, Hashable]:
    """The default rule (GYM-3): terminated with ``reward > 0``: reward; ``< 0``: penalty; else nothing.

    >>> sparse_rule(1.0, True), sparse_rule(-1.0, True), sparse_rule(0.0, True), sparse_rule(5.0, False)
    (('reward', None), ('penalty', None), (None, None), (None, None))
    """
    if terminated and reward > 0:
        return "reward", None
    if terminated and reward < 0:
        return "penalty", None
    return None, None


@dataclass(frozen=True)
class StepMapping:
    """An outcome function made of a rule and a truncation reading (GYM-3).

    Parameters
    ----------
    rule : callable
        ``rule(reward, terminated) -> (outcome, kind)``, outcome ``"reward"``,
        ``"penalty"`` or ``None``.
    truncation : {"discard", "penalty"}
        A truncated step whose rule gives no outcome: nothing (the agent's
        episode is discarded) or a penalty of kind ``"timeout"``.

    Examples
    --------
    >>> m = StepMapping(sparse_rule, truncation="penalty")
    >>> m(0.0, False, True, {}), m(1.0, True, False, {}), m(0.0, False, False, {}) is None
    (('penalty', 'timeout'), 'reward', True)
    """

    rule: Rule = sparse_rule
    #: ``"discard"`` or ``"penalty"``: what a truncated step with no outcome from the rule becomes
    #: (nothing, or a ``"timeout"`` penalty).
    truncation: str = "discard"

    def __post_init__(self) -> None:
        if self.truncation not in TRUNCATION:
            raise ConfigError("GYM-3", f"truncation must be one of {TRUNCATION}", self.truncation)

    def __call__(self, reward: float, terminated: bool, truncated: bool, info: Any = None):
        outcome, kind = self.rule(float(reward), bool(terminated))
        if outcome is None and truncated and self.truncation == "penalty":
            outcome, kind = "penalty", "timeout"
        if outcome is None:
            return None
        return outcome if kind is None else (outcome, kind)


def sparse(truncation: str = "discard") -> StepMapping:
    """The default outcome mapping for sparse tasks (GYM-3): :func:`sparse_rule` with ``truncation``."""
    return StepMapping(sparse_rule, truncation)


def normalize(value: Any) -> tuple[Outcome | None, Hashable]:
    """Check what an outcome function returned and split it into ``(outcome, kind)`` (GYM-2).

    Accepted: ``None``, ``"reward"``, ``"penalty"`` (or :class:`~xol.Outcome`
    members) and a pair ``("penalty", kind)``.

    Raises
    ------
    SpecError
        GYM-2 for anything else, a reward with a kind included.

    Examples
    --------
    >>> normalize(("penalty", "cliff"))
    (<Outcome.PENALTY: 'penalty'>, 'cliff')
    >>> normalize(None)
    (None, None)
    """
    if value is None:
        return None, None
    kind = None
    if isinstance(value, tuple):
        if len(value) != 2 or _as_outcome(value[0]) is not Outcome.PENALTY:
            raise SpecError("GYM-2", "an outcome pair must be ('penalty', kind)", value)
        value, kind = value
        try:
            hash(kind)
        except TypeError:
            raise SpecError("GYM-2", "a penalty kind must be hashable", kind) from None
    outcome = _as_outcome(value)
    if outcome is None:
        raise SpecError(
            "GYM-2", "an outcome function must return 'reward', 'penalty', ('penalty', kind) or None", value
        )
    return outcome, kind


def _as_outcome(value: Any) -> Outcome | None:
    if isinstance(value, str):  # Outcome is a str enum
        try:
            return Outcome(value)
        except ValueError:
            return None
    return None
