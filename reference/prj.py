"""The Penalty Rule Judgment algorithm (PRJ) as a least fixpoint.

A *penalty rule* has been penalised directly or can lead to a *penalty
state*; a penalty state is a state where every rule the agent knows is a
penalty rule or irrational.  PRJ finds all of them from the transitions the
agent has recorded.  Paper §2.1 and Fig. 2; spec ``spec/core.md`` sections
*Penalty rules and penalty states* (PEN-*) and *PRJ* (PRJ-*), interpretation
I-3.

Glossary: ``r`` rule ``(s, a)``; ``T[r]`` the states ``r`` has been seen to
lead to; ``K_s`` the rules known at state ``s``; ``P`` the penalty rules.
"""

from __future__ import annotations

from collections import defaultdict, deque
from collections.abc import Collection, Hashable, Iterable, Mapping
from dataclasses import dataclass
from typing import TypeVar

from .errors import SpecError
from .rules import _PLAIN_TYPES, Rule, check_hashable, check_rule, plain

__all__ = ["Judgment", "prj", "prj_spec", "penalty_states", "check_transitions"]

#: A rule type (``transitions`` is a Mapping, invariant in its keys: a ``dict[tuple[int, int], ...]`` is welcome).
_R = TypeVar("_R", bound=Rule)


@dataclass(frozen=True)
class Judgment:
    """The result of PRJ (PRJ-2).

    Attributes
    ----------
    rules : frozenset of rules
        The penalty rules.
    states : frozenset of states
        The penalty states.
    """

    rules: frozenset
    states: frozenset


def check_transitions(transitions: Mapping[_R, Collection[Hashable]]) -> Mapping[_R, Collection[Hashable]]:
    """Check that ``transitions`` maps rules to collections of states (PRJ-1).

    Returns the mapping itself, unchanged: the check allocates nothing, so
    PRJ stays linear and light on memory.
    """
    if not isinstance(transitions, Mapping):
        raise SpecError("PRJ-1", "transitions must map rules to collections of states", transitions)
    for rule, successors in transitions.items():
        check_rule(rule)
        if isinstance(successors, (str, bytes)) or not isinstance(successors, Collection):
            raise SpecError(
                "PRJ-1", "the successors of a rule must be a collection of states (not an iterator)", (rule, successors)
            )
        for s in successors:
            check_hashable(s, "RULE-2", "a state")
    return transitions


def _rule_set(rules: Iterable[Rule], clause: str) -> frozenset:
    """Read a collection of rules once, checking each (RULE-1, RULE-2)."""
    if isinstance(rules, (str, bytes)) or not isinstance(rules, Collection):
        raise SpecError(clause, "expected a collection of rules (a set, list or tuple)", rules)
    return frozenset(map(check_rule, rules))


