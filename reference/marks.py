"""PRJ's three state marks: §2.1's (the default), Fig. 2 as written, and Fig. 2's second clause alone.

§2.1 calls a state a penalty state when every rule known there is a penalty
rule or irrational, and a rule a penalty rule when it *can* transit to a
penalty state (PEN-1, PEN-2): :func:`xol.prj` and :func:`xol.prj_episode`,
the mark ``"s2.1"``.  Fig. 2 marks a state where "there is no rational rule
or there is no rule that can transit to non-marked state".  Two readings of
it are held here (interpretation I-3):

* ``"fig2-literal"``, Fig. 2 as written: a state is marked when no rule
  known there is a rational rule that is not marked.  Unclassified and
  irrational rules keep no state safe.  With the existential rule mark
  (PEN-1) the second clause is implied by the first at the fixpoint, so this
  is the whole of Fig. 2 (PRJ-8, PRJE-8).  It is PRJ with every rule that is
  not rational counted as irrational: :func:`prj_literal`,
  :func:`prj_episode_literal`.
* ``"fig2-closed"``, the second clause alone (named ``"fig2"`` before 0.2;
  that name is still read, with a warning): a state is marked only when every
  rule known there is irrational or *closed*, i.e. cannot transit to an
  unmarked state, a reward counting as one (PRJ-7, PRJE-7):
  :func:`prj_closed`, :func:`prj_episode_closed`.

Spec ``spec/core.md`` clauses PRJ-6 (the marks and their names), PRJ-7,
PRJ-8, PRJE-7 and PRJE-8.

Glossary: ``r`` rule ``(s, a)``; ``T[r]`` the states ``r`` has been seen to
lead to; ``K_s`` the rules known at state ``s``; a rule is *closed* when it
cannot transit to an unmarked state: never rewarded and every state of
``T[r]`` marked (a penalty counts as a marked successor).
"""

from __future__ import annotations

import warnings
from collections import defaultdict
from collections.abc import Collection, Hashable, Iterable, Mapping, Sequence
from itertools import chain
from typing import Any, TypeVar

from .errors import SpecError, check_choice
from .prj import Judgment, _rule_set, check_transitions, prj
from .prj_episode import episode_inputs, prj_episode
from .rules import Rule, check_hashable, check_rule, plain

__all__ = [
    "PRJ_MARKS",
    "LEGACY_MARKS",
    "check_mark",
    "record_name",
    "prj_under",
    "prj_episode_under",
    "marked_states",
    "prj_closed",
    "prj_closed_spec",
    "prj_episode_closed",
    "prj_episode_closed_spec",
    "prj_literal",
    "prj_literal_spec",
    "prj_episode_literal",
    "prj_episode_literal_spec",
]

#: A state type (the counters are dicts, invariant in their keys: ``dict[int, int]`` is welcome).
_S = TypeVar("_S", bound=Hashable)

#: The three state marks of PRJ and PRJ[episode] (PRJ-6): §2.1's (PEN-2, PRJE-3; the default), Fig. 2 as
#: written (PRJ-8, PRJE-8) and Fig. 2's second clause alone (PRJ-7, PRJE-7).
PRJ_MARKS = ("s2.1", "fig2-literal", "fig2-closed")

#: Names read for a mark with a warning (PRJ-6): ``"fig2"`` was the name of ``"fig2-closed"`` before 0.2.
LEGACY_MARKS = {"fig2": "fig2-closed"}

#: How results written before the rename spell a mark in their digests (REP-3a): a renamed mark keeps
#: its old spelling there, so that those results stay readable.
_RECORD_NAMES = {new: old for old, new in LEGACY_MARKS.items()}


def check_mark(mark: Any, *, error: type[SpecError] = SpecError) -> str:
    """Return the mark ``mark`` names, one of :data:`PRJ_MARKS`, else raise ``error`` citing PRJ-6.

    A name of :data:`LEGACY_MARKS` is read as the mark it now names, with a
    :class:`FutureWarning`: ``"fig2"`` is ``"fig2-closed"``, Fig. 2's second
    clause alone, not Fig. 2 as written (``"fig2-literal"``).

    >>> check_mark("fig2-literal")
    'fig2-literal'
    """
    if isinstance(mark, str) and mark in LEGACY_MARKS:
        warnings.warn(
            f"the mark {mark!r} is now called {LEGACY_MARKS[mark]!r} (Fig. 2's second clause alone); "
            "Fig. 2 as written is 'fig2-literal' (PRJ-6)",
            FutureWarning,
            stacklevel=3,
        )
        return LEGACY_MARKS[mark]
    return check_choice(mark, PRJ_MARKS, "PRJ-6", "mark", error=error)


