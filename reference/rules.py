"""Rules and episodes as plain data, and the checks that guard them.

Glossary: ``s`` state (sensory input), ``a`` action, ``r`` rule ``(s, a)``.

Spec: ``spec/core.md`` sections *Rule* (RULE-*) and *Episode* (EPI-*);
paper §2.1.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Sequence
from typing import Any, TypeAlias

import numpy as np

from .errors import SpecError, check_iterable

__all__ = [
    "Rule",
    "Episode",
    "OUTCOMES",
    "check_rule",
    "check_episode",
    "states_of",
    "check_hashable",
    "plain",
    "split_episodes",
]

#: A rule is the pair ``(state, action)`` (RULE-1).
Rule: TypeAlias = tuple[Hashable, Hashable]
#: An episode is the sequence of rules in the order they were selected (EPI-1).
Episode: TypeAlias = Sequence[Rule]
#: The two outcomes that end an episode (EPI-1, EPI-3).
OUTCOMES = ("reward", "penalty")


#: Types whose ``==`` always answers True or False and never needs :func:`plain`.
_PLAIN_TYPES = frozenset({int, str, float, bytes, bool, type(None)})

#: How deep :func:`plain` looks inside nested tuples (deeper values are kept as they are).
_PLAIN_DEPTH = 32


def plain(value: Any, _depth: int = 0) -> Any:
    """``value`` with every numpy scalar, also inside tuples, replaced by its Python value (RULE-3).

    A numpy scalar's ``==`` against a tuple broadcasts and returns an array
    (``np.int64(1) == (1, 2)``), so states mixing numpy integers and tuples
    could not be compared.  ``np.int64(3)`` and ``3`` are equal and hash
    alike, so the replacement changes no answer.  A value with nothing to
    replace is returned as the same object.

    >>> plain((np.int64(1), (np.float64(0.5), "a")))
    (1, (0.5, 'a'))
    """
    t = type(value)
    if t in _PLAIN_TYPES:
        return value
    if t is tuple:
        if _depth >= _PLAIN_DEPTH:
            return value
        items = tuple(plain(v, _depth + 1) for v in value)
        return value if all(a is b for a, b in zip(items, value)) else items
    if isinstance(value, np.generic):
        return value.item()
    return value


def check_hashable(value: Any, clause: str, what: str) -> None:
    """Raise :class:`SpecError` under ``clause`` unless ``value`` is hashable and equal to itself.

    A value that is not equal to itself (a float NaN) cannot be found again
    as a dict key by equality, so it cannot serve as a state (RULE-2).  A
    value whose ``hash`` or ``==`` raises, or whose ``==`` answers anything but
    True or False (an array), cannot be compared at all (RULE-3).
    """
    try:
        hash(value)
    except TypeError:
        raise SpecError(clause, f"{what} must be hashable", value) from None
    except Exception as exc:
        raise SpecError("RULE-3", f"{what} must hash without error (hash raised {type(exc).__name__})", value) from None
    if type(value) in _PLAIN_TYPES:
        if value != value:
            raise SpecError(clause, f"{what} must be equal to itself (NaN is not)", value)
        return
    try:
        same = value == value
        ok = same is True or same is False or isinstance(same, np.bool_)
        truth = bool(same) if ok else None
    except Exception as exc:
        raise SpecError("RULE-3", f"{what} must compare with == without error ({type(exc).__name__})", value) from None
    if not ok:
        raise SpecError("RULE-3", f"{what} must compare with == to True or False", value)
    if not truth:
        raise SpecError(clause, f"{what} must be equal to itself (NaN is not)", value)


def check_rule(rule: Any) -> Rule:
    """Return ``rule`` if it is a ``(state, action)`` pair of hashables (RULE-1, RULE-2).

    A numpy scalar in the state or action is replaced by its Python value
    (:func:`plain`, RULE-3); otherwise the rule itself is returned.

    Raises
    ------
    SpecError
        ``RULE-1`` if ``rule`` is not a tuple of length 2, ``RULE-2`` if its
        state or action is unhashable or not equal to itself, ``RULE-3`` if
        its ``hash`` or ``==`` raises or ``==`` answers something else than a
        bool.
    """
    if not isinstance(rule, tuple) or len(rule) != 2:
        raise SpecError("RULE-1", "a rule must be a (state, action) tuple", rule)
    s, a = rule
    if type(s) is int and type(a) is int:  # the learners' own rules: nothing to check
        return rule
    check_hashable(s, "RULE-2", "a state")
    check_hashable(a, "RULE-2", "an action")
    ps, pa = plain(s), plain(a)
    if ps is s and pa is a:
        return rule
    return (ps, pa)


def check_episode(episode: Iterable[Any]) -> tuple[Rule, ...]:
    """Return the episode as a tuple of checked rules (EPI-1, EPI-2).

    Raises
    ------
    SpecError
        ``EPI-1`` if it is not a sequence (a set, dict or generator is
        refused: its order is not the selection order), ``EPI-2`` if it is
        empty, and the rule clauses for a malformed rule.
    """
    if isinstance(episode, (str, bytes)) or not isinstance(episode, Sequence):
        # a set or a generator has no order that survives across processes
        raise SpecError("EPI-1", "an episode must be a sequence (list or tuple) of rules", episode)
    rules = tuple(map(check_rule, episode))
    if not rules:
        raise SpecError("EPI-2", "an episode must not be empty", list(rules))
    return rules


def states_of(episode: Sequence[Rule]) -> list[Hashable]:
    """The state of each position of an episode: ``s_i`` of rule ``(s_i, a_i)``."""
    return [s for s, _ in episode]


def split_episodes(history: Iterable[Any]) -> list[tuple[tuple[Rule, ...], str]]:
    """Cut a history of selections and outcomes into episodes (EPI-1, EPI-3).

    Parameters
    ----------
    history : iterable
        Rules ``(state, action)`` and outcomes ``"reward"`` / ``"penalty"``, in
        the order they happened.

    Returns
    -------
    list of (episode, outcome)
        Each episode is the run of rules since the previous outcome; after
        either outcome the next episode starts empty (EPI-3).  Rules after the
        last outcome form no episode yet and are not returned.

    Raises
    ------
    SpecError
        EPI-2 if an outcome follows no rule; the rule clauses for a
        malformed rule.

    Examples
    --------
    The selections of the paper's Fig. 1 b):

    >>> h = [("x","b"), ("x","a"), ("y","a"), ("z","a"), ("y","b"), "reward",
    ...      ("x","a"), ("z","a"), ("y","b"), "reward"]
    >>> [(len(e), o) for e, o in split_episodes(h)]
    [(5, 'reward'), (3, 'reward')]
    """
    check_iterable(history, "EPI-1", "a history")
    out: list[tuple[tuple[Rule, ...], str]] = []
    current: list[Rule] = []
    for item in history:
        if isinstance(item, str) and item in OUTCOMES:
            if not current:
                raise SpecError("EPI-2", f"the outcome {item!r} ends an empty episode", list(current))
            out.append((tuple(current), item))
            current = []  # EPI-3: the next episode starts empty
        else:
            current.append(check_rule(item))
    return out
