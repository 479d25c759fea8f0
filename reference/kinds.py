"""Penalty kinds with an order of importance (beyond the paper; ``spec/beyond.md`` KIND-*).

The paper's agents treat a miss, a short pass and a TimeOut as one penalty
(§4.1) and name telling them apart as future work.  With kinds ``K = (k1,
…, km)``, most important first, a rule keeps one ``Np_k`` per kind and its
level for kind ``k`` is ``PL_k = Np_k / N``.  A rule is a penalty rule if
``PL_k > gamma_k`` for some kind (KIND-4); where no rational non-penalty rule
is left, the least vector ``(PL_k1, …, PL_km)`` in the lexicographic order is
chosen, ties uniformly (KIND-5).

This module holds the pure parts, over plain data; the learner
(:class:`xol.ImprovedPARP` configured with ``kinds``) calls them.

Glossary: ``kinds`` the kind names in order of importance, ``gammas`` one cut
per kind in that order, ``levels`` one ``{action: PL_k}`` mapping per kind.
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping, Sequence
from fractions import Fraction
from typing import Any

from .errors import ConfigError, check_unit
from .selection import penalty_avoiding_policy

__all__ = ["check_kinds", "kind_gammas", "lexicographic_ranks", "kinds_policy", "is_penalty_rule_of_kinds"]


def check_kinds(kinds: Any) -> tuple:
    """Return ``kinds`` as a tuple if it is a non-empty sequence of distinct hashable names (KIND-2).

    >>> check_kinds(["miss", "short_pass", "timeout"])
    ('miss', 'short_pass', 'timeout')
    >>> check_kinds(("miss", "miss"))
    Traceback (most recent call last):
    ...
    xol.errors.ConfigError: [KIND-2] kinds must be distinct; got ('miss', 'miss')
    """
    if isinstance(kinds, (str, bytes, Mapping)) or not isinstance(kinds, Sequence) or not kinds:
        raise ConfigError("KIND-2", "kinds must be a non-empty sequence of kind names, most important first", kinds)
    out = tuple(kinds)
    for k in out:
        if k is None or isinstance(k, bool) or not _hashable(k):
            raise ConfigError("KIND-2", "each kind must be a hashable name, not None or a bool", k)
    if len(set(out)) != len(out):
        raise ConfigError("KIND-2", "kinds must be distinct", out)
    return out


def _hashable(value: Any) -> bool:
    try:
        hash(value)  # a tuple of lists is a Hashable that cannot be hashed
    except TypeError:
        return False
    return True


def kind_gammas(gamma: Any, kinds: tuple, *, clause: str = "KIND-2") -> tuple[float, ...]:
    """One cut per kind, in the order of ``kinds``: ``gamma`` a number for all, or a mapping kind -> number (KIND-2).

    >>> kind_gammas(0.8, ("miss", "timeout"))
    (0.8, 0.8)
    >>> kind_gammas({"timeout": 1.0, "miss": 0.2}, ("miss", "timeout"))
    (0.2, 1.0)
    """
    if isinstance(gamma, Mapping):
        if set(gamma) != set(kinds) or len(gamma) != len(kinds):
            raise ConfigError(clause, f"a gamma mapping must have exactly the kinds {kinds} as keys", dict(gamma))
        return tuple(check_unit(gamma[k], clause, f"gamma[{k!r}]") for k in kinds)
    return (check_unit(gamma, clause, "gamma"),) * len(kinds)


def is_penalty_rule_of_kinds(levels: Sequence[float], gammas: Sequence[float]) -> bool:
    """A rule is a penalty rule iff ``PL_k > gamma_k`` for at least one kind (KIND-4).

    >>> is_penalty_rule_of_kinds([0.1, 0.9], [0.5, 0.95])
    False
    >>> is_penalty_rule_of_kinds([0.6, 0.0], [0.5, 0.95])
    True
    """
    return any(pl > g for pl, g in zip(levels, gammas, strict=True))


def lexicographic_ranks(actions: Sequence[Hashable], levels: Sequence[Mapping[Hashable, float]]) -> dict:
    """Each action's dense rank in the lexicographic order of its level vector, most important kind first (KIND-5).

    Rank 0 is the least vector; actions with equal vectors share a rank.  A
    missing level is 0 (a rule never selected, PL-1).

    >>> lexicographic_ranks(["a", "b", "c"], [{"a": 0.3}, {"b": 0.6, "c": 0.1}])
    {'a': 2, 'b': 1, 'c': 0}
    """
    vectors = {a: tuple(float(lv.get(a, 0.0)) for lv in levels) for a in actions}
    order = sorted(set(vectors.values()))
    rank = {v: i for i, v in enumerate(order)}
    return {a: rank[vectors[a]] for a in actions}


def kinds_policy(
    actions: Sequence[Hashable],
    rational: Sequence[Hashable],
    weights: Mapping[Hashable, float],
    levels: Sequence[Mapping[Hashable, float]],
    gammas: Sequence[float],
    *,
    mode: str = "ps",
) -> dict:
    """Improved PARP's distribution at one state with penalty kinds (KIND-4, KIND-5).

    The penalty rules are those of ``PL_k > gamma_k`` for some kind; the
    candidates and their roulette are :func:`xol.penalty_avoiding_policy`'s
    (SEL-2..SEL-4).  Without a candidate the fallback is uniform over the
    lexicographically least level vectors: the dense ranks of
    :func:`lexicographic_ranks` are handed to ``penalty_avoiding_policy`` as
    its levels (as ``rank / ranks``, in [0, 1]), whose SEL-5 picks the least,
    ties uniformly.

    Parameters
    ----------
    actions : sequence
        The action set, in its fixed order.
    rational : collection
        Actions whose rule here is rational.
    weights : mapping
        PS[+] weight per action.
    levels : sequence of mappings
        ``{action: PL_k}`` per kind, most important first.
    gammas : sequence of float
        The cut per kind, in the same order.
    mode : {"ps", "rpm"}
        As in :func:`xol.penalty_avoiding_policy`.

    Examples
    --------
    Both rules are penalty rules with ``gamma = 0``; ``b`` has no penalty of
    the important kind, so it is chosen (the case of the issue's two-kind
    world):

    >>> kinds_policy(["a", "b"], [], {}, [{"a": 0.3, "b": 0.0}, {"a": 0.0, "b": 0.6}], [0.0, 0.0])
    {'a': 0.0, 'b': 1.0}
    """
    if len(levels) != len(gammas):
        raise ConfigError("KIND-4", "one level mapping per kind and one gamma per kind", (len(levels), len(gammas)))
    penalty = [a for a in actions if is_penalty_rule_of_kinds([lv.get(a, 0.0) for lv in levels], gammas)]
    ranks = lexicographic_ranks(actions, levels)
    top = max(ranks.values()) + 1
    # SEL-5 takes levels in [0, 1]: rank / top keeps the order and the ties, exactly.
    return penalty_avoiding_policy(
        actions, rational, penalty, weights, {a: Fraction(r, top) for a, r in ranks.items()}, mode=mode
    )