def record_name(mark: str) -> str:
    """How a result's digest spells ``mark``: its name before a rename, else the name itself (REP-3a).

    >>> record_name("fig2-closed"), record_name("fig2-literal")
    ('fig2', 'fig2-literal')
    """
    return _RECORD_NAMES.get(mark, mark)


def prj_under(
    mark: str,
    transitions: Mapping[Any, Collection[Hashable]],
    penalized: Iterable[Rule],
    irrational: Iterable[Rule] = frozenset(),
    *,
    rewarded: Iterable[Rule] = frozenset(),
    rational: Iterable[Rule] = frozenset(),
) -> Judgment:
    """PRJ under the state mark ``mark`` (PRJ-6): :func:`xol.prj`, :func:`prj_literal` or :func:`prj_closed`.

    ``rewarded`` is read under ``"fig2-closed"`` only, ``rational`` under
    ``"fig2-literal"`` only.

    >>> T = {("x", "a"): {"y"}, ("x", "b"): set(), ("y", "a"): set()}
    >>> sorted(prj_under("fig2-literal", T, {("y", "a")}, rational={("x", "b")}).states)
    ['y']
    """
    mark = check_mark(mark)
    if mark == "fig2-literal":
        return prj_literal(transitions, penalized, irrational, rational)
    if mark == "fig2-closed":
        return prj_closed(transitions, penalized, irrational, rewarded)
    return prj(transitions, penalized, irrational)


def prj_episode_under(
    mark: str,
    episode: Sequence[Rule],
    known_rules: Iterable[Rule],
    penalty_rules: Iterable[Rule] = frozenset(),
    irrational: Iterable[Rule] = frozenset(),
    *,
    rational: Iterable[Rule] = frozenset(),
) -> frozenset:
    """PRJ[episode] under the state mark ``mark`` (PRJ-6).

    :func:`xol.prj_episode` for ``"s2.1"``, :func:`prj_episode_literal` for
    ``"fig2-literal"`` (which alone reads ``rational``),
    :func:`prj_episode_closed` for ``"fig2-closed"``.

    Raises
    ------
    SpecError
        PRJ-6 for any other name.

    >>> ep = [("x", "a"), ("y", "a")]
    >>> sorted(prj_episode_under("fig2-literal", ep, known_rules=[*ep, ("y", "b")]))
    [('x', 'a'), ('y', 'a')]
    """
    mark = check_mark(mark)
    if mark == "fig2-literal":
        return prj_episode_literal(episode, known_rules, penalty_rules, irrational, rational)
    if mark == "fig2-closed":
        return prj_episode_closed(episode, known_rules, penalty_rules, irrational)
    return prj_episode(episode, known_rules, penalty_rules, irrational)


# --- PRJ under Fig. 2's second clause alone (PRJ-7) -------------------------------------------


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


def prj_closed(
    transitions: Mapping[Any, Collection[Hashable]],
    penalized: Iterable[Rule],
    irrational: Iterable[Rule] = frozenset(),
    rewarded: Iterable[Rule] = frozenset(),
) -> Judgment:
    """PRJ under Fig. 2's second clause alone, the mark ``"fig2-closed"`` (PRJ-7, PRJ-6).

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
    >>> j = prj_closed(T, penalized={("t", "a")}, rewarded={("u", "a")})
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


def prj_closed_spec(
    transitions: Mapping[Any, Collection[Hashable]],
    penalized: Iterable[Rule],
    irrational: Iterable[Rule] = frozenset(),
    rewarded: Iterable[Rule] = frozenset(),
) -> Judgment:
    """Spec form of :func:`prj_closed`: apply PRJ-7's state mark until nothing changes, then PEN-1.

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


# --- PRJ[episode] under Fig. 2's second clause alone (PRJE-7) ------------------------------------


def prj_episode_closed(
    episode: Sequence[Rule],
    known_rules: Iterable[Rule],
    penalty_rules: Iterable[Rule] = frozenset(),
    irrational: Iterable[Rule] = frozenset(),
) -> frozenset:
    """PRJ[episode] under Fig. 2's second clause alone, the mark ``"fig2-closed"`` (PRJE-7, PRJ-6).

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
    >>> sorted(prj_episode_closed(ep, known_rules=ep))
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


def prj_episode_closed_spec(
    episode: Sequence[Rule],
    known_rules: Iterable[Rule],
    penalty_rules: Iterable[Rule] = frozenset(),
    irrational: Iterable[Rule] = frozenset(),
) -> frozenset:
    """Spec form of :func:`prj_episode_closed`: iterate PRJE-7's mark to a fixpoint, then PRJE-1, PRJE-2."""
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


