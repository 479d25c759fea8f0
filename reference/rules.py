"""Rules and episodes as plain data, and the checks that guard them.

Glossary: ``s`` state (sensory input), ``a`` action, ``r`` rule ``(s, a)``.

Spec: ``spec/core.md`` sections *Rule* (RULE-*) and *Episode* (EPI-*);
paper §2.1.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Sequence
from typing import Any, TypeAlias

from .errors import SpecError

__all__ = ["Rule", "Episode", "OUTCOMES", "check_rule", "check_episode", "states_of", "check_hashable", "split_episodes"]

#: A rule is the pair ``(state, action)`` (RULE-1).
Rule: TypeAlias = tuple[Hashable, Hashable]
#: An episode is the sequence of rules in the order they were selected (EPI-1).
Episode: TypeAlias = Sequence[Rule]
#: The two outcomes that end an episode (EPI-1, EPI-3).
OUTCOMES = ("reward", "penalty")


def check_hashable(value: Any, clause: str, what: str) -> None:
    """Raise :class:`SpecError` under ``clause`` unless ``value`` is hashable and equal to itself.

    A value that is not equal to itself (a float NaN) cannot be found again
    as a dict key by equality, so it cannot serve as a state (RULE-2).
    """
    try:
        hash(value)
    except TypeError:
        raise SpecError(clause, f"{what} must be hashable", value) from None
    if value != value:
        raise SpecError(clause, f"{what} must be equal to itself (NaN is not)", value)


def check_rule(rule: Any) -> Rule:
    """Return ``rule`` if it is a ``(state, action)`` pair of hashables (RULE-1, RULE-2).

    Raises
    ------
    SpecError
        ``RULE-1`` if ``rule`` is not a tuple of length 2, ``RULE-2`` if its
        state or action is unhashable.
    """
    if not isinstance(rule, tuple) or len(rule) != 2:
        raise SpecError("RULE-1", "a rule must be a (state, action) tuple", rule)
    check_hashable(rule[0], "RULE-2", "a state")
    check_hashable(rule[1], "RULE-2", "an action")
    return rule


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
    rules = tuple(episode)
    if not rules:
        raise SpecError("EPI-2", "an episode must not be empty", list(rules))
    for rule in rules:
        check_rule(rule)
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
