"""Penalty Avoiding Profit Sharing (PAPS): PRJ[episode] marks with PS[+] and PS[-].

A penalty-ended episode is judged by PRJ[episode] and every judged rule is
marked a penalty rule for good.  PS[+] weights are reinforced by rewards and
PS[-] weights by penalties, both with Profit Sharing credits.  At a state
with non-penalty rules PAPS selects among them by PS[+] roulette; where
every rule is marked it selects the rule least reinforced by PS[-], ties
uniform.  O(MN) memory, like Improved PARP, but PS[-] says little about how
likely the rules other than the most reinforced one are to reach a penalty,
so PAPS can learn an irrational policy (paper §2.2).  Spec
``spec/learners.md`` section *PAPS* (PAPS-*).
"""

from __future__ import annotations

import math
from collections.abc import Hashable
from dataclasses import dataclass, field

import numpy as np

from .agent import Agent, CreditConfig, Outcome
from .credit import add_credits, classify_reward_episode
from .errors import ConfigError, finite_positive
from .fast_paths import FastTables, prj_episode_rows, prj_episode_rows_fig2, walk_of
from .known import check_known, known_rules_at
from .marks import check_mark, prj_episode_under
from .selection import least, roulette
from .tables import IRRATIONAL, RATIONAL, rules_where

__all__ = ["PAPS", "PAPSConfig"]


@dataclass(frozen=True)
class PAPSConfig(CreditConfig):
    """Configuration of :class:`PAPS` (PAPS-1).

    Attributes
    ----------
    reward, ratio, competing
        As :class:`~xol.agent.CreditConfig`; the ratio serves PS[+] and PS[-].
    penalty : float
        PS[-] penalty magnitude (the credit of the rule just before the
        penalty).  Default 1.0; finite and positive.
    mark : {"s2.1", "fig2-literal", "fig2-closed"}
        The state mark of PRJ[episode] (PRJ-6): ``"s2.1"`` (default,
        PRJE-3), Fig. 2 as written, ``"fig2-literal"`` (PRJE-8: only an
        unmarked rational rule keeps a state safe), or Fig. 2's second
        clause alone, ``"fig2-closed"`` (PRJE-7; ``"fig2"`` before 0.2).
        Interpretation I-3 has the measurements.  All three run on the
        fast path.
    known : {"actions", "selected"}
        The rules PRJ[episode] counts as known at the episode's states
        (KNOW-1, KNOW-3): every action there (default), or those selected
        (the table ``known``), the earlier reading (interpretation L-9).
    """

    penalty: float = 1.0
    #: The state mark of PRJ[episode] (PRJ-6); left out of digests at its default (REP-3a).
    mark: str = field(default="s2.1", metadata={"neutral": True})
    #: The rules known at a state (KNOW-1, KNOW-3); in digests, as it changed the default behaviour (L-9).
    known: str = "actions"

    def __post_init__(self) -> None:
        super().__post_init__()
        finite_positive(self.penalty, "AG-9", "penalty")
        object.__setattr__(self, "mark", check_mark(self.mark, error=ConfigError))
        check_known(self.known)


