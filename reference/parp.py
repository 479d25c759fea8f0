"""PARP, the Penalty Avoiding Rational Policy Making algorithm, in full: O(MN^2) memory.

PARP stores every transition it has experienced (each rule with the states
it has led to, and how often) and, after every episode, judges penalty rules
with the full PRJ over all of them.  It selects among the rational rules
that are not penalty rules by PS[+] roulette (or uniformly, RPM mode); where
there is none it selects the rule of least *penalty level*, an estimate of
its probability of reaching a penalty (or a penalty state) in one step:
by default the lower bound of the Wilson score interval of ``k`` in ``n``
at the configured confidence (``level="wilson-lower"``, PARP-4b), or the
point estimate ``k/n`` (``level="point"``, the earlier default).  Under
either a rule never seen to lead to one, untried rules among them, has level 0 and is tried.
:meth:`PARP.penalty_interval` gives the whole Wilson interval.  Paper §2.2
(Fig. 2); spec ``spec/learners.md`` section *PARP* (PARP-*),
interpretation L-3; core clauses PRJ-*, PEN-*.

The judgment is kept current incrementally (PARP-6), in the manner of
:func:`xol.prj`'s worklist.  A new transition, a new penalised rule or a
rule turning irrational can only add marks, so they are propagated from the
current marks.  A change that could remove a mark (a rule newly known, or an
irrational rule turning rational, at a penalty state) revisits only the
states upstream of it: the penalty states from which a path of penalty
states leads to the change (reverse reachability through ``leads_to``).
That region is unmarked, with the rules whose marks came only from it, and
its least fixpoint is found again with every mark outside it held fixed.
Either way the result equals ``prj(transitions, penalized, irrational)``
after every episode (PARP-2; checked by the property tests against a full
recomputation).

Fig. 2 as written, ``mark="fig2-literal"`` (:func:`xol.marks.prj_literal`,
PRJ-8: a state is marked when no rational rule there is unmarked), is
``prj`` with every rule that is not rational counted as irrational, and is
kept current the same way.  Only a rational rule keeps a state safe, so a
state first known in an episode is marked unless a rule there turned
rational in it, and the one change that could remove a mark is a rule
turning rational (from unclassified or irrational) at a penalty state
(classes never turn back, RAT-2): the region upstream of those states is
judged again, on the side, and only the marks it loses are removed.  After
every episode the two sets are copied afresh, so that they are allocated
as the full run's would be and :meth:`~xol.Agent.memory` reports the same
bytes.  Fig. 2's second clause alone, ``mark="fig2-closed"``
(:func:`xol.marks.prj_closed`, PRJ-7: a state is marked only when no rule
known there can transit to an unmarked state, a reward counting as one),
is judged over everything stored after every episode, in time linear in
the store, not incrementally.

Glossary: ``T[r]`` the successor counts of rule ``r``; ``live[s]`` the rules
known at ``s`` that are neither irrational nor penalty rules; ``k/n`` the
rule's one-step penalty count over its recorded consequences.  ``live``
has that meaning under every mark (its keys are the known states); the
literal mark reads the ``cls`` table for the rational rules instead.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Callable, Hashable, Iterable
from dataclasses import dataclass, field
from itertools import chain
from statistics import NormalDist

import numpy as np

from .agent import Agent, CreditConfig, Outcome
from .credit import add_credits, classify_reward_episode
from .errors import ConfigError, check_choice, check_unit
from .fast_paths import is_plain, walk_of
from .known import check_known, every_action
from .marks import check_mark, prj_closed, prj_literal
from .prj import prj
from .selection import penalty_avoiding_policy
from .tables import IRRATIONAL, RATIONAL

__all__ = ["LEVEL_READINGS", "PARP", "PARPConfig", "point_level", "wilson_lower", "wilson_upper"]

#: The readings of PARP's penalty level (PARP-4a): the point estimate ``k/n`` (PARP-4)
#: and the lower bound of its Wilson score interval (PARP-4b, the default; L-3).  Untried rules are at 0 under both.
LEVEL_READINGS = ("point", "wilson-lower")


def point_level(k: int, n: int) -> float:
    """PARP's penalty level: the estimate ``k / n``, and 0.0 for ``n = 0`` (PARP-4, L-3).

    >>> point_level(1, 4), point_level(0, 0)
    (0.25, 0.0)
    """
    return k / n if n else 0.0


def wilson_lower(k: int, n: int, z: float) -> float:
    """Lower bound of the Wilson score interval for ``k`` successes in ``n`` trials (PARP-7, PARP-4b).

    ``(p + z²/2n - z·sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n)`` with ``p = k/n``,
    computed as the equal ``p² / (p + z²/2n + z·sqrt(p(1-p)/n + z²/4n²))``
    (multiply by the conjugate), which has no cancellation: it is exactly 0
    when ``k = 0`` and positive when ``k > 0``.  0.0 when ``n = 0`` (nothing
    is known, the interval is [0, 1]).

    >>> round(wilson_lower(1, 10, 1.959963984540054), 4), wilson_lower(0, 10, 1.96), wilson_lower(0, 0, 1.96)
    (0.0179, 0.0, 0.0)
    """
    if k == 0:
        return 0.0
    p = k / n
    z2 = z * z
    return p * p / (p + z2 / (2 * n) + z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)))


def wilson_upper(k: int, n: int, z: float) -> float:
    """Upper bound of the Wilson score interval; 1.0 when ``n = 0`` (PARP-7).

    ``(p + z²/2n + z·sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n)`` with ``p = k/n``.

    >>> round(wilson_upper(0, 10, 1.959963984540054), 4), wilson_upper(0, 0, 1.96)
    (0.2775, 1.0)
    """
    if n == 0:
        return 1.0
    p = k / n
    z2 = z * z
    centre = p + z2 / (2 * n)
    spread = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return min(1.0, (centre + spread) / (1 + z2 / n))


@dataclass(frozen=True)
class PARPConfig(CreditConfig):
    """Configuration of :class:`PARP` (PARP-1).

    Attributes
    ----------
    reward, ratio, competing
        PS[+]'s, as :class:`~xol.agent.CreditConfig`.
    confidence : float
        Confidence of the Wilson interval of :meth:`PARP.penalty_interval`
        (and of the level under ``level="wilson-lower"``), in (0, 1).
        Default 0.95.
    selection : {"ps", "rpm"}
        Among the candidates: PS[+] roulette (default) or uniform.
    mark : {"s2.1", "fig2-literal", "fig2-closed"}
        The state mark of PRJ (PRJ-6): ``"s2.1"`` (default, PEN-2), kept
        current incrementally (PARP-6); Fig. 2 as written,
        ``"fig2-literal"`` (PRJ-8, :func:`xol.marks.prj_literal`); or
        Fig. 2's second clause alone, ``"fig2-closed"`` (PRJ-7,
        :func:`xol.marks.prj_closed`; ``"fig2"`` before 0.2).  The literal
        mark is kept current incrementally too; ``"fig2-closed"`` is judged
        over everything stored after every episode (linear in the store,
        not incremental).  Interpretation I-3.
    known : {"actions", "selected"}
        The rules PRJ counts as known (KNOW-1, KNOW-3): every action at
        each state of an ended episode (default; one never selected is
        stored with no transition), or the rules of ended episodes only,
        the earlier reading (interpretation L-9).
    level : {"point", "wilson-lower"}
        The reading of the penalty level compared where a state has no
        candidate (PARP-4a): the lower bound of the Wilson score interval of ``k`` in
        ``n`` at ``confidence`` (default, PARP-4b, :func:`wilson_lower`), or
        the point estimate ``k/n`` (PARP-4); an untried rule is at 0 under
        both.  Interpretation L-3: on the paper's task under Fig. 2 as
        written the point estimate leaves PARP stuck on 18 seeds of 20.
    """

    confidence: float = 0.95
    selection: str = "ps"
    #: The state mark of PRJ (PRJ-6); left out of digests at its default (REP-3a).
    mark: str = field(default="s2.1", metadata={"neutral": True})
    #: The rules known at a state (KNOW-1, KNOW-3); in digests, as it changed the default behaviour (L-9).
    known: str = "actions"
    #: The reading of the penalty level (PARP-4a).  In every digest: its default changed from "point" (then
    #: neutral) to "wilson-lower" on the paper's task's evidence (L-3); the reproduction's jobs of other
    #: methods keep their digests through REP-3b's legacy table.
    level: str = "wilson-lower"

    def __post_init__(self) -> None:
        super().__post_init__()
        c = check_unit(self.confidence, "PARP-7", "confidence", open_low=True)
        if c >= 1.0:
            raise ConfigError("PARP-7", "confidence must lie in (0, 1)", self.confidence)
        if not isinstance(self.selection, str) or self.selection not in ("ps", "rpm"):
            raise ConfigError("PARP-3", "selection must be 'ps' or 'rpm'", self.selection)
        object.__setattr__(self, "mark", check_mark(self.mark, error=ConfigError))
        check_known(self.known)
        check_choice(self.level, LEVEL_READINGS, "PARP-4a", "level", error=ConfigError)


class PARP(Agent):
    """The full PARP (PARP-1..PARP-6).

    Tables: ``weights`` float64 and ``cls`` int8, ``(rows, M)`` each (O(MN));
    ``transitions`` ``{rule: {successor row: count}}`` and ``leads_to``
    ``{row: [rules]}``, the transition store (O(MN^2)); ``n_consequences``
    and ``n_penalized``, ``(rows, M)`` int64: how many consequences (a
    transition or an outcome) of a rule are recorded, and how many were a
    penalty; ``penalized``, the rules penalised
    directly; and the judgment ``penalty_rules``, ``penalty_states``,
    ``live``.  Rules are ``(row, action index)``.

    Examples
    --------
    ``y`` knows only ``ya``, which is penalised; PRJ then marks ``xa``, which
    led to ``y`` in an earlier, rewarded episode:

    >>> ag = PARP(["a"], seed=0)
    >>> ag.take("x", "a"); ag.take("y", "a"); ag.end_episode("reward")
    >>> ag.take("y", "a"); ag.end_episode("penalty")
    >>> sorted(ag.judgment()[0])
    [('x', 'a'), ('y', 'a')]
    """

    Config = PARPConfig
    name = "PARP"
    TABLES = {
        "weights": (np.float64, 0.0),
        "cls": (np.int8, 0),
        "n_consequences": (np.int64, 0),
        "n_penalized": (np.int64, 0),
    }
    #: Private: judge with :func:`xol.prj` from scratch whenever a mark could
    #: be removed, instead of revisiting the upstream region, and under
    #: ``mark="fig2-literal"`` with :func:`xol.marks.prj_literal` after every
    #: episode (the benchmark's baseline and the property tests' reference).
    #: Same result (PARP-2).
    _full_recompute = False

    config: PARPConfig
    # The tables, made from TABLES by Agent._ensure.
    #: PS[+] weight of each rule, ``(rows, M)`` float64.
    weights: np.ndarray
    #: Each rule's class: 0 unclassified, 1 irrational, 2 rational, ``(rows, M)`` int8 (RAT-4).
    cls: np.ndarray
    #: How many consequences (a transition or an outcome) of each rule are recorded, ``(rows, M)`` int64.
    n_consequences: np.ndarray
    #: How many of each rule's recorded consequences were a penalty, ``(rows, M)`` int64.
    n_penalized: np.ndarray

    #: The methods the fast :meth:`act` stands beside: a subclass that overrides one takes ``Agent.act``.
    FAST_HOOKS = ("_distribution", "_record", "_take", "_row", "_learn")
    #: What the policy reads: assigning one of them empties the kept walks.
    POLICY_INPUTS = frozenset(
        {*TABLES, "transitions", "leads_to", "penalized", "penalty_rules", "penalty_states", "live"}
    )

    def __init__(self, actions, config=None, seed=None, *, observations=None):
        #: Each row's sampling walk (:func:`xol.fast_paths.walk_of` of the policy), kept until the
        #: episode ends: the policy reads tables that only the end of an episode changes (L-8).
        self._policy_walks: dict[int, tuple] = {}
        #: The transition store, ``{rule: {successor row: count}}`` (PARP-1; O(MN^2)).
        self.transitions: dict[tuple[int, int], dict[int, int]] = {}
        #: The store read backwards, ``{row: [rules that led to it]}`` (for judging again upstream, PARP-6).
        self.leads_to: dict[int, list[tuple[int, int]]] = defaultdict(list)
        #: The rules penalised directly: the last rules of penalty-ended episodes (PARP-2's ``penalized``).
        self.penalized: set[tuple[int, int]] = set()
        #: The judgment's penalty rules (PARP-2), kept current after every episode.
        self.penalty_rules: set[tuple[int, int]] = set()
        #: The judgment's penalty states, as rows (PARP-2).
        self.penalty_states: set[int] = set()
        #: ``{row: the rules known there that are neither irrational nor penalty rules}``, a count (PEN-4).
        self.live: dict[int, int] = defaultdict(int)
        self.recomputations = 0  # full PRJ runs (with ``_full_recompute``, or every episode under "fig2-closed")
        self.revisited = 0  # states unmarked and judged again, over all episodes
        super().__init__(actions, config, seed, observations=observations)
        self.z = NormalDist().inv_cdf(0.5 + self.config.confidence / 2)
        self._plain = is_plain(self, PARP, self.FAST_HOOKS)  # inside spec_paths() too

    def __setattr__(self, name: str, value) -> None:
        object.__setattr__(self, name, value)
        if name in self.POLICY_INPUTS:  # a table replaced: the walks kept are stale
            object.__setattr__(self, "_policy_walks", {})

    def __getstate__(self) -> dict:
        return {**self.__dict__, "_policy_walks": {}}  # derived data, remade on use

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update({"_policy_walks": {}, **state})
        if "_plain" not in state:  # pickled before the fast act existed
            self.__dict__["_plain"] = is_plain(self, PARP, self.FAST_HOOKS)

    def tables_changed(self) -> None:
        """Empty the kept walks: call it after writing a table or the judgment in place (L-8)."""
        self._policy_walks = {}

    def act(self, observation: Hashable) -> Hashable:
        """Sample from :meth:`policy` and record the selection, as :meth:`act_spec` does (AG-3, SEL-7).

        The fast form of :meth:`xol.Agent.act`: the row's sampling walk is
        kept from its first draw until the episode ends, since the policy
        reads only tables that :meth:`end_episode` changes, and the same
        ``rng.random()`` is walked over it (L-8).
        """
        if self._plain:
            return Agent.act(self, observation)
        row = self._row(observation)
        walk = self._policy_walks.get(row)
        if walk is None:
            walk = self._policy_walks[row] = walk_of(list(self._distribution(row).values()))
        u = self.rng.random()
        for cumulative, ai in walk:  # noqa: B007 - ai, the step selected, is read after the loop
            if u < cumulative:
                break
        self._trace.append((row, ai))  # _take: PARP records nothing until the episode ends
        return self.actions[ai]

    def _tables(self):
        return [
            *super()._tables(),
            ("transitions", self.transitions),
            ("leads_to", dict(self.leads_to)),
            ("penalized", self.penalized),
            ("penalty_rules", self.penalty_rules),
            ("penalty_states", self.penalty_states),
            ("live", dict(self.live)),
        ]

    # --- introspection -------------------------------------------------------

    def judgment(self) -> tuple[frozenset, frozenset]:
        """The penalty rules (as ``(observation, action)``) and penalty states now (PARP-2)."""
        obs, acts = self.index.observation, self.actions
        return (
            frozenset((obs(r), acts[a]) for r, a in self.penalty_rules),
            frozenset(obs(s) for s in self.penalty_states),
        )

    def irrational_rules(self) -> set[tuple[int, int]]:
        """The ``(row, ai)`` rules classed irrational."""
        rows, ais = np.nonzero(self.cls == IRRATIONAL)
        return set(zip(rows.tolist(), ais.tolist()))

    def rational_rules(self) -> set[tuple[int, int]]:
        """The ``(row, ai)`` rules classed rational (PRJ-8's ``rational``)."""
        rows, ais = np.nonzero(self.cls == RATIONAL)
        return set(zip(rows.tolist(), ais.tolist()))

    def penalty_counts(self, row: int, ai: int) -> tuple[int, int]:
        """``(k, n)`` of a rule: its recorded consequences, and those that were a penalty
        or a transition into a current penalty state (PARP-4)."""
        succ = self.transitions.get((row, ai), {})
        if len(succ) <= len(self.penalty_states):
            into = sum(c for s2, c in succ.items() if s2 in self.penalty_states)
        else:  # the same sum, walked over the smaller side
            into = sum(succ.get(s2, 0) for s2 in self.penalty_states)
        return int(self.n_penalized[row, ai]) + into, int(self.n_consequences[row, ai])

    def penalty_level(self, row: int, ai: int) -> float:
        """The configured estimate of ``P(penalty or penalty state next)`` for a rule, 0 if untried (PARP-4).

        ``k/n`` under ``level="point"``, the Wilson lower bound of ``k`` in
        ``n`` at the configured confidence under ``"wilson-lower"`` (PARP-4a,
        PARP-4b, L-3).  Either is 0 exactly when ``k = 0``.
        """
        k, n = self.penalty_counts(row, ai)
        if self.config.level == "wilson-lower":
            return wilson_lower(k, n, self.z)
        return point_level(k, n)

    def penalty_interval(self, row: int, ai: int) -> tuple[float, float]:
        """The Wilson score interval of that probability at the configured confidence (PARP-7).

        For inspection: the policy compares the levels, not the interval.
        """
        k, n = self.penalty_counts(row, ai)
        return wilson_lower(k, n, self.z), wilson_upper(k, n, self.z)

    # --- the policy (PARP-3, PARP-4) ----------------------------------------------

    def policy_spec(self, observation: Hashable) -> dict:
        """Spec form of the policy: the core :func:`penalty_avoiding_policy` with every level computed.

        :meth:`policy` (through ``_policy_fast``) returns the same dict, bit
        for bit; the property tests check it (PARP-3, PARP-4).
        """
        row = self.index.row(observation, create=False)
        if row is None or row >= self._capacity:
            return dict(self._uniform)
        acts = self.actions
        return penalty_avoiding_policy(
            acts,
            [a for a, c in zip(acts, self.cls[row].tolist()) if c == RATIONAL],
            [a for ai, a in enumerate(acts) if (row, ai) in self.penalty_rules],
            dict(zip(acts, self.weights[row].tolist())),
            {a: self.penalty_level(row, ai) for ai, a in enumerate(acts)},
            mode=self.config.selection,
        )

    def _policy_fast(self, row: int) -> dict:
        # The arithmetic of penalty_avoiding_policy without its checks (the hot
        # path).  Levels are computed only where there is no candidate, and a
        # rule that is not a penalty rule needs none: its k is 0 (a penalty or
        # a move into a penalty state makes it one, PEN-1), so its level is
        # exactly 0 under either reading, below every penalty rule's (k > 0,
        # n >= k: k/n > 0, and the Wilson lower bound is positive too).
        P = self.penalty_rules
        cls = self.cls[row].tolist()
        free = [(row, i) not in P for i in range(self.n_actions)]
        cand = [i for i, c in enumerate(cls) if c == RATIONAL and free[i]]  # SEL-2
        if cand:
            w = self.weights[row].tolist()
            total = math.fsum([w[i] for i in cand]) if self.config.selection == "ps" else 0.0
            probs = [0.0] * self.n_actions
            if total == 0.0:  # RPM mode, or all weights 0 (SEL-3, SEL-4)
                p = 1.0 / len(cand)
                for i in cand:
                    probs[i] = p
            else:
                for i in cand:  # SEL-3
                    probs[i] = w[i] / total
            return dict(zip(self.actions, probs))
        if all(free):  # SEL-5 with every level 0: uniform
            return self._uniform
        if any(free):  # SEL-5: the least level is 0, held by the rules that are not penalty rules
            ties = free
        else:  # every rule here is a penalty rule: least configured level, ties uniform (PARP-4a)
            levels = [self.penalty_level(row, i) for i in range(self.n_actions)]
            lowest = min(levels)
            ties = [v == lowest for v in levels]
        p = 1.0 / sum(ties)
        return dict(zip(self.actions, [p if t else 0.0 for t in ties]))

    _distribution = _policy_fast

    # --- learning (PARP-2, PARP-5, PARP-6) ----------------------------------------

    def _learn(self, outcome: Outcome, kind: Hashable | None) -> None:
        self._policy_walks = {}  # the tables change: every kept walk is stale
        trace = self._trace
        S = self.penalty_states
        # Under "fig2-closed" the tables are recorded alike and judged afresh at the end (PRJ-7); the literal
        # mark is kept current as §2.1's is, a rule counting only when it is rational (PRJ-8).
        incremental = self.config.mark == "s2.1"
        literal = self.config.mark == "fig2-literal" and not self._full_recompute
        mark_rule = (lambda r: self._mark_literal((r,))) if literal else self._mark_rule
        seeds = []  # penalty states that may lose their mark: a live (literal: rational) rule appeared there
        fresh = []  # literal: the states first known in this episode, marked at the end unless one turned safe
        # Rules newly known count as live (PRJ-3): the episode's, and under known="actions" every
        # action at its states (KNOW-1), stored with no transition.
        known = every_action((s for s, _ in trace), self.n_actions) if self.config.known == "actions" else ()
        for r in chain(dict.fromkeys(trace), sorted(known)):
            if r not in self.transitions:
                if literal and r[0] not in self.live:  # live's keys are the known states
                    fresh.append(r[0])
                self.transitions[r] = {}
                self.live[r[0]] += 1
                if r[0] in S and incremental:  # unclassified, it keeps no state safe under the literal mark
                    seeds.append(r[0])
        for i in range(len(trace) - 1):  # the episode's transitions (EPI-1)
            r, s2 = trace[i], trace[i + 1][0]
            self.n_consequences[r] += 1
            succ = self.transitions[r]
            if s2 not in succ:
                self.leads_to[s2].append(r)
                if s2 in S and (incremental or literal):
                    mark_rule(r)
            succ[s2] = succ.get(s2, 0) + 1
        last = trace[-1]
        self.n_consequences[last] += 1
        if outcome is Outcome.REWARD:
            add_credits(self.weights, trace, self.config.reward, self.ratio)
            # First bring `live` in line with the new classes, then mark: the
            # worklist reads the classes, so they must all be current.
            exhausted = []
            for r, old, new in classify_reward_episode(self.cls, trace):
                if old == IRRATIONAL:
                    # Turned rational: it may have been all that kept its state a
                    # penalty state, even as a penalty rule (through a loop back
                    # to that state), so a marked state is judged again.
                    if r[0] in S:
                        seeds.append(r[0])
                    if r not in self.penalty_rules:
                        self.live[r[0]] += 1
                elif new == IRRATIONAL and r not in self.penalty_rules:
                    self.live[r[0]] -= 1
                    exhausted.append(r[0])
                elif new == RATIONAL and literal and r[0] in S:  # unclassified turned rational: safe now?
                    seeds.append(r[0])
            for s in exhausted:
                if self.live[s] == 0 and incremental:
                    self._mark_state(s)
        else:
            self.n_penalized[last] += 1
            self.penalized.add(last)
            if incremental or literal:
                mark_rule(last)
        if literal:
            if seeds:
                self._revisit_literal(seeds)
            for s in fresh:
                if s not in self.penalty_states and not self._safe(s):
                    self._mark_literal((), s)
            # Fresh copies, allocated as the full run's sets are: the same bytes in memory() (AG-6).
            self.penalty_rules = set(self.penalty_rules)
            self.penalty_states = set(self.penalty_states)
        elif not incremental:
            self._recompute()
        elif seeds:
            if self._full_recompute:
                self._recompute()
            else:
                self._revisit(seeds)

    def _mark_rule(self, rule: tuple[int, int]) -> None:
        # Worklist of prj: marking a rule may exhaust its state's live rules,
        # which marks the state and every rule known to lead to it.
        stack = [rule]
        while stack:
            r = stack.pop()
            if r in self.penalty_rules:
                continue
            self.penalty_rules.add(r)
            if self.cls[r] != IRRATIONAL:
                self.live[r[0]] -= 1
                if self.live[r[0]] == 0 and r[0] not in self.penalty_states:
                    self.penalty_states.add(r[0])
                    stack.extend(self.leads_to.get(r[0], ()))

    def _mark_state(self, s: int) -> None:
        if s not in self.penalty_states:
            self.penalty_states.add(s)
            for r in list(self.leads_to.get(s, ())):
                self._mark_rule(r)

    def _revisit(self, seeds: Iterable[int]) -> None:
        """Judge again the penalty states upstream of ``seeds``, the rest held fixed (PARP-6).

        The region is every penalty state from which a path of penalty states
        leads to a seed (reverse reachability through ``leads_to``): a mark
        outside it was derived from marks outside it only, and those stand
        (the episode's other changes only add marks).  The region's states are
        unmarked, and so is every rule leading into the region that was not
        penalised directly and leads to no penalty state left outside it;
        those rules count as live again.  What remains is below the new least
        fixpoint, so the worklist, started from the region's states that have
        no live rule, reaches it.
        """
        S, P = self.penalty_states, self.penalty_rules
        region = self._upstream(seeds)
        S -= region
        self.revisited += len(region)
        T, cls, live = self.transitions, self.cls, self.live
        for s in region:
            for r in self.leads_to.get(s, ()):
                if r in P and r not in self.penalized and not any(s2 in S for s2 in T[r]):
                    P.discard(r)
                    if cls[r] != IRRATIONAL:
                        live[r[0]] += 1
        for s in region:
            if live[s] == 0:
                self._mark_state(s)

    def _upstream(self, seeds: Iterable[int], through: Callable[[tuple[int, int]], bool] | None = None) -> set[int]:
        """The penalty states from which a path of penalty states leads to a seed (through ``leads_to``).

        With ``through``, only along the rules for which it holds.
        """
        S = self.penalty_states
        region: set[int] = set()
        stack = [s for s in seeds if s in S]
        while stack:
            s = stack.pop()
            if s in region:
                continue
            region.add(s)
            stack.extend(
                r[0]
                for r in self.leads_to.get(s, ())
                if r[0] in S and r[0] not in region and (through is None or through(r))
            )
        return region

    # --- Fig. 2 as written, kept current (PRJ-8, PARP-6) ----------------------------

    def _rational_at(self, s: int) -> list[tuple[int, int]]:
        """The rules classed rational at row ``s``: the only ones that keep it safe under PRJ-8."""
        return [(s, ai) for ai, c in enumerate(self.cls[s].tolist()) if c == RATIONAL]

    def _safe(self, s: int) -> bool:
        """Whether some rational rule at ``s`` is not a penalty rule: ``s`` is then no penalty state (PRJ-8)."""
        P = self.penalty_rules
        return any(r not in P for r in self._rational_at(s))

    def _mark_literal(self, rules: Iterable[tuple[int, int]], state: int | None = None) -> None:
        """Mark ``rules`` and ``state``, and what follows from them under PRJ-8 (prj's worklist).

        A rule marked leads to no change of state unless it is rational and its
        state has then no rational rule left unmarked; a state marked marks
        every rule known to lead to it (PEN-1).  ``live`` keeps its meaning.
        """
        P, S, cls, live, leads = self.penalty_rules, self.penalty_states, self.cls, self.live, self.leads_to
        stack = list(rules)
        if state is not None:
            S.add(state)
            stack.extend(leads.get(state, ()))
        while stack:
            r = stack.pop()
            if r in P:
                continue
            P.add(r)
            c = cls[r]
            if c != IRRATIONAL:
                live[r[0]] -= 1
            if c == RATIONAL and r[0] not in S and not self._safe(r[0]):
                S.add(r[0])
                stack.extend(leads.get(r[0], ()))

    def _revisit_literal(self, seeds: Iterable[int]) -> None:
        """Judge again, under PRJ-8, the penalty states upstream of ``seeds``, the rest held fixed (PARP-6).

        ``seeds`` are the penalty states where a rule turned rational.  The
        region is found as :meth:`_revisit` finds it, but only along the
        rational rules not penalised directly: no other rule bears on its
        state's mark (PRJ-8), or can lose its own.  The rules *freed* are
        those leading into the region, not penalised directly, with no
        successor among the penalty states outside it.  Every other mark
        stands, and the new least fixpoint lies below the current marks, so
        the region's is found on the side (a worklist from the region's
        states with no rational rule left unmarked, through the freed rules)
        and only the marks it does not give back are removed.  The marks kept
        are the very objects held before, as the full run would hold them.
        """
        S, P, T, cls, leads = self.penalty_states, self.penalty_rules, self.transitions, self.cls, self.leads_to
        penalized = self.penalized
        region = self._upstream(seeds, lambda r: cls[r] == RATIONAL and r not in penalized)
        self.revisited += len(region)
        freed = {
            r
            for s in region
            for r in leads.get(s, ())
            if r in P and r not in penalized and not any(s2 in S and s2 not in region for s2 in T[r])
        }
        again_states: set[int] = set()  # the region's states marked in its new fixpoint
        again: set[tuple[int, int]] = set()  # the freed rules marked in it

        def unsafe(s: int) -> bool:  # no rational rule at s unmarked, the freed ones unmarked unless again
            return all(r in P and (r not in freed or r in again) for r in self._rational_at(s))

        stack = [s for s in region if unsafe(s)]
        while stack:
            s = stack.pop()
            if s in again_states:
                continue
            again_states.add(s)
            for r in leads.get(s, ()):
                if r in freed and r not in again:
                    again.add(r)
                    q = r[0]
                    if cls[r] == RATIONAL and q in region and q not in again_states and unsafe(q):
                        stack.append(q)
        S.difference_update(region - again_states)
        live = self.live
        for r in freed - again:
            P.discard(r)
            if cls[r] != IRRATIONAL:
                live[r[0]] += 1

    def rewarded_rules(self) -> set[tuple[int, int]]:
        """The ``(row, ai)`` rules of which some recorded consequence was a reward (PRJ-7's ``rewarded``).

        A consequence is a transition, a penalty or a reward (PARP-1), so a
        rule was rewarded iff it has more consequences than transitions and
        penalties.
        """
        nc, npen = self.n_consequences, self.n_penalized
        return {r for r, succ in self.transitions.items() if nc[r] > npen[r] + sum(succ.values())}

    def untried_rules(self) -> set[tuple[int, int]]:
        """The stored ``(row, ai)`` rules never selected in an ended episode (known under KNOW-1, no consequence)."""
        nc = self.n_consequences
        return {r for r in self.transitions if nc[r] == 0}

    def _recompute(self) -> None:
        """Run the full PRJ on every stored transition (PRJ-2; PRJ-8 or PRJ-7 under a Fig. 2 mark); rebuild ``live``."""
        self.recomputations += 1
        irrational = self.irrational_rules()
        if self.config.mark == "fig2-literal":
            judged = prj_literal(self.transitions, self.penalized, irrational, self.rational_rules())
        elif self.config.mark == "fig2-closed":
            # KNOW-2: a rule never selected can transit to an unmarked state, as a rewarded one can
            open_rules = self.rewarded_rules() | self.untried_rules()
            judged = prj_closed(self.transitions, self.penalized, irrational, open_rules)
        else:
            judged = prj(self.transitions, self.penalized, irrational)
        self.penalty_rules = set(judged.rules)
        self.penalty_states = set(judged.states)
        self.live = defaultdict(int)
        for r in self.transitions:
            self.live[r[0]] += 0
            if r not in irrational and r not in self.penalty_rules:
                self.live[r[0]] += 1
