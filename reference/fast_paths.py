"""The per-decision fast paths of the O(MN) learners, over ``(row, ai)`` rules.

Improved PARP and PAPS keep their learned state in ``(rows, M)`` numpy
tables (``Agent.TABLES``).  Reading or writing one cell of a numpy array
from Python costs a numpy scalar round trip (about 150 ns); a flat
``memoryview`` of the same buffer reads and writes plain Python numbers in
a third of that.  This module holds what the two learners share on their
hot path, each function the fast twin of a core function that works on
``(observation, action)`` rules with its argument checks:

* :func:`flat`: a flat, writable view of a table's buffer.
* :func:`walk_of`: the sampling walk of a distribution, precomputed.
* :func:`rational_positions`: the detour-free path of a trace of
  ``(row, ai)`` rules (:func:`xol.detour_free_path`).
* :func:`prj_episode_rows`: PRJ[episode] on a trace of ``(row, ai)`` rules
  (:func:`xol.prj_episode`; under Fig. 2 as written too, told that every
  rule not rational counts as irrational, :func:`xol.marks.prj_episode_literal`),
  and :func:`prj_episode_rows_fig2` under Fig. 2's second clause alone
  (:func:`xol.marks.prj_episode_closed`).
* :class:`FastTables`: what a learner keeps beside its tables for the hot
  path (flat views, a flag per row, each row's sampling walk until the row
  changes) and the PS[+] and classification updates over the views.
* :func:`spec_paths`: agents built inside it use their spec forms
  throughout (``act_spec``, ``policy_spec``, ``_learn_spec``), for tests
  that compare whole runs.

The property tests (``tests/property/test_fast_paths.py``) hold each equal
to its twin, bit for bit.  Spec: ``spec/learners.md`` L-8.

Glossary: ``row`` a table row (one observation), ``ai`` an action index,
``M`` the number of actions, ``trace`` the episode as ``(row, ai)`` rules.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any, ClassVar

import numpy as np

from .marks import marked_states
from .profit_sharing import ps_credits
from .state_index import StateIndex
from .tables import IRRATIONAL, RATIONAL, UNCLASSIFIED

__all__ = [
    "flat",
    "walk_of",
    "rational_positions",
    "prj_episode_rows",
    "prj_episode_rows_fig2",
    "spec_paths",
    "is_plain",
    "FastTables",
    "COUNT_LIMIT",
]

#: Counts (``N``, ``Np``) are held as int32: every count stays below this (IPARP-8).
COUNT_LIMIT = 2**31 - 1

_FORMATS = {
    np.dtype(np.float64): "d",
    np.dtype(np.int32): "i",
    np.dtype(np.int8): "b",
    np.dtype(np.bool_): "?",
    np.dtype(np.int64): "q",
}


def flat(table: np.ndarray) -> memoryview[Any]:
    """A flat view of a C-contiguous table: cell ``(row, ai)`` is item ``row * M + ai``.

    Writes through the view change the table; an int32 view refuses a value
    outside its range with ``ValueError`` instead of wrapping around.
    """
    if not table.flags.c_contiguous:
        raise ValueError("a table must be C-contiguous")
    # numpy's stubs do not declare ndarray a Buffer, and cast()'s overloads take literal formats only.
    return memoryview(table).cast("B").cast(_FORMATS[table.dtype])  # type: ignore[arg-type, call-overload]


def walk_of(probs: Sequence[float]) -> tuple[tuple[float, int], ...]:
    """The steps of :func:`xol.sample`'s walk: ``(cumulative, ai)`` for each positive probability.

    ``u`` selects the first step with ``u < cumulative``, or the last step
    if rounding leaves ``u`` past the end, exactly as :meth:`xol.Agent.act`
    walks the distribution: the cumulative sums are the same float additions
    in the same order.

    >>> walk_of([0.0, 0.25, 0.75])
    ((0.25, 1), (1.0, 2))
    """
    steps = []
    cumulative = 0.0
    for ai, p in enumerate(probs):
        if p > 0.0:
            cumulative += p
            steps.append((cumulative, ai))
    return tuple(steps)


def rational_positions(trace: Sequence[tuple[int, int]]) -> list[int]:
    """The detour-free path of a trace of ``(row, ai)`` rules (DET-1..DET-3, as :func:`xol.detour_free_path`).

    Rows stand for observations one to one, so the positions are those of
    the episode's path.

    >>> rational_positions([(0, 1), (0, 0), (1, 0), (2, 0), (1, 1)])  # Fig. 1: xb xa ya za yb
    [1, 4]
    """
    last = {r: i for i, (r, _) in enumerate(trace)}
    end = len(trace) - 1
    p = last[trace[0][0]]
    path = [p]
    while p != end:
        p = last[trace[p + 1][0]]
        path.append(p)
    return path


def prj_episode_rows(
    trace: Sequence[tuple[int, int]],
    live: dict[int, int],
    prior: set[tuple[int, int]],
    irrational: set[tuple[int, int]],
) -> set[tuple[int, int]]:
    """PRJ[episode] on a penalty-ended trace of ``(row, ai)`` rules (PRJE-1..PRJE-4).

    The same fixpoint as :func:`xol.prj_episode`, told what it needs about
    the episode's states by the learner's tables.

    Parameters
    ----------
    trace : sequence of (row, ai)
        The episode; not empty.
    live : dict
        For each row of the episode, the number of rules known there (the
        episode's own included) that are neither irrational nor in
        ``prior``.
    prior : set of (row, ai)
        The episode's rules that are penalty rules now (only the episode's
        own are needed: the others are counted out of ``live``).
    irrational : set of (row, ai)
        The episode's rules that are irrational.

    Returns
    -------
    set of (row, ai)
        The episode's rules judged penalty rules: the last one, and every
        rule whose following state, somewhere in the episode, turns out a
        penalty state.
    """
    live = dict(live)
    last = trace[-1]
    if last not in prior and last not in irrational:
        live[last[0]] -= 1
    marked = {s for s, n in live.items() if n == 0}  # the penalty states so far
    judged = {last}
    latest = {s: i for i, (s, _) in enumerate(trace)}
    # Passes from the end: rule i is judged once the state after it is marked.
    # A state marked at position i is seen by the positions before i in the
    # same pass; another pass is needed only if it also follows a later one.
    again = True
    while again:
        again = False
        for i in range(len(trace) - 2, -1, -1):
            r = trace[i]
            if trace[i + 1][0] in marked and r not in judged:
                judged.add(r)
                if r not in prior and r not in irrational:
                    live[r[0]] -= 1
                    if live[r[0]] == 0:
                        marked.add(r[0])
                        again = again or latest[r[0]] > i + 1
    return judged


def prj_episode_rows_fig2(
    trace: Sequence[tuple[int, int]],
    live: dict[int, int],
    prior: set[tuple[int, int]],
    irrational: set[tuple[int, int]],
) -> set[tuple[int, int]]:
    """PRJ[episode] under Fig. 2's second clause alone, ``"fig2-closed"``, on a trace of ``(row, ai)`` rules (PRJE-7).

    The same fixpoint as :func:`xol.marks.prj_episode_closed`, from the same
    inputs as :func:`prj_episode_rows`: ``live`` counts, for each row of
    the episode, the rules known there that are neither irrational nor in
    ``prior``.  Such a rule is *open*: a rule of the episode closes when
    every one of its successors in the episode is marked (the last rule's
    penalty counts as marked), any other rule never does.  A row is marked
    when its open rules are all closed.  Worklist over per-row counters of
    open rules and per-rule counters of unmarked successors
    (:func:`xol.marks.marked_states`).

    Returns
    -------
    set of (row, ai)
        The episode's rules judged penalty rules: the last one, and every
        rule whose following row, somewhere in the episode, is marked.
    """
    open_ = dict(live)
    pending: dict[tuple[int, int], int] = {}
    leads_to: dict[int, list[tuple[int, int]]] = {}
    for r, s2 in {(trace[i], trace[i + 1][0]) for i in range(len(trace) - 1)}:
        if r not in prior and r not in irrational:
            pending[r] = pending.get(r, 0) + 1
            leads_to.setdefault(s2, []).append(r)
    last = trace[-1]
    if last not in pending and last not in prior and last not in irrational:
        open_[last[0]] -= 1  # no successor in the episode but its penalty: closed
    marked = marked_states(open_, pending, leads_to)
    judged = {last}
    for i in range(len(trace) - 1):
        if trace[i + 1][0] in marked:
            judged.add(trace[i])
    return judged


_SPEC_PATHS = [False]


@contextmanager
def spec_paths() -> Iterator[None]:
    """Within this block, new agents use their spec forms only (Improved PARP, PAPS, Q-learning, random).

    An agent reads the setting when it is built and keeps it.  The fast and
    the spec paths give the same actions, tables and generator states, bit
    for bit (the property tests and ``tests/reproduce`` compare them).
    """
    previous = _SPEC_PATHS[0]
    _SPEC_PATHS[0] = True
    try:
        yield
    finally:
        _SPEC_PATHS[0] = previous


def is_plain(agent: Any, owner: type, hooks: tuple[str, ...]) -> bool:
    """Whether ``agent`` must take :meth:`xol.Agent.act` instead of ``owner``'s fast ``act``.

    True inside :func:`spec_paths`, or when the agent's class overrides one
    of ``owner``'s ``hooks``, the methods that the fast ``act`` writes out
    (a subclass's own ``_distribution`` or ``_record`` must be used).
    """
    return _SPEC_PATHS[0] or any(getattr(type(agent), h) is not getattr(owner, h) for h in hooks)


class FastTables:
    """Mixin of an :class:`xol.Agent` with ``TABLES``: the derived data of its fast path.

    Beside the tables it keeps, rebuilt whenever a table is replaced
    (assigned as an attribute, or grown) and after :meth:`tables_changed`:

    * a flat view of each table (``VIEWS`` names the attributes);
    * per-row summaries of the tables that the learner's ``_derive``
      makes and its updates keep current (for Improved PARP: whether a row
      has some ``Np > 0``, and its rational actions);
    * ``_walks``, each row's sampling walk (:func:`walk_of`), or None
      until the row is next sampled; the learner sets a row's entry to
      None whenever it changes the row.

    None of it is learned state: ``memory()`` counts the tables only.  A
    subclass that overrides one of ``FAST_HOOKS`` (or an agent built inside
    :func:`spec_paths`) is *plain*: its ``act`` is :meth:`xol.Agent.act`
    on its own hooks, and it never reads the flags or walks.
    """

    #: Methods of the learner that its fast path stands in for.
    FAST_HOOKS: ClassVar[tuple[str, ...]] = ()
    #: ``{table name: view attribute}``.
    VIEWS: ClassVar[dict[str, str]] = {}
    _views: Any = None
    # Set by the xol.Agent this mixes into (or by the learner's _rebuild / _derive).
    #: The learner's tables (see :attr:`xol.Agent.TABLES`).
    TABLES: ClassVar[dict[str, tuple[Any, Any]]]
    #: ``M``, the number of actions.
    n_actions: int
    #: PS's geometric ratio of the credits (PS-3).
    ratio: float
    #: The observation index: observation -> table row (AG-8).
    index: StateIndex
    _capacity: int
    _uniform: dict
    _wv: memoryview[float]
    _cv: memoryview
    _declared = 0  # the size of a declared count space (rows are the observations), once rebuilt

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        owner = next(k for k in type(self).__mro__ if "FAST_HOOKS" in k.__dict__)
        self._spec_paths = _SPEC_PATHS[0]
        self._plain = is_plain(self, owner, owner.__dict__["FAST_HOOKS"])
        self._credit_lists: dict[float, list[float]] = {}
        super().__init__(*args, **kwargs)

    def __setattr__(self, name: str, value: Any) -> None:
        object.__setattr__(self, name, value)
        if name in self.TABLES:  # the instance's: a learner may set its own (Improved PARP with kinds)
            object.__setattr__(self, "_views", None)

    #: The learner's own derived attributes, made by its ``_derive``.
    DERIVED: ClassVar[tuple[str, ...]] = ()
    _OWN_DERIVED = ("_walks", "_subsets", "_even_walks", "_declared", "_uniform_walk", "_single_walks")

    def __getstate__(self) -> dict:
        # Pickle the learned state only: the derived data is rebuilt on first use.
        state = dict(self.__dict__)
        for name in (*self.VIEWS.values(), *self._OWN_DERIVED, *self.DERIVED):
            state.pop(name, None)
        state["_views"] = None
        return state

    def tables_changed(self) -> None:
        """Say that a table was written in place: the views, flags and walks are rebuilt on next use."""
        object.__setattr__(self, "_views", None)

    def _rebuild(self) -> None:
        for table, view in self.VIEWS.items():
            setattr(self, view, flat(getattr(self, table)))
        self._subsets: dict[tuple, tuple] = {}
        self._even_walks: dict[tuple, tuple] = {}
        self._derive()
        self._walks: list = [None] * self._capacity
        self._declared = self.index._identity
        self._uniform_walk = walk_of(list(self._uniform.values()))
        self._single_walks = [((1.0, ai),) for ai in range(self.n_actions)]
        self._views = True

    def _derive(self) -> None:
        """Rebuild the learner's per-row data from its tables."""
        raise NotImplementedError

    def _subsets_of(self, mask: np.ndarray) -> list[tuple]:
        """For each line of a boolean ``(rows, M)`` mask, the shared tuple of its true columns."""
        if mask.shape[1] > 62:  # too wide for one int64 of bits: row by row
            return [self._subset(tuple(np.flatnonzero(line).tolist())) for line in mask]
        bits = mask.astype(np.int64) @ (np.int64(1) << np.arange(mask.shape[1], dtype=np.int64))
        values, inverse = np.unique(bits, return_inverse=True)
        shared = [self._subset(tuple(i for i in range(mask.shape[1]) if (v >> i) & 1)) for v in values.tolist()]
        return [shared[k] for k in inverse.tolist()]

    def _even(self, actions: tuple) -> tuple:
        """The walk of probability ``1 / len(actions)`` on each of ``actions`` (a shared tuple), made once."""
        walk = self._even_walks.get(actions)
        if walk is None:
            p = 1.0 / len(actions)
            probs = [0.0] * self.n_actions
            for i in actions:
                probs[i] = p
            walk = self._even_walks[actions] = walk_of(probs)
        return walk

    def _roulette(self, row: int, actions: tuple) -> tuple:
        """The walk of roulette over the PS[+] weights of ``actions`` at ``row`` (SEL-3: ``w / fsum``; all 0: even)."""
        b, wv = row * self.n_actions, self._wv
        w = [wv[b + i] for i in actions]
        total = math.fsum(w)
        if total == 0.0:
            return self._even(actions)
        steps, cumulative = [], 0.0
        for i, x in zip(actions, w):
            p = x / total
            if p > 0.0:
                cumulative += p
                steps.append((cumulative, i))
        return tuple(steps)

    def _subset(self, actions: tuple) -> tuple:
        """``actions`` (sorted action indices), one shared tuple per distinct set."""
        return self._subsets.setdefault(actions, actions)

    def _with(self, actions: tuple, ai: int) -> tuple:
        """The shared tuple of ``actions`` with ``ai`` added."""
        return self._subset(tuple(sorted({*actions, ai})))

    def _add_credits(self, view: memoryview[float], trace: Sequence[tuple[int, int]], magnitude: float) -> None:
        """PS reinforcement through a flat view (PS-5, as :func:`xol.credit.add_credits`).

        The credits of an episode of length ``W`` are the last ``W`` of the
        longest list made so far: ``ps_credits(L)[L - W + i]`` is
        ``ps_credits(W)[i]``, the same float (``R * ratio ** k``).
        """
        credits = self._credit_lists.get(magnitude)
        if credits is None or len(credits) < len(trace):
            credits = self._credit_lists[magnitude] = ps_credits(len(trace), magnitude, self.ratio)
        M = self.n_actions
        for j, (row, ai) in enumerate(trace, len(credits) - len(trace)):
            view[row * M + ai] += credits[j]

    def _classify(self, trace: Sequence[tuple[int, int]]) -> list[tuple[int, int]]:
        """Classify a reward-ended episode through the ``cls`` view (RAT-2, RAT-3, as ``classify_reward_episode``).

        The detour-free path is :func:`rational_positions` over the rows;
        a rule met twice is classified twice, to the same class.  Returns the
        rules that turned rational.
        """
        on_path = {trace[p] for p in rational_positions(trace)}
        cv, M = self._cv, self.n_actions
        turned = []
        for rule in trace:
            i = rule[0] * M + rule[1]
            if rule in on_path:
                if cv[i] != RATIONAL:
                    cv[i] = RATIONAL
                    turned.append(rule)
            elif cv[i] == UNCLASSIFIED:
                cv[i] = IRRATIONAL
        return turned
