"""PRJ's two state marks: §2.1's (the default) and the literal Fig. 2's (a documented variant).

§2.1 calls a state a penalty state when every rule known there is a penalty
rule or irrational, and a rule a penalty rule when it *can* transit to a
penalty state (PEN-1, PEN-2): :func:`xol.prj` and :func:`xol.prj_episode`.
Fig. 2, read word for word, marks a state only when "there is no rule that
can transit to non-marked state": every successor of every rule known there
must be marked, and a reward counts as a successor that is not.  With
stochastic transitions the two differ (interpretation I-3): a state whose
only rule leads to a penalty state or to a safe one is a penalty state
under §2.1 and unmarked under Fig. 2.  This module holds the Fig. 2 mark,
named ``"fig2"``, for PRJ and PRJ[episode]; ``"s2.1"`` is the default.
Spec ``spec/core.md`` clauses PRJ-6 (the variant and its names), PRJ-7 (PRJ
under ``"fig2"``) and PRJE-7 (PRJ[episode] under ``"fig2"``).

Glossary: ``r`` rule ``(s, a)``; ``T[r]`` the states ``r`` has been seen to
lead to; ``K_s`` the rules known at state ``s``; a rule is *closed* when it
cannot transit to an unmarked state: never rewarded and every state of
``T[r]`` marked (a penalty counts as a marked successor).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable, Collection, Hashable, Iterable, Mapping, Sequence
from itertools import chain
from typing import Any, TypeVar

from .errors import SpecError, check_choice
from .prj import Judgment, _rule_set, check_transitions
from .prj_episode import episode_inputs, prj_episode
from .rules import Rule, check_hashable, check_rule, plain

__all__ = [
    "PRJ_MARKS",
    "check_mark",
    "prj_episode_for",
    "marked_states",
    "prj_fig2",
    "prj_fig2_spec",
    "prj_episode_fig2",
    "prj_episode_fig2_spec",
]

#: A state type (the counters are dicts, invariant in their keys: ``dict[int, int]`` is welcome).
_S = TypeVar("_S", bound=Hashable)

#: The two state marks of PRJ and PRJ[episode] (PRJ-6): §2.1's (PEN-2, PRJE-3; the default) and the literal Fig. 2's.
PRJ_MARKS = ("s2.1", "fig2")


def check_mark(mark: Any, *, error: type[SpecError] = SpecError) -> str:
    """Return ``mark`` if it is one of :data:`PRJ_MARKS`, else raise ``error`` citing PRJ-6.

    >>> check_mark("fig2")
    'fig2'
    """
    return check_choice(mark, PRJ_MARKS, "PRJ-6", "mark", error=error)


def prj_episode_for(mark: str) -> Callable[..., frozenset]:
    """PRJ[episode] under the state mark ``mark`` (PRJ-6).

    :func:`xol.prj_episode` for ``"s2.1"``, :func:`prj_episode_fig2` for
    ``"fig2"``; both take ``(episode, known_rules, penalty_rules,
    irrational)``.

    Raises
    ------
    SpecError
        PRJ-6 for any other name.

    >>> prj_episode_for("fig2").__name__
    'prj_episode_fig2'
    """
    return prj_episode_fig2 if check_mark(mark) == "fig2" else prj_episode


# --- PRJ under the Fig. 2 mark (PRJ-7) -------------------------------------------


def marked_states(open_: dict[_S, int], pending: dict[Any, int], leads_to: Mapping[_S, Iterable[Any]]) -> set[_S]:
    """The least fixpoint of Fig. 2's state mark, from its counters (PRJ-7, PRJE-7); Kahn's worklist.

    Parameters
    ----------
    open_ : dict
        For each state, how many rules known there are *open*: neither
        irrational, nor taken as closed, nor closed yet.  Changed in place.
    pending : dict
        For each open rule that can close, how many of its distinct
        successors are not marked yet.  Changed in place.
    leads_to : mapping
        For each state, the rules of ``pending`` that have it as a successor.

    Returns
    -------
    set
        The marked states: those whose count is 0, at first or once every
        open rule there has closed (its successors all marked).

    >>> sorted(marked_states({"s": 1, "t": 0}, {("s", "a"): 1}, {"t": [("s", "a")]}))
    ['s', 't']
    """
    queue = [s for s, k in open_.items() if k == 0]
    marked = set(queue)
    while queue:  # a state is queued once: its count reaches 0 once
        for r in leads_to.get(queue.pop(), ()):
            pending[r] -= 1
            if pending[r] == 0:  # r is closed
                open_[r[0]] -= 1
                if open_[r[0]] == 0:
                    marked.add(r[0])
                    queue.append(r[0])
    return marked


def _successors(transitions: Mapping[Any, Collection[Hashable]]) -> dict[Rule, set]:
    """``transitions`` checked (PRJ-1, RULE-1..RULE-3), as ``{rule: set of states}`` without numpy scalars."""
    if not isinstance(transitions, Mapping):
        raise SpecError("PRJ-1", "transitions must map rules to collections of states", transitions)
    T: dict[Rule, set] = {}
    for r, successors in transitions.items():
        rule = check_rule(r)
        if isinstance(successors, (str, bytes)) or not isinstance(successors, Collection):
            raise SpecError(
                "PRJ-1", "the successors of a rule must be a collection of states (not an iterator)", (r, successors)
            )
        for s2 in successors:
            check_hashable(s2, "RULE-2", "a state")
        T[rule] = {plain(s2) for s2 in successors}
    return T


def prj_fig2(
    transitions: Mapping[Any, Collection[Hashable]],
    penalized: Iterable[Rule],
    irrational: Iterable[Rule] = frozenset(),
    rewarded: Iterable[Rule] = frozenset(),
) -> Judgment:
    """PRJ with the literal Fig. 2 state mark (PRJ-7, PRJ-6's ``"fig2"``).

    The known rules are the keys of ``transitions`` together with
    ``penalized``, ``irrational`` and ``rewarded`` (PRJ-3, PRJ-7).  The
    result is the least fixpoint of

    * a state with at least one known rule is marked iff every rule known
      there is irrational or *closed*: not in ``rewarded``, and every state
      of ``T[r]`` marked (a rule that leads to no recorded state and was
      never rewarded is closed: its consequence was a penalty);
    * a rule is a penalty rule if it is in ``penalized`` or some state of
      ``T[r]`` is marked (PEN-1, existential as under ``"s2.1"``).

    Unlike :func:`xol.prj` the state mark reads no penalty rule: a
    penalised rule that has also led to an unmarked state keeps its state
    unmarked.  Computed with a worklist over per-state counters of *open*
    rules and per-rule counters of unmarked successors, in the manner of
    Kahn's algorithm: time linear in rules plus transitions.

    Parameters
    ----------
    transitions, penalized, irrational
        As :func:`xol.prj` takes them (PRJ-1).
    rewarded : collection of rules, optional
        The rules seen to end an episode in a reward: a reward is a
        successor that is not marked.

    Returns
    -------
    Judgment
        ``rules`` are the penalty rules and ``states`` the marked (penalty)
        states.

    Raises
    ------
    SpecError
        PRJ-1 for malformed input; RULE-1..RULE-3 for a malformed rule or
        state.

    Examples
    --------
    ``xa`` leads to ``s``; ``sa`` has led to the trap ``t`` and to ``u``,
    whose rule ``ua`` was rewarded.  §2.1 marks ``s`` (its only rule can
    reach ``t``) and then ``x``; Fig. 2 marks only ``t``, since ``sa`` can
    also transit to the unmarked ``u``.  ``sa`` is a penalty rule under
    both:

    >>> from xol import prj
    >>> T = {("x", "a"): {"s"}, ("s", "a"): {"t", "u"}, ("t", "a"): set(), ("u", "a"): set()}
    >>> j = prj(T, penalized={("t", "a")})
    >>> sorted(j.rules), sorted(j.states)
    ([('s', 'a'), ('t', 'a'), ('x', 'a')], ['s', 't', 'x'])
    >>> j = prj_fig2(T, penalized={("t", "a")}, rewarded={("u", "a")})
    >>> sorted(j.rules), sorted(j.states)
    ([('s', 'a'), ('t', 'a')], ['t'])
    """
    T = _successors(transitions)
    base = _rule_set(penalized, "PRJ-1")
    irr = _rule_set(irrational, "PRJ-1")
    won = _rule_set(rewarded, "PRJ-7")
    # open_[s]: rules known at s that are neither irrational nor closed yet;
    # pending[r]: the states of T[r] not marked yet, for the rules that can close;
    # leads_to[s2]: those rules with s2 in T[r].
    open_: dict[Hashable, int] = {}
    pending: dict[Rule, int] = {}
    leads_to: dict[Hashable, list[Rule]] = defaultdict(list)
    for r in base.union(T, irr, won):  # the known rules (PRJ-3, PRJ-7)
        s = r[0]
        open_.setdefault(s, 0)
        if r in irr:
            continue
        succ = T.get(r, ())
        if r in won:  # a reward is an unmarked successor: never closed
            open_[s] += 1
        elif succ:
            open_[s] += 1
            pending[r] = len(succ)
            for s2 in succ:
                leads_to[s2].append(r)
    marked = marked_states(open_, pending, leads_to)
    rules = base.union(r for r, succ in T.items() if not marked.isdisjoint(succ))
    return Judgment(rules=frozenset(rules), states=frozenset(marked))


def prj_fig2_spec(
    transitions: Mapping[Any, Collection[Hashable]],
    penalized: Iterable[Rule],
    irrational: Iterable[Rule] = frozenset(),
    rewarded: Iterable[Rule] = frozenset(),
) -> Judgment:
    """Spec form of :func:`prj_fig2`: apply PRJ-7's state mark until nothing changes, then PEN-1.

    The mark is monotone in the marked states, so iterating it from no
    marks reaches its least fixpoint (Knaster-Tarski).  Quadratic or worse.
    """
    T = {r: frozenset(succ) for r, succ in check_transitions(transitions).items()}
    base = _rule_set(penalized, "PRJ-1")
    irr = _rule_set(irrational, "PRJ-1")
    won = _rule_set(rewarded, "PRJ-7")
    known = set(T) | base | irr | won
    at: dict[Hashable, list[Rule]] = defaultdict(list)
    for r in known:
        at[r[0]].append(r)
    states: frozenset = frozenset()
    while True:
        new = frozenset(
            s for s, rs in at.items() if all(r in irr or (r not in won and T.get(r, frozenset()) <= states) for r in rs)
        )
        if new == states:
            break
        states = new
    rules = base | {r for r in known if T.get(r, frozenset()) & states}  # PEN-1
    return Judgment(rules=frozenset(rules), states=states)


# --- PRJ[episode] under the Fig. 2 mark (PRJE-7) ------------------------------------


def prj_episode_fig2(
    episode: Sequence[Rule],
    known_rules: Iterable[Rule],
    penalty_rules: Iterable[Rule] = frozenset(),
    irrational: Iterable[Rule] = frozenset(),
) -> frozenset:
    """PRJ[episode] with the literal Fig. 2 state mark (PRJE-7, PRJ-6's ``"fig2"``).

    The rules judged are as in :func:`xol.prj_episode` (PRJE-1, PRJE-2,
    PRJE-4): the last rule, and each rule of the episode that, somewhere in
    the episode, is followed by a marked state.  The mark is Fig. 2's, on
    the episode's own transitions: a state of the episode is marked iff
    every rule known there (``known_rules``, ``penalty_rules``,
    ``irrational`` and the episode's own) is

    * irrational, or in ``penalty_rules`` (its status from the agent's
      tables, PRJE-3), or
    * a rule of the episode whose every successor in the episode is marked
      (the last rule's penalty counts as a marked successor).

    Any other known rule may lead somewhere unmarked, and keeps its state
    unmarked.

    Parameters
    ----------
    episode, known_rules, penalty_rules, irrational
        As :func:`xol.prj_episode` takes them.

    Returns
    -------
    frozenset of rules
        Rules of the episode judged penalty rules in this run (PRJE-4).

    Notes
    -----
    A worklist over per-state counters of open rules and per-rule counters
    of unmarked successors (Kahn's algorithm): time and memory linear in
    the episode plus the known rules.

    Examples
    --------
    The episode ``sa·ua·sa·ta`` ends in a penalty: ``sa`` has led to ``u``
    and to ``t``.  §2.1 judges every rule: ``t`` knows only ``ta``, so
    ``sa`` is judged, then ``s``, ``ua`` and ``u`` follow.  Under Fig. 2 only
    ``t`` is marked (``ta`` leads nowhere else): ``sa`` can still transit to
    the unmarked ``u``, so ``s`` stays unmarked and ``ua`` is not judged:

    >>> ep = [("s", "a"), ("u", "a"), ("s", "a"), ("t", "a")]
    >>> sorted(prj_episode(ep, known_rules=ep))
    [('s', 'a'), ('t', 'a'), ('u', 'a')]
    >>> sorted(prj_episode_fig2(ep, known_rules=ep))
    [('s', 'a'), ('t', 'a')]
    """
    rules, known, prior, irr = episode_inputs(episode, known_rules, penalty_rules, irrational)
    n = len(rules)
    # pending[r]: for the rules of the episode neither irrational nor penalty
    # rules now, the distinct successors in the episode not marked yet;
    # leads_to[s2]: those rules that have s2 as a successor.
    pending: dict[Rule, int] = {}
    leads_to: dict[Hashable, list[Rule]] = defaultdict(list)
    for r, s2 in {(rules[i], rules[i + 1][0]) for i in range(n - 1)}:
        if r not in irr and r not in prior:
            pending[r] = pending.get(r, 0) + 1
            leads_to[s2].append(r)
    # open_[s]: rules known at an episode state s that are neither irrational,
    # nor a penalty rule now, nor closed yet.
    open_ = dict.fromkeys((s for s, _ in rules), 0)
    counted: set[Rule] = set()
    for r in chain(rules, known, prior, irr):
        s = r[0]
        if s in open_ and r not in counted:
            counted.add(r)
            if r not in irr and r not in prior and (r in pending or r != rules[-1]):
                open_[s] += 1  # the last rule, if it has no successor but its penalty, is closed
    marked = marked_states(open_, pending, leads_to)
    return frozenset({rules[-1]} | {rules[i] for i in range(n - 1) if rules[i + 1][0] in marked})


def prj_episode_fig2_spec(
    episode: Sequence[Rule],
    known_rules: Iterable[Rule],
    penalty_rules: Iterable[Rule] = frozenset(),
    irrational: Iterable[Rule] = frozenset(),
) -> frozenset:
    """Spec form of :func:`prj_episode_fig2`: iterate PRJE-7's mark to a fixpoint, then PRJE-1, PRJE-2."""
    rules, known, prior, irr = episode_inputs(episode, known_rules, penalty_rules, irrational)
    own = set(rules)
    known = known | prior | irr | own
    n = len(rules)
    succ: dict[Rule, set] = defaultdict(set)
    for i in range(n - 1):
        succ[rules[i]].add(rules[i + 1][0])
    states = {s for s, _ in rules}
    at: dict[Hashable, list[Rule]] = defaultdict(list)
    for r in known:
        if r[0] in states:
            at[r[0]].append(r)
    marked: frozenset = frozenset()
    while True:
        new = frozenset(
            s for s, rs in at.items() if all(r in irr or r in prior or (r in own and succ[r] <= marked) for r in rs)
        )
        if new == marked:
            break
        marked = new
    return frozenset({rules[-1]} | {rules[i] for i in range(n - 1) if rules[i + 1][0] in marked})
