"""Action selection: roulette over candidates, else the least penalty level.

Improved PARP's candidates at a state are its rational rules that are not
penalty rules.  If there are any, it selects among them by PS[+] roulette
(or, as an option, uniformly as RPM does); otherwise it selects the rule of
least penalty level, ties drawn uniformly.  Paper §3.3; spec
``spec/core.md`` section *Action selection* (SEL-*).

A *distribution* here is a dict ``{action: probability}`` over the whole
action set, in the action set's order, zeros included.  Tie-breaking and
sampling are written down in :func:`sample` and SEL-7.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Hashable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import SpecError, check_choice, check_float, check_real, exact
from .rules import check_hashable, plain

if TYPE_CHECKING:
    from fractions import Fraction

__all__ = [
    "roulette",
    "uniform",
    "least",
    "penalty_avoiding_policy",
    "sample",
    "check_actions",
    "penalty_avoiding_policy_spec",
]


def check_actions(actions: Sequence[Hashable]) -> tuple:
    """Return the action set as a tuple: non-empty, hashable, no duplicates (SEL-1).

    It must be a sequence (list, tuple, range): its order fixes the order of
    every distribution and of sampling, so a set, whose order can change
    between processes, is refused.  A numpy scalar action is taken as its
    Python value (RULE-3).
    """
    if isinstance(actions, (str, bytes)) or not isinstance(actions, Sequence):
        raise SpecError("SEL-1", "the action set must be a sequence (list, tuple or range) of actions", actions)
    acts = tuple(actions)
    if not acts:
        raise SpecError("SEL-1", "the action set must not be empty", list(acts))
    for a in acts:
        check_hashable(a, "RULE-2", "an action")
    acts = tuple(map(plain, acts))
    if len(set(acts)) != len(acts):
        raise SpecError("SEL-1", "the action set must not contain duplicates", list(acts))
    return acts


def _weight(value: object) -> float:
    w = check_float(value, "SEL-3", "a weight")
    if w < 0:
        raise SpecError("SEL-3", "a weight must be non-negative", value)
    return w


def _level(value: Any) -> Any:
    """A penalty level as given (compared exactly, SEL-5): real, finite, in [0, 1]."""
    check_real(value, "SEL-5", "a penalty level")
    if not 0 <= exact(value) <= 1:
        raise SpecError("SEL-5", "a penalty level must lie in [0, 1] (PL-1)", value)
    return value


def _mapping(values: object, clause: str, what: str) -> Mapping:
    if not isinstance(values, Mapping):
        raise SpecError(clause, f"{what} must be a mapping from actions", values)
    return values


def _action_subset(actions: object, clause: str, what: str) -> frozenset:
    """A collection of actions, read once; a string or an iterator is refused."""
    if isinstance(actions, (str, bytes)) or not isinstance(actions, Collection):
        raise SpecError(clause, f"{what} must be a collection of actions (a set, list or tuple)", actions)
    items = tuple(actions)
    for a in items:
        check_hashable(a, "RULE-2", "an action")
    return frozenset(map(plain, items))


def safe_fsum(values: Sequence[float]) -> tuple[float, int]:
    """``(total, e)`` with ``total * 2**e == math.fsum(values)``, never overflowing (SEL-3).

    ``math.fsum`` raises OverflowError when the exact sum of finite floats
    exceeds the float range (weights near 1e308).  Then every value is
    scaled by the same power of two, which is exact, so ``w / total`` of the
    scaled values is the ratio the unscaled ones would give in unbounded
    range (a value that scaling makes subnormal loses bits, far below any
    weight that matters).  ``e`` is 0 unless scaling was needed.

    >>> total, e = safe_fsum([1e308, 1e308])
    >>> e > 0 and total == 2 * math.ldexp(1e308, -e)
    True
    """
    try:
        return math.fsum(values), 0
    except OverflowError:
        e = max(math.frexp(v)[1] for v in values) + 1
        return math.fsum(math.ldexp(v, -e) for v in values), e


def uniform(actions: Sequence[Hashable]) -> dict:
    """Probability ``1/len(actions)`` each."""
    acts = check_actions(actions)
    p = 1.0 / len(acts)
    return {a: p for a in acts}


def roulette(weights: Mapping[Hashable, float]) -> dict:
    """Roulette selection: each action with probability ``w / sum(w)`` (SEL-3).

    If every weight is zero the distribution is uniform (SEL-3).

    >>> roulette({"a": 1.0, "b": 3.0})
    {'a': 0.25, 'b': 0.75}
    """
    weights = _mapping(weights, "SEL-3", "weights")
    acts = check_actions(list(weights))
    ws = dict(zip(acts, map(_weight, weights.values())))
    total, e = safe_fsum(list(ws.values()))
    if total == 0.0:
        return uniform(list(ws))
    return {a: math.ldexp(w, -e) / total for a, w in ws.items()}


def least(values: Mapping[Hashable, float | Fraction]) -> dict:
    """Uniform over the actions of least value, by exact comparison (SEL-5).

    The values are compared as given (a ``Fraction(1, 3)`` and the float
    ``1/3`` differ), and must be finite reals.

    >>> least({"a": 0.5, "b": 0.0, "c": 0.0})
    {'a': 0.0, 'b': 0.5, 'c': 0.5}
    """
    values = _mapping(values, "SEL-5", "values")
    acts = check_actions(list(values))
    exact_values = [exact(check_real(v, "SEL-5", "a value")) for v in values.values()]
    lowest = min(exact_values)
    ties = [v == lowest for v in exact_values]
    p = 1.0 / sum(ties)
    return {a: (p if tie else 0.0) for a, tie in zip(acts, ties)}


def penalty_avoiding_policy(
    actions: Sequence[Hashable],
    rational: Collection[Hashable],
    penalty: Collection[Hashable],
    weights: Mapping[Hashable, float],
    levels: Mapping[Hashable, float | Fraction],
    *,
    mode: str = "ps",
) -> dict:
    """Improved PARP's distribution over the actions at one state (SEL-1..SEL-6).

    Parameters
    ----------
    actions : sequence
        The whole action set, in its fixed order.
    rational : collection
        Actions whose rule at this state is rational.
    penalty : collection
        Actions whose rule at this state is a penalty rule (PL > gamma).
    weights : mapping
        PS[+] weight of each action's rule; missing means 0.
    levels : mapping
        Penalty level of each action's rule; missing means 0 (never
        selected, PL-1).
    mode : {"ps", "rpm"}
        ``"ps"``: roulette over the candidates' weights; ``"rpm"``: uniform
        over the candidates (SEL-4).

    Returns
    -------
    dict
        ``{action: probability}`` over ``actions``, zeros included.

    Examples
    --------
    ``b`` is rational but a penalty rule, so ``a`` is the only candidate:

    >>> penalty_avoiding_policy(["a", "b", "c"], {"a", "b"}, {"b"}, {"a": 2.0, "b": 5.0}, {})
    {'a': 1.0, 'b': 0.0, 'c': 0.0}

    No candidate at all: the least penalty level wins, and ``c`` was never
    selected, so its level is 0:

    >>> penalty_avoiding_policy(["a", "b", "c"], {"b"}, {"b"}, {}, {"a": 0.5, "b": 0.9})
    {'a': 0.0, 'b': 0.0, 'c': 1.0}
    """
    acts = check_actions(actions)
    check_choice(mode, ("ps", "rpm"), "SEL-4", "mode")
    rational = _action_subset(rational, "SEL-2", "rational")
    penalty = _action_subset(penalty, "SEL-2", "penalty")
    weights = _mapping(weights, "SEL-3", "weights")
    levels = _mapping(levels, "SEL-5", "levels")
    candidates = [a for a in acts if a in rational and a not in penalty]  # SEL-2
    if candidates:
        if mode == "rpm":
            chosen = uniform(candidates)
        else:
            chosen = roulette({a: weights.get(a, 0.0) for a in candidates})  # SEL-3
    else:
        chosen = least({a: _level(levels.get(a, 0.0)) for a in acts})  # SEL-5
    return {a: chosen.get(a, 0.0) for a in acts}


def sample(distribution: Mapping[Hashable, float], rng: np.random.Generator) -> Hashable:
    """Draw one action: a single ``u = rng.random()``, walked in dict order (SEL-7).

    The action returned is the first whose cumulative probability exceeds
    ``u``, skipping zero-probability actions; if rounding leaves ``u`` past the
    end, the last action of positive probability is returned.  The walk
    follows the mapping's own order: pass the policy of
    :func:`penalty_avoiding_policy` (action-set order), never a dict built
    from a set.

    Raises
    ------
    SpecError
        SEL-7 if ``rng`` is not a Generator, or the distribution has a
        negative or non-finite probability or does not sum to 1.
    """
    if not isinstance(rng, np.random.Generator):
        raise SpecError("SEL-7", "randomness must come from a numpy.random.Generator", rng)
    distribution = _mapping(distribution, "SEL-7", "a distribution")
    for p in distribution.values():
        if check_real(p, "SEL-7", "a probability") < 0:
            raise SpecError("SEL-7", "probabilities must be non-negative", dict(distribution))
    total, e = safe_fsum([check_float(p, "SEL-7", "a probability") for p in distribution.values()])
    if e or abs(total - 1.0) > 1e-9:
        raise SpecError("SEL-7", "probabilities must sum to 1 (within 1e-9)", dict(distribution))
    u = rng.random()
    cumulative = 0.0
    last = None
    for a, p in distribution.items():
        if p <= 0.0:
            continue
        cumulative += p
        last = a
        if u < cumulative:
            return a
    if last is None:
        raise SpecError("SEL-7", "a distribution needs an action of positive probability", dict(distribution))
    return last


def penalty_avoiding_policy_spec(actions, rational, penalty, weights, levels, *, mode="ps") -> dict:
    """Spec form of :func:`penalty_avoiding_policy`, written from SEL-2..SEL-5.

    Sums run in action-set order with ``math.fsum``, so the result does
    not depend on the iteration order of any set.
    """
    acts = list(actions)
    rational, penalty = frozenset(rational), frozenset(penalty)
    cand = [a for a in acts if a in rational and a not in penalty]
    if cand:
        if mode == "rpm":
            return {a: (1 / len(cand) if a in cand else 0.0) for a in acts}
        total, e = safe_fsum([weights.get(a, 0.0) for a in cand])
        if total == 0:
            return {a: (1 / len(cand) if a in cand else 0.0) for a in acts}
        return {a: (math.ldexp(weights.get(a, 0.0), -e) / total if a in cand else 0.0) for a in acts}
    pl = {a: exact(levels.get(a, 0.0)) for a in acts}
    best = [a for a in acts if all(pl[a] <= pl[b] for b in acts)]
    return {a: (1 / len(best) if a in best else 0.0) for a in acts}