def prj(
    transitions: Mapping[_R, Collection[Hashable]],
    penalized: Iterable[Rule],
    irrational: Iterable[Rule] = frozenset(),
) -> Judgment:
    """Judge every penalty rule and penalty state (PRJ-1..PRJ-5, PEN-1..PEN-4).

    The known rules are the keys of ``transitions`` together with
    ``penalized`` and ``irrational`` (PRJ-3).  The result is the least
    fixpoint of

    * every rule in ``penalized`` is a penalty rule (PEN-1);
    * a state with at least one known rule is a penalty state iff every rule
      known there is a penalty rule or irrational (PEN-2, PEN-3);
    * a rule is a penalty rule if any state in ``T[r]`` is a penalty state
      (PEN-1).

    It is computed with a worklist over per-state counters of *live* rules
    (known, not irrational, not yet penalty), in the manner of Kahn's
    algorithm: time linear in rules plus transitions (PRJ-4).

    Parameters
    ----------
    transitions : mapping of rule to collection of states
        Each experienced rule and the states it has been seen to lead to.
    penalized : collection of rules
        The rules that received a penalty directly.
    irrational : collection of rules, optional
        The rules known to be irrational (RAT-3).

    Returns
    -------
    Judgment
        ``rules`` are the penalty rules and ``states`` the penalty states.

    Raises
    ------
    SpecError
        PRJ-1 for a malformed ``transitions``; RULE-1/RULE-2 for a malformed
        rule or state.

    Examples
    --------
    ``y`` can go only to the trap ``z``; ``x`` can still go to ``w``:

    >>> T = {("x", "a"): {"y"}, ("x", "b"): {"w"}, ("y", "a"): {"z"}, ("z", "a"): set()}
    >>> j = prj(T, penalized={("z", "a")})
    >>> sorted(j.rules), sorted(j.states)
    ([('x', 'a'), ('y', 'a'), ('z', 'a')], ['y', 'z'])
    """
    if not isinstance(transitions, Mapping):
        raise SpecError("PRJ-1", "transitions must map rules to collections of states", transitions)
    base = _rule_set(penalized, "PRJ-1")
    irr = _rule_set(irrational, "PRJ-1")

    # One pass over the transitions checks them (PRJ-1) and builds both
    # indexes: live[s], the rules known at s that are neither irrational nor
    # penalty yet, and leads_to[s'], the rules r with s' in T[r].
    live: dict[Hashable, int] = defaultdict(int)
    leads_to: dict[Hashable, list[Rule]] = defaultdict(list)
    plain_types = _PLAIN_TYPES
    r: Rule  # a key of transitions, or the rule check_rule gives for it
    for r, successors in transitions.items():
        if (
            not isinstance(r, tuple)
            or len(r) != 2
            or type(r[0]) not in plain_types
            or type(r[1]) not in plain_types
            or r[0] != r[0]
            or r[1] != r[1]
        ):
            r = check_rule(r)  # raises RULE-1/2/3, or gives the rule without numpy scalars (RULE-3)
        if isinstance(successors, (str, bytes)) or not isinstance(successors, Collection):
            raise SpecError(
                "PRJ-1", "the successors of a rule must be a collection of states (not an iterator)", (r, successors)
            )
        live[r[0]] += r not in irr
        for s2 in successors:
            if type(s2) not in plain_types:
                check_hashable(s2, "RULE-2", "a state")  # raises: unhashable, or == unusable (RULE-3)
                s2 = plain(s2)
            elif s2 != s2:  # NaN: never equal to itself, so never found again (RULE-2)
                check_hashable(s2, "RULE-2", "a state")
            leads_to[s2].append(r)
    for r in (base | irr).difference(transitions):  # known, but lead nowhere (PRJ-3)
        live[r[0]] += r not in irr

    penalty_rules: set[Rule] = set()
    queue: deque[Hashable] = deque()

    def mark_rule(r: Rule) -> None:
        if r in penalty_rules:
            return
        penalty_rules.add(r)
        if r not in irr:
            s = r[0]
            live[s] -= 1
            if live[s] == 0:
                queue.append(s)

    for r in base:
        mark_rule(r)
    # States whose known rules are all irrational are penalty states outright.
    queue.extend(s for s, n in live.items() if n == 0)

    # Invariant: a state is queued when its live count reaches zero (it may be
    # queued twice, hence `marked`); every state in `marked` is a penalty state.
    marked: set[Hashable] = set()
    while queue:
        s = queue.popleft()
        if s in marked:
            continue
        marked.add(s)
        for r in leads_to.get(s, ()):
            mark_rule(r)
    return Judgment(rules=frozenset(penalty_rules), states=frozenset(marked))


def penalty_states(known: Iterable[Rule], penalty: frozenset, irrational: frozenset) -> frozenset:
    """The states whose known rules are all penalty or irrational (PEN-2, PEN-3)."""
    at: dict[Hashable, list[Rule]] = defaultdict(list)
    for r in known:
        at[r[0]].append(r)
    return frozenset(s for s, rules in at.items() if all(r in penalty or r in irrational for r in rules))


# --- spec form ---------------------------------------------------------------


def prj_spec(
    transitions: Mapping[_R, Collection[Hashable]],
    penalized: Iterable[Rule],
    irrational: Iterable[Rule] = frozenset(),
) -> Judgment:
    """Spec form of :func:`prj`: apply PEN-1 and PEN-2 until nothing changes.

    Starting from no marks and iterating the (monotone) definitions reaches
    their least fixpoint, by the Knaster-Tarski theorem.  Quadratic or worse.
    """
    T = {r: frozenset(succ) for r, succ in check_transitions(transitions).items()}
    base = _rule_set(penalized, "PRJ-1")
    irr = _rule_set(irrational, "PRJ-1")
    known = set(T) | base | irr
    rules: frozenset = frozenset()
    while True:
        states = penalty_states(known, rules, irr)  # PEN-2
        new = base | {r for r in known if any(s2 in states for s2 in T.get(r, ()))}  # PEN-1
        if new == rules:
            return Judgment(rules=frozenset(rules), states=penalty_states(known, rules, irr))
        rules = frozenset(new)