# --- Fig. 2 as written (PRJ-8, PRJE-8) ---------------------------------------------


def _check_rational(rational: Iterable[Rule], irrational: frozenset, clause: str) -> frozenset:
    """``rational`` read once as a set of rules; a rule cannot be rational and irrational at once (RAT-3)."""
    rat = _rule_set(rational, clause)
    both = rat & irrational
    if both:
        raise SpecError(clause, "a rule cannot be both rational and irrational", sorted(both, key=repr)[0])
    return rat


def prj_literal(
    transitions: Mapping[Any, Collection[Hashable]],
    penalized: Iterable[Rule],
    irrational: Iterable[Rule] = frozenset(),
    rational: Iterable[Rule] = frozenset(),
) -> Judgment:
    """PRJ under Fig. 2 as written, the mark ``"fig2-literal"`` (PRJ-8, PRJ-6).

    The known rules are the keys of ``transitions`` together with
    ``penalized``, ``irrational`` and ``rational`` (PRJ-3, PRJ-8).  The
    result is the least fixpoint of

    * a rule is a penalty rule if it is in ``penalized`` or some state of
      ``T[r]`` is marked (PEN-1, Fig. 2's rule mark);
    * a state with at least one known rule is marked iff no rule known there
      is in ``rational`` and not a penalty rule (Fig. 2: "there is no
      rational rule", read as no unmarked one).  A state with no known rule
      is not marked (PEN-3).

    Fig. 2's second clause ("no rule that can transit to non-marked state")
    adds nothing at the fixpoint: if it holds at a state, every rule there
    that has a successor has a marked one and is a penalty rule (PEN-1), and
    a rational rule has a successor or a reward, which the clause counts as
    unmarked; so every rational rule there is marked and the first clause
    holds too.  This is :func:`xol.prj` with every known rule that is not
    rational counted as irrational, which is how it is computed.

    Parameters
    ----------
    transitions, penalized, irrational
        As :func:`xol.prj` takes them (PRJ-1).
    rational : collection of rules, optional
        The rational rules (RAT-2): those on the detour-free path of some
        reward-ended episode.  Disjoint from ``irrational``.

    Returns
    -------
    Judgment
        ``rules`` are the penalty rules and ``states`` the marked states.

    Raises
    ------
    SpecError
        PRJ-1 for malformed input; PRJ-8 for a rule both rational and
        irrational; RULE-1..RULE-3 for a malformed rule or state.

    Examples
    --------
    ``xa`` leads to ``y`` or ``w``; ``ya`` was penalised; ``wa`` is
    unclassified, ``xb`` rational.  §2.1 marks ``y`` only (``w`` knows a rule
    that is not a penalty rule).  Fig. 2 as written marks ``y`` and ``w``
    (neither has a rational rule); ``x`` keeps its rational ``xb``:

    >>> T = {("x", "a"): {"y", "w"}, ("x", "b"): set(), ("y", "a"): set(), ("w", "a"): set()}
    >>> sorted(prj(T, {("y", "a")}).states)
    ['y']
    >>> j = prj_literal(T, {("y", "a")}, rational={("x", "b")})
    >>> sorted(j.rules), sorted(j.states)
    ([('x', 'a'), ('y', 'a')], ['w', 'y'])
    """
    T = check_transitions(transitions)
    irr = _rule_set(irrational, "PRJ-1")
    rat = _check_rational(rational, irr, "PRJ-8")
    base = _rule_set(penalized, "PRJ-1")
    known = set(map(check_rule, T)) | base | irr | rat
    if rat - set(T):  # a rational rule is known even when it leads to no recorded state (PRJ-3, PRJ-8)
        T = {**T, **{r: () for r in rat if r not in T}}
    return prj(T, base, frozenset(known - rat))