class PAPS(FastTables, Agent):
    """Penalty Avoiding Profit Sharing (PAPS-1..PAPS-5).

    Tables (each ``(rows, M)``): ``weights`` float64 (PS[+]),
    ``weights_minus`` float64 (PS[-]), ``marked`` bool (penalty rule, for
    good), ``known`` bool (selected at least once: the rules known when the
    configuration's ``known`` is ``"selected"``, KNOW-3), ``cls`` int8.

    Examples
    --------
    >>> ag = PAPS(["a", "b"], seed=0)
    >>> ag.take("x", "a"); ag.end_episode("penalty")
    >>> ag.policy("x")  # xa is marked; xb is not
    {'a': 0.0, 'b': 1.0}

    Notes
    -----
    :meth:`act` and the end of an episode run on flat views of the tables
    (:mod:`xol.fast_paths`, L-8); :meth:`policy_spec`, :meth:`act_spec` and
    ``_learn_spec`` are the literal forms, and an agent built inside
    :func:`xol.fast_paths.spec_paths` uses them throughout.
    """

    Config = PAPSConfig
    name = "PAPS"
    TABLES = {
        "weights": (np.float64, 0.0),
        "weights_minus": (np.float64, 0.0),
        "marked": (np.bool_, False),
        "known": (np.bool_, False),
        "cls": (np.int8, 0),
    }
    FAST_HOOKS = ("_record", "_learn", "_distribution", "_probs")
    VIEWS = {"weights": "_wv", "weights_minus": "_mv", "marked": "_kv", "known": "_nv", "cls": "_cv"}
    DERIVED = ("_free", "_weighted")

    config: PAPSConfig
    # The tables (made from TABLES by Agent._ensure) and their flat views (made by FastTables._rebuild).
    #: PS[+] weight of each rule, ``(rows, M)`` float64.
    weights: np.ndarray
    #: PS[-] weight of each rule, ``(rows, M)`` float64 (PAPS-2).
    weights_minus: np.ndarray
    #: Whether each rule is marked a penalty rule, ``(rows, M)`` bool (PAPS-1).
    marked: np.ndarray
    #: Whether each rule has been selected, ``(rows, M)`` bool.
    known: np.ndarray
    #: Each rule's class: 0 unclassified, 1 irrational, 2 rational, ``(rows, M)`` int8 (RAT-4).
    cls: np.ndarray
    _wv: memoryview[float]
    _mv: memoryview[float]
    _kv: memoryview
    _nv: memoryview
    _cv: memoryview

    def __init__(self, actions, config=None, seed=None, *, observations=None):
        super().__init__(actions, config, seed, observations=observations)
        if self._spec_paths:
            self._distribution = self._policy_spec_row
            self._learn = self._learn_spec
            self._record = self._record_spec
            self.act = self.act_spec

    # --- the policy (PAPS-3, PAPS-4) ---------------------------------------------

    def policy_spec(self, observation: Hashable) -> dict:
        """Spec form of the policy: the core :func:`roulette` or :func:`least` on this state's tables.

        :meth:`policy` returns the same dict, bit for bit (PAPS-3, PAPS-4).
        """
        row = self.index.row(observation, create=False)
        if row is None or row >= self._capacity:
            return dict(self._uniform)
        return self._policy_spec_row(row)

    def _policy_spec_row(self, row: int) -> dict:
        acts = self.actions
        free = [a for a, m in zip(acts, self.marked[row].tolist()) if not m]
        if free:  # PAPS-3: PS[+] roulette over the non-penalty rules
            chosen = roulette(dict(zip(free, self.weights[row][~self.marked[row]].tolist())))
        else:  # PAPS-4: the rule least reinforced by PS[-]
            chosen = least(dict(zip(acts, self.weights_minus[row].tolist())))
        return {a: chosen.get(a, 0.0) for a in acts}

    def _probs(self, row: int) -> list[float]:
        # The arithmetic of roulette and least (fsum, w / total, exact min) without their checks.
        marked = self.marked[row].tolist()
        free = [i for i, m in enumerate(marked) if not m]
        probs = [0.0] * self.n_actions
        if free:  # PAPS-3
            w = self.weights[row].tolist()
            total = math.fsum([w[i] for i in free])
            for i in free:
                probs[i] = 1.0 / len(free) if total == 0.0 else w[i] / total
            return probs
        wm = self.weights_minus[row].tolist()  # PAPS-4
        lowest = min(wm)
        ties = [i for i, v in enumerate(wm) if v == lowest]
        for i in ties:
            probs[i] = 1.0 / len(ties)
        return probs

    def _policy_fast(self, row: int) -> dict:
        return dict(zip(self.actions, self._probs(row)))

    _distribution = _policy_fast

    # --- the per-decision path (AG-3, L-8) ---------------------------------------

    def act(self, observation: Hashable) -> Hashable:
        """Sample from :meth:`policy` and record the selection, as :meth:`act_spec` does (AG-3, SEL-7).

        A selection changes nothing PAPS's policy reads, so a row's sampling
        walk is kept until an episode's end changes the row (L-8).
        """
        if self._plain:
            return Agent.act(self, observation)
        if type(observation) is int and 0 <= observation < self._declared:
            row = observation
        else:
            row = self._row(observation)  # may grow the tables
        if self._views is None:
            self._rebuild()
        walk = self._walks[row]
        if walk is None:
            walk = self._walk(row)
        u = self.rng.random()
        for cumulative, ai in walk:  # noqa: B007 - ai, the step selected, is read after the loop
            if u < cumulative:
                break
        self._nv[row * self.n_actions + ai] = True
        self._trace.append((row, ai))
        return self.actions[ai]

    def _walk(self, row: int) -> tuple:
        free = self._free[row]
        if not self._weighted[row] and len(free) == self.n_actions:  # no weight, no mark: uniform
            walk = self._uniform_walk
        elif len(free) == 1 and self._wv[row * self.n_actions + free[0]] < math.inf:
            walk = self._single_walks[free[0]]  # w / fsum([w]) is w / w = 1.0, as is 1 / 1
        elif free:  # PAPS-3 on the views: roulette over the unmarked rules' weights
            walk = self._roulette(row, free)
        else:
            walk = walk_of(self._probs(row))  # PAPS-4
        self._walks[row] = walk
        return walk

    # --- learning (PAPS-1, PAPS-2, PAPS-5) -----------------------------------------

    def _record(self, row: int, ai: int) -> None:
        if self._views is None:
            self._rebuild()
        self._nv[row * self.n_actions + ai] = True

    def _record_spec(self, row: int, ai: int) -> None:
        self.known[row, ai] = True

    def _learn(self, outcome: Outcome, kind: Hashable | None) -> None:
        if self._views is None:
            self._rebuild()
        trace, M, walks = self._trace, self.n_actions, self._walks
        if outcome is Outcome.REWARD:
            self._add_credits(self._wv, trace, self.config.reward)
            self._classify(trace)
            weighted = self._weighted
            for row, _ in trace:
                walks[row] = None
                weighted[row] = 1
            return
        if self.config.mark == "fig2-literal":  # PRJE-8: only an unmarked rational rule keeps its state safe
            live, prior, irrational = self._literal_counts()
        else:
            live, prior, irrational = self._known_counts()
        kv = self._kv
        judge = prj_episode_rows_fig2 if self.config.mark == "fig2-closed" else prj_episode_rows  # PRJ-6
        for row, ai in judge(trace, live, prior, irrational):  # PAPS-1
            if not kv[row * M + ai]:
                kv[row * M + ai] = True
                self._free[row] = self._subset(tuple(a for a in self._free[row] if a != ai))
        self._add_credits(self._mv, trace, self.config.penalty)  # PS[-]
        for row, _ in trace:
            walks[row] = None

    def _known_counts(self) -> tuple[dict, set, set]:
        """PRJ[episode]'s inputs under PRJE-3 and PRJE-7: ``(live, prior, irrational)`` of the trace's rows.

        ``live[row]``: the rules known there (KNOW-1 or KNOW-3), neither
        irrational nor marked; ``prior``, ``irrational``: the trace's marked
        and irrational rules (:func:`xol.fast_paths.prj_episode_rows`).
        """
        trace, M = self._trace, self.n_actions
        kv, nv, cv = self._kv, self._nv, self._cv
        every = self.config.known == "actions"  # KNOW-1: every action at a met state is known; KNOW-3: selected
        live: dict[int, int] = {}  # known rules, neither irrational nor marked
        for row in dict.fromkeys(r for r, _ in trace):
            b = row * M
            live[row] = sum(
                1
                for k, m, c in zip(nv[b : b + M].tolist(), kv[b : b + M].tolist(), cv[b : b + M].tolist())
                if (k or every) and not m and c != IRRATIONAL
            )
        prior: set = set()
        irrational: set = set()
        for rule in set(trace):
            i = rule[0] * M + rule[1]
            if cv[i] == IRRATIONAL:
                irrational.add(rule)
            elif kv[i]:
                prior.add(rule)
            elif not nv[i] and not every:  # an episode's rule is known even if not recorded so
                live[rule[0]] += 1
        return live, prior, irrational

    def _literal_counts(self) -> tuple[dict, set, set]:
        """PRJ[episode]'s inputs under PRJE-8: ``(live, prior, irrational)`` of the trace's rows.

        ``live[row]``: the rational rules there that are not marked;
        ``prior``: the trace's marked rational rules; every other rule of the
        trace is passed as ``irrational`` (it keeps no state safe).
        """
        trace, M = self._trace, self.n_actions
        kv, cv = self._kv, self._cv
        live: dict[int, int] = {}  # rational rules, not marked
        for row in dict.fromkeys(r for r, _ in trace):
            b = row * M
            live[row] = sum(
                1 for m, c in zip(kv[b : b + M].tolist(), cv[b : b + M].tolist()) if c == RATIONAL and not m
            )
        prior: set = set()
        irrational: set = set()
        for rule in set(trace):
            i = rule[0] * M + rule[1]
            if cv[i] != RATIONAL:
                irrational.add(rule)
            elif kv[i]:
                prior.add(rule)
        return live, prior, irrational

    def _learn_spec(self, outcome: Outcome, kind: Hashable | None) -> None:
        """Spec form of the end of an episode: the core functions on the tables (PAPS-1, PAPS-2)."""
        trace = self._trace
        if outcome is Outcome.REWARD:
            add_credits(self.weights, trace, self.config.reward, self.ratio)
            classify_reward_episode(self.cls, trace)
            return
        rows = self._states_rows()
        judged = prj_episode_under(  # PAPS-1: marks are permanent penalty status; PRJ-6
            self.config.mark,
            trace,
            known_rules=known_rules_at(rows, self.known[rows], self.config.known),  # KNOW-1, KNOW-3
            penalty_rules=rules_where(rows, self.marked[rows]),
            irrational=rules_where(rows, self.cls[rows] == IRRATIONAL),
            rational=rules_where(rows, self.cls[rows] == RATIONAL),
        )
        for rule in judged:
            self.marked[rule] = True
        add_credits(self.weights_minus, trace, self.config.penalty, self.ratio)  # PS[-]

    def _derive(self) -> None:
        # Per row: the unmarked actions (an interned tuple), and whether some PS[+] weight is non-zero.
        self._free = self._subsets_of(~self.marked)
        self._weighted = bytearray((self.weights != 0.0).any(axis=1).astype(np.uint8).tobytes())
