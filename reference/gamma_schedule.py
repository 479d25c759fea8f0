"""γ schedules: the cut as a function of the trial number (beyond the paper; ``spec/beyond.md`` GAM-4).

The paper: "we should set γ large to get a goal in the initial phase of a
game […] set γ small to protect our goal" (§4.2).  A schedule maps the trial
number ``t`` (0-based) and the outcomes so far to a γ; the training loops
call :meth:`xol.ImprovedPARP.set_gamma` with it before each trial (GAM-4).
A value may be a number or, for a learner with penalty kinds, a mapping
kind -> number (KIND-2).

>>> s = linear(1.0, 0.5, trials=6)
>>> [round(s(t, ()), 2) for t in range(8)]
[1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.5, 0.5]
>>> steps({0: 1.0, 100: 0.8})(150, ())
0.8
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from .errors import ConfigError, check_unit, check_whole

__all__ = ["constant", "linear", "steps", "schedule_of", "gamma_for_trial"]

# A schedule: f(t, outcomes) -> gamma, outcomes those of trials 0 .. t-1.
Schedule = Callable[[int, Sequence[Any]], Any]


def _check_value(value: Any, clause: str) -> Any:
    if isinstance(value, Mapping):
        return {k: check_unit(v, clause, f"gamma[{k!r}]") for k, v in value.items()}
    return check_unit(value, clause, "gamma")


@dataclass(frozen=True)
class constant:  # noqa: N801  (a schedule reads as a function: constant(0.8))
    """γ is ``value`` at every trial."""

    #: The cut: a number, or a mapping kind -> number for a learner with kinds.
    value: Any

    def __post_init__(self) -> None:
        _check_value(self.value, "GAM-4")

    def __call__(self, t: int, outcomes: Sequence[Any] = ()) -> Any:
        return self.value


@dataclass(frozen=True)
class linear:  # noqa: N801
    """γ moves from ``start`` at ``t = 0`` to ``end`` at ``t = trials - 1`` in equal steps, then stays at ``end``."""

    #: γ at trial 0.
    start: float
    #: γ from trial ``trials - 1`` on.
    end: float
    #: The trials over which γ moves (at least 1).
    trials: int

    def __post_init__(self) -> None:
        check_unit(self.start, "GAM-4", "start")
        check_unit(self.end, "GAM-4", "end")
        check_whole(self.trials, "GAM-4", "trials", low=1, error=ConfigError)

    def __call__(self, t: int, outcomes: Sequence[Any] = ()) -> float:
        if self.trials == 1 or t >= self.trials - 1:
            return float(self.end)
        return self.start + (self.end - self.start) * t / (self.trials - 1)


@dataclass(frozen=True)
class steps:  # noqa: N801
    """γ is the value of the largest key ``t_i <= t``; the first key must be 0."""

    #: ``{first trial: γ}``; the keys are whole numbers and the first is 0.
    values: Mapping[int, Any]

    def __post_init__(self) -> None:
        if not isinstance(self.values, Mapping) or not self.values:
            raise ConfigError("GAM-4", "steps takes a non-empty mapping {trial: gamma}", self.values)
        keys = [check_whole(k, "GAM-4", "a step's trial", error=ConfigError) for k in self.values]
        if min(keys) != 0:
            raise ConfigError("GAM-4", "the first step must start at trial 0", sorted(keys))
        for v in self.values.values():
            _check_value(v, "GAM-4")
        object.__setattr__(self, "values", dict(sorted(self.values.items())))

    def __call__(self, t: int, outcomes: Sequence[Any] = ()) -> Any:
        current = None
        for k, v in self.values.items():
            if k <= t:
                current = v
        return current


def schedule_of(spec: Any) -> Schedule:
    """A schedule from a number or mapping (constant), or a callable ``f(t, outcomes)`` (GAM-4)."""
    if callable(spec):
        return spec
    return constant(spec)


def gamma_for_trial(schedule: Schedule, t: int, outcomes: Sequence[Any]) -> Any:
    """The schedule's γ for trial ``t``, checked before the trial starts (GAM-4).

    Raises
    ------
    ConfigError
        GAM-4 if the value is not a number in [0, 1] (or a mapping of them).
    """
    return _check_value(schedule(t, outcomes), "GAM-4")
