"""Rational, irrational and unclassified rules.

A rule is *rational* once it lies on the detour-free path of a reward-ended
episode, *irrational* while it has appeared in reward-ended episodes but only
ever on their detours, and *unclassified* until it appears in a reward-ended
episode at all.  Paper §2.1; spec ``spec/core.md`` section *Rationality*
(RAT-*) and interpretation I-2.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from .detours import detour_free_path, detour_free_path_spec
from .errors import SpecError, check_iterable
from .prj import _rule_set
from .rules import OUTCOMES, Rule, check_episode, check_rule

__all__ = [
    "Classification",
    "rational_rules",
    "classify",
    "classify_outcomes",
    "rule_class",
    "rational_rules_spec",
    "classify_spec",
]


@dataclass(frozen=True)
class Classification:
    """The rules proven rational, and those seen only on detours (RAT-2, RAT-3).

    Attributes
    ----------
    rational : frozenset of rules
        Rules on the detour-free path of at least one reward-ended episode.
    irrational : frozenset of rules
        Rules of reward-ended episodes that were never on such a path.
        Disjoint from ``rational``.

    Raises
    ------
    SpecError
        RAT-6 if either is not a collection of rules (RULE-1, RULE-2 for a
        malformed rule), or a rule is in both.
    """

    rational: frozenset = field(default_factory=frozenset)
    irrational: frozenset = field(default_factory=frozenset)

    def __post_init__(self) -> None:
        rational = _rule_set(self.rational, "RAT-6")
        irrational = _rule_set(self.irrational, "RAT-6")
        both = rational & irrational
        if both:
            raise SpecError("RAT-6", "a rule cannot be both rational and irrational", sorted(both, key=repr))
        object.__setattr__(self, "rational", rational)
        object.__setattr__(self, "irrational", irrational)

    @classmethod
    def _of(cls, rational: frozenset, irrational: frozenset) -> Classification:
        # Sets built by `add` from checked rules: disjoint by construction.
        c = object.__new__(cls)
        object.__setattr__(c, "rational", rational)
        object.__setattr__(c, "irrational", irrational)
        return c

    def add(self, episode: Sequence[Rule]) -> Classification:
        """Return the classification after one more reward-ended episode (RAT-2)."""
        rules = check_episode(episode)
        rational = self.rational | rational_rules(rules)
        seen = self.rational | self.irrational | frozenset(rules)
        return Classification._of(rational, seen - rational)


def rational_rules(episode: Sequence[Rule]) -> frozenset:
    """The rules at the positions of the episode's detour-free path (RAT-1).

    Examples
    --------
    >>> sorted(rational_rules([("x", "b"), ("x", "a"), ("y", "a"), ("z", "a"), ("y", "b")]))
    [('x', 'a'), ('y', 'b')]
    """
    rules = check_episode(episode)
    return frozenset(rules[p] for p in detour_free_path(rules))


def classify(episodes: Iterable[Sequence[Rule]]) -> Classification:
    """Classify the rules of a sequence of reward-ended episodes (RAT-2..RAT-5).

    Parameters
    ----------
    episodes : iterable of episodes
        Only reward-ended episodes: a penalty-ended episode classifies no rule
        (RAT-5), so the caller leaves it out.

    Returns
    -------
    Classification
        A rule of these episodes that is not rational is irrational; a rule
        in none of them is in neither set (unclassified, RAT-4).

    Examples
    --------
    The two episodes of Fig. 1: ``za`` turns rational with the second.

    >>> ep1 = [("x", "b"), ("x", "a"), ("y", "a"), ("z", "a"), ("y", "b")]
    >>> ep2 = [("x", "a"), ("z", "a"), ("y", "b")]
    >>> c = classify([ep1, ep2])
    >>> sorted(c.rational), sorted(c.irrational)
    ([('x', 'a'), ('y', 'b'), ('z', 'a')], [('x', 'b'), ('y', 'a')])
    """
    check_iterable(episodes, "EPI-1", "the episodes")
    result = Classification()
    for episode in episodes:
        result = result.add(episode)
    return result


def classify_outcomes(episodes: Iterable[tuple[Sequence[Rule], str]]) -> Classification:
    """Classify from ``(episode, outcome)`` pairs: penalty-ended ones are skipped (RAT-5).

    >>> ep = [("x", "a"), ("y", "a")]
    >>> classify_outcomes([(ep, "penalty")]) == Classification()
    True
    """
    check_iterable(episodes, "EPI-1", "the (episode, outcome) pairs")
    result = Classification()
    for pair in episodes:
        if not isinstance(pair, tuple) or len(pair) != 2:
            raise SpecError("EPI-1", "expected (episode, outcome) pairs", pair)
        episode, outcome = pair
        rules = check_episode(episode)  # checked whatever the outcome
        if not isinstance(outcome, str) or outcome not in OUTCOMES:
            raise SpecError("EPI-1", f"an outcome must be one of {OUTCOMES}", outcome)
        if outcome == "reward":  # RAT-5: a penalty-ended episode classifies nothing
            result = result.add(rules)
    return result


def rule_class(rule: Rule, classification: Classification) -> str:
    """``"rational"``, ``"irrational"`` or ``"unclassified"`` (RAT-4).

    Raises
    ------
    SpecError
        RAT-6 if ``classification`` is not a :class:`Classification` or its
        two sets overlap; the rule clauses for a malformed rule.
    """
    rule = check_rule(rule)
    if not isinstance(classification, Classification):
        raise SpecError("RAT-6", "expected a Classification", classification)
    if not classification.rational.isdisjoint(classification.irrational):
        raise SpecError(
            "RAT-6",
            "a rule cannot be both rational and irrational",
            sorted(classification.rational & classification.irrational, key=repr),
        )
    if rule in classification.rational:
        return "rational"
    if rule in classification.irrational:
        return "irrational"
    return "unclassified"


# --- spec forms --------------------------------------------------------------


def rational_rules_spec(episode: Sequence[Rule]) -> frozenset:
    """Spec form of :func:`rational_rules` (RAT-1), on the spec-form path."""
    return frozenset(episode[p] for p in detour_free_path_spec(episode))


def classify_spec(episodes: Iterable[Sequence[Rule]]) -> Classification:
    """Spec form of :func:`classify`: RAT-2 and RAT-3 as set comprehensions."""
    episodes = [check_episode(e) for e in check_iterable(episodes, "EPI-1", "the episodes")]
    appeared = {r for e in episodes for r in e}
    rational = {r for r in appeared if any(r in rational_rules_spec(e) for e in episodes)}
    irrational = {
        r for r in appeared if any(r in e for e in episodes) and all(r not in rational_rules_spec(e) for e in episodes)
    }
    return Classification(frozenset(rational), frozenset(irrational))