def prj_literal_spec(
    transitions: Mapping[Any, Collection[Hashable]],
    penalized: Iterable[Rule],
    irrational: Iterable[Rule] = frozenset(),
    rational: Iterable[Rule] = frozenset(),
) -> Judgment:
    """Spec form of :func:`prj_literal`: iterate Fig. 2's two marks (PRJ-8) from no marks until nothing changes.

    Both marks are monotone, so the iteration reaches the least fixpoint
    (Knaster-Tarski).  Quadratic or worse.
    """
    T = {r: frozenset(succ) for r, succ in check_transitions(transitions).items()}
    base = _rule_set(penalized, "PRJ-1")
    irr = _rule_set(irrational, "PRJ-1")
    rat = _check_rational(rational, irr, "PRJ-8")
    known = set(T) | base | irr | rat
    at: dict[Hashable, list[Rule]] = defaultdict(list)
    for r in known:
        at[r[0]].append(r)
    rules: frozenset = base
    while True:
        states = frozenset(s for s, rs in at.items() if not any(r in rat and r not in rules for r in rs))
        new = base | {r for r in known if T.get(r, frozenset()) & states}  # PEN-1
        if new == rules:
            return Judgment(rules=frozenset(rules), states=states)
        rules = frozenset(new)


def prj_episode_literal(
    episode: Sequence[Rule],
    known_rules: Iterable[Rule],
    penalty_rules: Iterable[Rule] = frozenset(),
    irrational: Iterable[Rule] = frozenset(),
    rational: Iterable[Rule] = frozenset(),
) -> frozenset:
    """PRJ[episode] under Fig. 2 as written, the mark ``"fig2-literal"`` (PRJE-8, PRJ-6).

    The rules judged are as in :func:`xol.prj_episode` (PRJE-1, PRJE-2,
    PRJE-4): the last rule, and each rule of the episode that, somewhere in
    the episode, is followed by a marked state.  A state of the episode is
    marked iff no rule known there is in ``rational`` and neither in
    ``penalty_rules`` nor judged in this run.  ``known_rules`` therefore
    changes nothing but what is checked: only the rational rules keep a
    state safe.  Computed as :func:`xol.prj_episode` with every known rule
    that is not rational counted as irrational.

    Parameters
    ----------
    episode, known_rules, penalty_rules, irrational
        As :func:`xol.prj_episode` takes them.
    rational : collection of rules, optional
        The rational rules (RAT-2).  Disjoint from ``irrational``.

    Returns
    -------
    frozenset of rules
        Rules of the episode judged penalty rules in this run (PRJE-4).

    Raises
    ------
    SpecError
        PRJE-8 for a rule both rational and irrational; as
        :func:`xol.prj_episode` otherwise.

    Examples
    --------
    The episode ``xa·ya`` ends in a penalty; ``yb`` is known but
    unclassified.  §2.1 keeps ``y`` safe through ``yb``, so only ``ya`` is
    judged; Fig. 2 as written marks ``y`` (no rational rule there) and
    judges ``xa`` too.  Had ``yb`` been rational, ``y`` would stay safe:

    >>> ep = [("x", "a"), ("y", "a")]
    >>> sorted(prj_episode(ep, known_rules=[*ep, ("y", "b")]))
    [('y', 'a')]
    >>> sorted(prj_episode_literal(ep, known_rules=[*ep, ("y", "b")]))
    [('x', 'a'), ('y', 'a')]
    >>> sorted(prj_episode_literal(ep, known_rules=[*ep, ("y", "b")], rational=[("y", "b")]))
    [('y', 'a')]
    """
    rules, known, prior, irr = episode_inputs(episode, known_rules, penalty_rules, irrational)
    rat = _check_rational(rational, irr, "PRJE-8")
    known = known | prior | irr | set(rules) | rat
    return prj_episode(rules, known, prior, frozenset(known - rat))


def prj_episode_literal_spec(
    episode: Sequence[Rule],
    known_rules: Iterable[Rule],
    penalty_rules: Iterable[Rule] = frozenset(),
    irrational: Iterable[Rule] = frozenset(),
    rational: Iterable[Rule] = frozenset(),
) -> frozenset:
    """Spec form of :func:`prj_episode_literal`: iterate PRJE-8's mark to a fixpoint, then PRJE-1, PRJE-2."""
    rules, known, prior, irr = episode_inputs(episode, known_rules, penalty_rules, irrational)
    rat = _check_rational(rational, irr, "PRJE-8")
    known = known | prior | irr | set(rules) | rat
    n = len(rules)
    states = {s for s, _ in rules}
    judged: frozenset = frozenset()
    while True:
        marked = {
            s for s in states if not any(r[0] == s and r in rat and r not in prior and r not in judged for r in known)
        }
        new = frozenset({rules[-1]} | {rules[i] for i in range(n - 1) if rules[i + 1][0] in marked})
        if new == judged:
            return judged
        judged = new
