"""Improved PARP: penalty avoidance with O(MN) memory (the paper's proposal).

A penalty-ended episode is judged by PRJ[episode]; each judged rule's ``Np``
grows, each selection's ``N`` grows, and a rule is a penalty rule while its
penalty level ``PL = Np / N`` exceeds the cut ``gamma``.  At a state with
rational non-penalty rules (the *candidates*) the agent selects among them
by PS[+] roulette (or uniformly, RPM mode); with none, it selects the rule
of least PL, ties drawn uniformly.  Every table is a ``(rows, M)`` array, so
the learned state is O(MN) and does not grow with the transitions seen.
Paper §3; spec ``spec/learners.md`` section *Improved PARP* (IPARP-*), core
clauses PRJE-*, PL-*, SEL-*.

Glossary: ``N`` (table ``n``) selections of a rule, ``Np`` (table
``n_penalty``) selections in episodes that judged it, ``PL`` penalty level,
``w`` PS[+] weight, ``cls`` the rule's class.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .agent import Agent, CreditConfig, Outcome
from .credit import add_credits, classify_reward_episode
from .errors import ConfigError, SpecError
from .fast_paths import COUNT_LIMIT, FastTables, prj_episode_rows, prj_episode_rows_fig2, walk_of
from .kinds import check_kinds, kind_gammas, kinds_policy
from .known import check_known, known_rules_at
from .marks import check_mark, prj_episode_under
from .penalty_level import NP_COUNTING, check_gamma, is_penalty_rule, np_increments, penalty_level
from .selection import penalty_avoiding_policy
from .tables import IRRATIONAL, RATIONAL, rules_where

__all__ = ["ImprovedPARP", "ImprovedPARPConfig", "PAPER_GAMMA"]


#: The paper's cut: §4.2's best simulated gamma and the one of its real-world run (§5.4).
PAPER_GAMMA = 0.8


@dataclass(frozen=True)
class ImprovedPARPConfig(CreditConfig):
    """Configuration of :class:`ImprovedPARP` (IPARP-1).

    Attributes
    ----------
    reward, ratio, competing
        PS[+]'s, as :class:`~xol.agent.CreditConfig`.
    gamma : float
        The cut: a rule is a penalty rule iff ``PL > gamma`` (PL-3).  Default
        :data:`PAPER_GAMMA` (0.8), the value of the paper's real-world run (§5.4) and its best
        simulated one (§4.2).  Must lie in [0, 1] (PL-4).
    selection : {"ps", "rpm"}
        Among the candidates: PS[+] roulette (default) or uniform (SEL-4).
    counting : {"selections", "once"}
        How ``Np`` grows for a judged rule (PL-6, PL-7).  Default
        ``"selections"``.
    kinds : tuple, optional
        Beyond the paper (``spec/beyond.md``): the penalty kinds in order of
        importance, most important first, each with its own ``Np_k`` and cut
        ``gamma_k`` (KIND-1..KIND-9); ``gamma`` may then be a mapping kind ->
        cut.  The learner keeps its fast path (KIND-8) and can be saved
        (KIND-9).  Default None: the paper's one kind of penalty, exactly.
    mark : {"s2.1", "fig2-literal", "fig2-closed"}
        The state mark of PRJ[episode] (PRJ-6): ``"s2.1"`` (default,
        PRJE-3), Fig. 2 as written, ``"fig2-literal"`` (PRJE-8: only a
        rational rule that is not a penalty rule keeps a state safe), or
        Fig. 2's second clause alone, ``"fig2-closed"`` (PRJE-7; ``"fig2"``
        before 0.2).  Interpretation I-3 has the measurements.  All three
        run on the fast path.
    known : {"actions", "selected"}
        The rules PRJ[episode] counts as known at the episode's states
        (KNOW-1, KNOW-3): every action there (default), or those of
        ``N > 0``, the earlier reading (interpretation L-9).
    """

    gamma: Any = PAPER_GAMMA
    selection: str = "ps"
    counting: str = "selections"
    #: Added after the reproduction's job format was fixed: left out of its digest while None (REP-3a).
    kinds: tuple | None = field(default=None, metadata={"neutral": True})
    #: The state mark of PRJ[episode] (PRJ-6); left out of digests at its default (REP-3a).
    mark: str = field(default="s2.1", metadata={"neutral": True})
    #: The rules known at a state (KNOW-1, KNOW-3); in digests, as it changed the default behaviour (L-9).
    known: str = "actions"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.kinds is not None:
            object.__setattr__(self, "kinds", check_kinds(self.kinds))
            kind_gammas(self.gamma, self.kinds)
            if isinstance(self.gamma, Mapping):  # a copy: the caller's dict may change later
                object.__setattr__(self, "gamma", {k: self.gamma[k] for k in self.kinds})
        elif isinstance(self.gamma, Mapping):
            raise ConfigError("KIND-2", "gamma may be a mapping kind -> cut only with kinds", dict(self.gamma))
        else:
            try:
                check_gamma(self.gamma)
            except SpecError as e:  # AG-9: a configuration rejects its values with a ConfigError
                raise ConfigError("PL-4", "gamma must be a real number in [0, 1]", self.gamma) from e
        if not isinstance(self.selection, str) or self.selection not in ("ps", "rpm"):
            raise ConfigError("IPARP-4", "selection must be 'ps' or 'rpm'", self.selection)
        if not isinstance(self.counting, str) or self.counting not in NP_COUNTING:
            raise ConfigError("PL-7", f"counting must be one of {NP_COUNTING}", self.counting)
        object.__setattr__(self, "mark", check_mark(self.mark, error=ConfigError))
        check_known(self.known)


class ImprovedPARP(FastTables, Agent):
    """Improved PARP (IPARP-1..IPARP-8).

    Tables (each ``(rows, M)``): ``weights`` float64 (PS[+]), ``n`` int32
    (``N``), ``n_penalty`` int32 (``Np``), ``cls`` int8 (0 unclassified,
    1 irrational, 2 rational): 17 bytes per rule.  A count stays below
    ``2**31``: the selection that would make a rule's ``N`` reach it raises
    a :class:`~xol.SpecError` citing IPARP-8 and changes nothing.

    Examples
    --------
    The rule ``xa`` leads to a penalty; ``xb`` is never tried, so its PL is 0:

    >>> ag = ImprovedPARP(["a", "b"], ImprovedPARPConfig(gamma=0.5), seed=0)
    >>> ag.take("x", "a"); ag.end_episode("penalty")
    >>> ag.penalty_level("x", "a"), ag.policy("x")
    (1.0, {'a': 0.0, 'b': 1.0})

    Notes
    -----
    :meth:`act` and the end of an episode run on flat views of the tables
    (:mod:`xol.fast_paths`, L-8); :meth:`policy_spec`, :meth:`act_spec` and
    ``_learn_spec`` are the literal forms, and an agent built inside
    :func:`xol.fast_paths.spec_paths` uses them throughout.  With penalty
    kinds (KIND-*) ``n_penalty`` is replaced by one ``Np`` table per kind;
    the fast path is the same, with the per-kind penalty test and the
    lexicographic fallback (KIND-8), and the literal forms are
    ``_policy_kinds_row`` (:func:`xol.kinds.kinds_policy`) and
    ``_learn_kinds``.
    """

    Config = ImprovedPARPConfig
    name = "Improved PARP"
    TABLES = {
        "weights": (np.float64, 0.0),
        "n": (np.int32, 0),
        "n_penalty": (np.int32, 0),
        "cls": (np.int8, 0),
    }
    #: The methods the fast path stands in for; a subclass that overrides one gets the plain path.
    FAST_HOOKS = ("_record", "_learn", "_distribution", "_probs", "_policy_kinds_row", "_learn_kinds")
    VIEWS = {"weights": "_wv", "n": "_nv", "n_penalty": "_pv", "cls": "_cv"}
    DERIVED = ("_penalised", "_rational", "_kind_views", "_kind_cuts")

    config: ImprovedPARPConfig
    # The tables (made from TABLES by Agent._ensure) and their flat views (made by FastTables._rebuild).
    #: PS[+] weight of each rule, ``(rows, M)`` float64.
    weights: np.ndarray
    #: ``N``, the selections of each rule, ``(rows, M)`` int32 (PL-5).
    n: np.ndarray
    #: ``Np``, selections in episodes that judged the rule, ``(rows, M)`` int32 (PL-6).
    n_penalty: np.ndarray
    #: Each rule's class: 0 unclassified, 1 irrational, 2 rational, ``(rows, M)`` int8 (RAT-4).
    cls: np.ndarray
    _wv: memoryview[float]
    _nv: memoryview
    _pv: memoryview
    _cv: memoryview
    #: The cut: a float, or with kinds a dict kind -> cut (set by ``_set_cut``).
    gamma: Any
    #: With kinds, the cut of each kind in the order of ``kinds`` (KIND-2).
    gammas: tuple[float, ...]
    #: With kinds, the flat view of each kind's ``Np`` table, in the order of ``kinds`` (made by ``_derive``).
    _kind_views: tuple[memoryview, ...]
    #: Per row, whether some ``Np > 0`` (a bytearray of 0/1); with kinds, the mask of the kinds ``j`` with some
    #: ``Np_j > 0``, bit ``1 << j`` (a list of ints: any number of kinds).  Made by ``_derive``, kept by ``_judge``.
    _penalised: bytearray | list[int]
    #: With kinds, ``{mask: ((view, cut), ...)}`` for the kinds of a row's mask (``_cuts``; emptied by set_gamma).
    _kind_cuts: dict[int, tuple[tuple[memoryview, float], ...]]

    def __init__(self, actions, config=None, seed=None, *, observations=None):
        kinds = getattr(config, "kinds", None)
        #: The penalty kinds, most important first, or None (the paper's one kind; KIND-1).
        self.kinds: tuple | None = kinds
        if kinds is not None:  # one Np table per kind instead of n_penalty (KIND-6), each with its flat view
            self._kind_tables = tuple(f"n_penalty_{j}" for j in range(len(kinds)))
            self.TABLES = {
                "weights": self.TABLES["weights"],
                "n": self.TABLES["n"],
                "cls": self.TABLES["cls"],
                **{name: (np.int32, 0) for name in self._kind_tables},
            }
            self.VIEWS = {
                **{t: v for t, v in self.VIEWS.items() if t != "n_penalty"},
                **{name: f"_pv_{j}" for j, name in enumerate(self._kind_tables)},
            }
        super().__init__(actions, config, seed, observations=observations)
        self._ps = self.config.selection == "ps"
        self._set_cut(self.config.gamma)
        if self._spec_paths:  # the literal forms throughout (with kinds: KIND-3..KIND-5 read literally)
            self._distribution = self._policy_spec_row if kinds is None else self._policy_kinds_row
            self._learn = self._learn_spec if kinds is None else self._learn_kinds
            self._record = self._record_spec
            self.act = self.act_spec
        elif kinds is not None:
            # A subclass that rewrites a literal form with kinds means it (the conformance suite's
            # mutants do): its form runs instead of the fast one it stands beside (FAST_HOOKS).
            if type(self)._learn_kinds is not ImprovedPARP._learn_kinds:
                self._learn = self._learn_kinds
            if type(self)._policy_kinds_row is not ImprovedPARP._policy_kinds_row:
                self._distribution = self._policy_kinds_row

    def _set_cut(self, gamma: Any) -> None:
        # gamma was checked by the config (PL-4, KIND-2) or by set_gamma (GAM-1).
        if self.kinds is None:
            self.gamma = float(gamma)
        else:
            #: The cut of each kind, in the order of ``kinds``.
            self.gammas = kind_gammas(gamma, self.kinds)
            self.gamma = dict(zip(self.kinds, self.gammas))

    def set_gamma(self, gamma: Any) -> None:
        """Change the cut between two decisions (beyond the paper, GAM-1..GAM-3).

        ``gamma`` is what the configuration's ``gamma`` accepts (a number;
        with kinds also a mapping kind -> cut).  The policy follows at once,
        since the penalty rules come from the counts at each decision; no
        count, weight, class or random draw changes.  Cached sampling walks
        are dropped (one pointer per observation); nothing per rule is
        recomputed.

        Raises
        ------
        ConfigError
            GAM-1 if ``gamma`` is not acceptable; the agent is unchanged.
        """
        try:
            if self.kinds is None and isinstance(gamma, Mapping):
                raise ConfigError("GAM-1", "a gamma mapping needs kinds", dict(gamma))
            if self.kinds is None:
                check_gamma(gamma)
            else:
                kind_gammas(gamma, self.kinds, clause="GAM-1")
        except SpecError as e:
            raise ConfigError("GAM-1", "set_gamma takes what the configuration's gamma takes", gamma) from e
        self._set_cut(gamma)
        if self._views is not None:
            self._walks = [None] * len(self._walks)
            if self.kinds is not None:
                self._kind_cuts = {}

    # --- introspection -------------------------------------------------------

    def penalty_level(self, observation: Hashable, action: Hashable, kind: Hashable | None = None) -> float:
        """``PL = Np / N`` of a rule, 0 if never selected (PL-1); with kinds, ``PL_kind`` (KIND-7)."""
        r = self.rule(observation, action)
        n = int(self.n[r])
        return 0.0 if n == 0 else int(self._np_table(kind, "KIND-7")[r]) / n

    def _np_table(self, kind: Hashable | None, clause: str) -> np.ndarray:
        """The ``Np`` table of ``kind`` (KIND-3, KIND-7); without kinds, ``n_penalty`` and ``kind`` must be None."""
        if self.kinds is None:
            if kind is not None and clause == "KIND-7":
                raise SpecError("KIND-7", "this learner has no penalty kinds: call penalty_level without kind", kind)
            return self.n_penalty
        try:
            j = self.kinds.index(kind)
        except ValueError:
            raise SpecError(clause, f"the penalty's kind must be one of {self.kinds}", kind) from None
        return getattr(self, self._kind_tables[j])

    # --- the policy (IPARP-3, IPARP-4, SEL-2..SEL-5) -----------------------------

    def policy_spec(self, observation: Hashable) -> dict:
        """Spec form of the policy: the core :func:`penalty_avoiding_policy` on this state's tables.

        With kinds, :func:`xol.kinds.kinds_policy` (``_policy_kinds_row``).
        :meth:`policy` (through ``_policy_fast``) returns the same dict, bit
        for bit; the property tests check it (IPARP-4, KIND-8).
        """
        row = self.index.row(observation, create=False)
        if row is None or row >= self._capacity:
            return dict(self._uniform)
        return self._policy_spec_row(row) if self.kinds is None else self._policy_kinds_row(row)

    def _policy_spec_row(self, row: int) -> dict:
        acts = self.actions
        n, npen = self.n[row].tolist(), self.n_penalty[row].tolist()
        levels = [penalty_level(p, k) for p, k in zip(npen, n)]
        return penalty_avoiding_policy(
            acts,
            [a for a, c in zip(acts, self.cls[row].tolist()) if c == RATIONAL],
            [a for a, pl in zip(acts, levels) if is_penalty_rule(pl, self.gamma)],
            dict(zip(acts, self.weights[row].tolist())),
            dict(zip(acts, levels)),
            mode=self.config.selection,
        )

    def _probs(self, row: int) -> list[float] | None:
        # The same arithmetic as penalty_avoiding_policy (fsum, w / total, exact
        # min), without its argument checks; None stands for uniform.
        cls = self.cls[row].tolist()
        levels: list | None
        if self.kinds is not None:  # KIND-4; the levels are vectors, compared lexicographically (KIND-5)
            levels = self._kind_vectors(row)
            if levels is None:
                cand = [i for i, c in enumerate(cls) if c == RATIONAL]
            else:
                gammas = self.gammas
                cand = [
                    i
                    for i, c in enumerate(cls)
                    if c == RATIONAL and not any(pl > g for pl, g in zip(levels[i], gammas))
                ]
        elif any(npen := self.n_penalty[row].tolist()):
            levels = [0.0 if k == 0 else p / k for p, k in zip(npen, self.n[row].tolist())]
            gamma = self.gamma
            cand = [i for i, c in enumerate(cls) if c == RATIONAL and not levels[i] > gamma]  # SEL-2
        else:  # every PL is 0: no penalty rule here
            levels = None
            cand = [i for i, c in enumerate(cls) if c == RATIONAL]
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
            return probs
        if levels is None:  # SEL-5 with every level 0: uniform
            return None
        # SEL-5: least PL over the whole action set, ties uniform; with kinds the least
        # vector, since Python orders tuples lexicographically (KIND-5).
        lowest = min(levels)
        ties = [v == lowest for v in levels]
        p = 1.0 / sum(ties)
        return [p if t else 0.0 for t in ties]

    def _policy_fast(self, row: int) -> dict:
        probs = self._probs(row)
        return self._uniform if probs is None else dict(zip(self.actions, probs))

    _distribution = _policy_fast

    # --- the per-decision path (AG-3, IPARP-1, L-8) ---------------------------------

    def act(self, observation: Hashable) -> Hashable:
        """Sample from :meth:`policy` and record the selection, as :meth:`act_spec` does (AG-3, SEL-7).

        The draw is the one ``rng.random()`` of :func:`xol.sample`, walked
        over the row's sampling walk (:func:`xol.fast_paths.walk_of`), which
        is kept until the row changes (L-8).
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
        try:
            self._nv[row * self.n_actions + ai] += 1  # PL-5, IPARP-1
        except ValueError:
            raise self._overflow(row, ai) from None
        self._trace.append((row, ai))
        return self.actions[ai]

    def _walk(self, row: int) -> tuple:
        """The sampling walk of ``_probs(row)``, computed on the views and kept unless a selection here would change it.

        A walk over candidates (SEL-3, SEL-4) outlives a selection by
        :meth:`act`: the rule selected is a candidate, and a larger ``N``
        only lowers its PL.  A walk over the least PLs (SEL-5) at a row with
        some ``Np > 0`` is not kept, since ``N`` enters the levels.
        """
        cand = self._rational[row]
        penalised = self._penalised[row]  # with kinds, the mask of the kinds with some Np_k > 0 here
        M = self.n_actions
        b = row * M
        if cand and penalised:  # SEL-2: drop the rational rules of PL > gamma
            if self.kinds is None:
                cuts = None
                pv, gamma = self._pv, self.gamma
            else:  # KIND-4: of PL_k > gamma_k for a kind k of the row's mask (the others have no Np_k > 0 here)
                cuts = self._kind_cuts.get(penalised) or self._cuts(penalised)
                pv, gamma = cuts[0]
            if cuts is None or len(cuts) == 1:
                nv = self._nv
                kept = [i for i in cand if not (pv[b + i] and nv[b + i] and pv[b + i] / nv[b + i] > gamma)]
            else:
                kept = self._kinds_kept(b, cand, cuts)
            if len(kept) < len(cand):
                cand = self._subset(tuple(kept))
        if not cand:
            if not penalised:  # no rational rule and every Np 0: uniform
                walk = self._uniform_walk
            else:  # SEL-5: uniform over the least levels, not kept
                return self._even(self._least(row))
        elif len(cand) == 1:  # w / fsum([w]) is w / w = 1.0, as is 1 / 1 (SEL-3, SEL-4)
            # _probs is None only with no candidate (uniform); here there is one, and no check on the hot path.
            walk = (
                self._single_walks[cand[0]] if self._wv[b + cand[0]] < math.inf else walk_of(self._probs(row))  # type: ignore[arg-type]
            )
        elif self._ps:  # SEL-3: roulette over the candidates' weights
            walk = self._roulette(row, cand)
        else:  # SEL-4: uniform over the candidates
            walk = self._even(cand)
        self._walks[row] = walk
        return walk

    # --- learning (IPARP-2, IPARP-5, IPARP-6) -------------------------------------

    def _record(self, row: int, ai: int) -> None:
        if self._views is None:
            self._rebuild()
        try:
            self._nv[row * self.n_actions + ai] += 1  # PL-5
        except ValueError:
            self._trace.pop()
            raise self._overflow(row, ai) from None
        if self._penalised[row]:  # an outside choice may lower a non-candidate's PL
            self._walks[row] = None

    def _record_spec(self, row: int, ai: int) -> None:
        if self.n[row, ai] >= COUNT_LIMIT:
            self._trace.pop()
            raise self._overflow(row, ai)
        self.n[row, ai] += 1  # PL-5

    def _overflow(self, row: int, ai: int) -> SpecError:
        return SpecError(
            "IPARP-8",
            f"N of a rule must stay below 2**31 (int32 counts); "
            f"rule {(self.index.observation(row), self.actions[ai])!r} is at",
            COUNT_LIMIT,
        )

    def _learn(self, outcome: Outcome, kind: Hashable | None) -> None:
        if self._views is None:
            self._rebuild()
        trace, walks = self._trace, self._walks
        if outcome is Outcome.REWARD:  # PS[+] and classification (IPARP-3)
            self._add_credits(self._wv, trace, self.config.reward)
            for row, ai in self._classify(trace):
                self._rational[row] = self._with(self._rational[row], ai)
            for row, _ in trace:
                walks[row] = None
            return
        if self.kinds is None:
            self._judge(self._pv, self.gamma, 1)
        else:  # KIND-3: judged for the penalty's kind alone, whose Np_k alone grows
            j = self.kinds.index(kind)
            self._judge(self._kind_views[j], self.gammas[j], 1 << j)

    def _judge(self, pv: memoryview, gamma: float, bit: int) -> None:
        """PRJ[episode] on the trace for the ``Np`` view ``pv`` and cut ``gamma``; grows ``pv`` (PL-6, PL-7).

        The one place the fast path judges a penalty-ended episode, with or
        without kinds (IPARP-2, KIND-3).  ``bit`` is the kind's in the rows'
        ``_penalised`` masks (1 without kinds): a row without it has no
        ``Np > 0`` of this kind and skips the level test, and a judged row
        gets it.
        """
        trace, M, walks = self._trace, self.n_actions, self._walks
        # PRJ[episode], seeing the tables at the episode's states only (PRJE-3, I-4).
        mark = self.config.mark
        if mark == "fig2-literal":  # PRJE-8: only a rational rule of PL <= gamma keeps its state safe
            live, prior, irrational = self._literal_counts(pv, gamma, bit)
        else:
            live, prior, irrational = self._known_counts(pv, gamma, bit)
        judge = prj_episode_rows_fig2 if mark == "fig2-closed" else prj_episode_rows  # PRJ-6
        judged = judge(trace, live, prior, irrational)
        penalised = self._penalised
        if self.config.counting == "once":  # PL-6, PL-7
            for row, ai in judged:
                pv[row * M + ai] += 1
        else:
            for row, ai in trace:
                if (row, ai) in judged:
                    pv[row * M + ai] += 1
        for row, _ in judged:
            penalised[row] |= bit
        for row, _ in trace:
            walks[row] = None

    def _known_counts(self, pv: memoryview, gamma: float, bit: int) -> tuple[dict, set, set]:
        """PRJ[episode]'s inputs under PRJE-3 and PRJE-7: ``(live, prior, irrational)`` of the trace's rows.

        ``live[row]``: the rules known there (KNOW-1 or KNOW-3) that are
        neither irrational nor of ``PL > gamma``; ``prior`` and
        ``irrational``: the trace's rules of ``PL > gamma`` and the irrational
        ones (:func:`xol.fast_paths.prj_episode_rows`).
        """
        trace, M = self._trace, self.n_actions
        nv, cv, penalised = self._nv, self._cv, self._penalised
        every = self.config.known == "actions"  # KNOW-1: every action at a met state is known; KNOW-3: N > 0
        live: dict[int, int] = {}  # known rules, neither irrational nor of PL > gamma
        for row in dict.fromkeys(r for r, _ in trace):
            b = row * M
            ns, cs = nv[b : b + M].tolist(), cv[b : b + M].tolist()
            if not penalised[row] & bit and IRRATIONAL not in cs:
                live[row] = M if every else M - ns.count(0)
            else:
                count = 0
                for k, p, c in zip(ns, pv[b : b + M].tolist(), cs):
                    if (k or every) and c != IRRATIONAL and not (p and p / k > gamma):
                        count += 1
                live[row] = count
        prior: set = set()
        irrational: set = set()
        for rule in set(trace):
            i = rule[0] * M + rule[1]
            k = nv[i]
            if cv[i] == IRRATIONAL:
                irrational.add(rule)
            elif k and pv[i] and pv[i] / k > gamma:
                prior.add(rule)
            elif not k and not every:  # an episode's rule is known even if its N were 0
                live[rule[0]] += 1
        return live, prior, irrational

    def _literal_counts(self, pv: memoryview, gamma: float, bit: int) -> tuple[dict, set, set]:
        """PRJ[episode]'s inputs under PRJE-8: ``(live, prior, irrational)`` of the trace's rows.

        ``live[row]``: the rational rules there of ``PL <= gamma``; ``prior``:
        the trace's rational rules of ``PL > gamma``; every other rule of
        the trace is passed as ``irrational`` (it keeps no state safe), so
        :func:`xol.fast_paths.prj_episode_rows` computes Fig. 2 as written.
        ``known`` plays no part: every rational rule has been selected.
        """
        trace, M = self._trace, self.n_actions
        nv, cv, penalised = self._nv, self._cv, self._penalised
        live: dict[int, int] = {}  # rational rules of PL <= gamma
        for row in dict.fromkeys(r for r, _ in trace):
            b = row * M
            cs = cv[b : b + M].tolist()
            if not penalised[row] & bit:
                live[row] = cs.count(RATIONAL)
            else:
                live[row] = sum(
                    1
                    for k, p, c in zip(nv[b : b + M].tolist(), pv[b : b + M].tolist(), cs)
                    if c == RATIONAL and not (k and p and p / k > gamma)
                )
        prior: set = set()
        irrational: set = set()
        for rule in set(trace):
            i = rule[0] * M + rule[1]
            if cv[i] != RATIONAL:
                irrational.add(rule)
            elif nv[i] and pv[i] and pv[i] / nv[i] > gamma:
                prior.add(rule)
        return live, prior, irrational

    def _learn_spec(self, outcome: Outcome, kind: Hashable | None) -> None:
        """Spec form of the end of an episode: the core functions on the tables (IPARP-2, IPARP-3)."""
        trace = self._trace
        if outcome is Outcome.REWARD:
            add_credits(self.weights, trace, self.config.reward, self.ratio)  # PS[+]
            classify_reward_episode(self.cls, trace)
            return
        # PRJ[episode], seeing the tables at the episode's states only (PRJE-3, I-4).
        rows = self._states_rows()
        n = self.n[rows]
        levels = np.divide(self.n_penalty[rows], n, out=np.zeros(n.shape), where=n > 0)
        judged = prj_episode_under(  # PRJ-6: PRJE-3, PRJE-8 or PRJE-7
            self.config.mark,
            trace,
            known_rules=known_rules_at(rows, n > 0, self.config.known),  # KNOW-1, KNOW-3
            penalty_rules=rules_where(rows, levels > self.gamma),
            irrational=rules_where(rows, self.cls[rows] == IRRATIONAL),
            rational=rules_where(rows, self.cls[rows] == RATIONAL),
        )
        for rule, k in np_increments(trace, judged, self.config.counting).items():
            self.n_penalty[rule] += k  # PL-6

    # --- penalty kinds (beyond the paper: KIND-3..KIND-8) --------------------------

    def _kind_levels(self, row: int) -> list[dict]:
        n = self.n[row].tolist()
        return [
            dict(zip(self.actions, (0.0 if k == 0 else p / k for p, k in zip(getattr(self, t)[row].tolist(), n))))
            for t in self._kind_tables
        ]

    def _policy_kinds_row(self, row: int) -> dict:
        """Spec form of the policy with kinds: :func:`xol.kinds.kinds_policy` on the row's tables (KIND-4, KIND-5)."""
        acts = self.actions
        return kinds_policy(
            acts,
            [a for a, c in zip(acts, self.cls[row].tolist()) if c == RATIONAL],
            dict(zip(acts, self.weights[row].tolist())),
            self._kind_levels(row),
            self.gammas,
            mode=self.config.selection,
        )

    def end_episode(self, outcome: Outcome | str, kind: Hashable | None = None) -> None:
        if self.kinds is not None and isinstance(outcome, str) and outcome == "penalty":
            self._np_table(kind, "KIND-3")  # a penalty names one of the kinds, checked before anything changes
        super().end_episode(outcome, kind)

    end_episode.__doc__ = Agent.end_episode.__doc__

    def _learn_kinds(self, outcome: Outcome, kind: Hashable | None) -> None:
        """Spec form of the end of an episode with kinds: PRJ[episode] for the penalty's kind alone (KIND-3).

        Only that kind's ``Np_k`` grows.  ``_learn`` (through ``_judge``) does
        the same on the views, bit for bit (KIND-8).
        """
        trace = self._trace
        if outcome is Outcome.REWARD:  # as IPARP-3
            add_credits(self.weights, trace, self.config.reward, self.ratio)
            classify_reward_episode(self.cls, trace)
            return
        table = self._np_table(kind, "KIND-3")
        kinds = self.kinds
        if kinds is None:  # only installed as _learn with kinds (inside spec_paths)
            raise AssertionError("_learn_kinds needs kinds")
        gamma = self.gammas[kinds.index(kind)]
        rows = self._states_rows()
        n = self.n[rows]
        levels = np.divide(table[rows], n, out=np.zeros(n.shape), where=n > 0)
        judged = prj_episode_under(  # PRJ-6: PRJE-3, PRJE-8 or PRJE-7
            self.config.mark,
            trace,
            known_rules=known_rules_at(rows, n > 0, self.config.known),  # KNOW-1, KNOW-3
            penalty_rules=rules_where(rows, levels > gamma),
            irrational=rules_where(rows, self.cls[rows] == IRRATIONAL),
            rational=rules_where(rows, self.cls[rows] == RATIONAL),
        )
        for rule, k in np_increments(trace, judged, self.config.counting).items():
            table[rule] += k  # PL-6, for this kind only

    def _tables(self) -> list[tuple[str, Any]]:
        if self.kinds is None:
            return super()._tables()
        named = dict(zip(self._kind_tables, (f"n_penalty[{k}]" for k in self.kinds)))
        return [(named.get(name, name), getattr(self, name)) for name in self.TABLES]

    def _derive(self) -> None:
        # Per row: whether some Np > 0 (with kinds, the mask of the kinds j with some Np_j > 0: bit 1 << j),
        # and the rational actions (an interned tuple).
        if self.kinds is None:
            self._penalised = bytearray((self.n_penalty > 0).any(axis=1).astype(np.uint8).tobytes())
        else:
            self._kind_views = tuple(getattr(self, self.VIEWS[t]) for t in self._kind_tables)
            self._kind_cuts = {}
            masks = [0] * self._capacity
            for j, t in enumerate(self._kind_tables):
                for row in np.flatnonzero((getattr(self, t) > 0).any(axis=1)).tolist():
                    masks[row] |= 1 << j
            self._penalised = masks
        self._rational = self._subsets_of(self.cls == RATIONAL)

    def _cuts(self, mask: int) -> tuple[tuple[memoryview, float], ...]:
        """``(Np_k view, gamma_k)`` of the kinds in ``mask``, most important first; made once per mask and cut."""
        cuts = self._kind_cuts.get(mask)
        if cuts is None:
            cuts = self._kind_cuts[mask] = tuple(
                (v, g) for j, (v, g) in enumerate(zip(self._kind_views, self.gammas)) if mask >> j & 1
            )
        return cuts

    def _least(self, row: int) -> tuple:
        """The actions of least PL at ``row`` (SEL-5); with kinds, of the lexicographically least level vector (KIND-5).

        Python orders tuples lexicographically and compares their floats
        exactly, so ``min`` over the vectors is KIND-5's order.
        """
        M = self.n_actions
        b = row * M
        ns = self._nv[b : b + M].tolist()
        levels: list
        if self.kinds is None:
            levels = [0.0 if k == 0 else p / k for p, k in zip(self._pv[b : b + M].tolist(), ns)]
        else:
            # Only the kinds of the row's mask: every other kind's PL is 0 for every action here, which
            # changes neither the order of the vectors nor their ties.
            columns = [
                [0.0 if k == 0 else p / k for p, k in zip(pv[b : b + M].tolist(), ns)]
                for pv, _ in self._cuts(self._penalised[row])
            ]
            levels = columns[0] if len(columns) == 1 else list(zip(*columns)) if columns else [()] * M
        lowest = min(levels)
        return self._subset(tuple(i for i, v in enumerate(levels) if v == lowest))

    def _kind_vectors(self, row: int) -> list[tuple[float, ...]] | None:
        """Each action's level vector ``(PL_k1, ..., PL_km)`` at ``row``, or None if every ``Np_k`` there is 0 (KIND-5).

        The levels are the floats ``Np_k / N`` of ``_kind_levels``, 0 while ``N = 0`` (PL-1).
        """
        counts = [getattr(self, t)[row].tolist() for t in self._kind_tables]
        if not any(map(any, counts)):
            return None
        return [tuple(0.0 if k == 0 else c[i] / k for c in counts) for i, k in enumerate(self.n[row].tolist())]

    def _kinds_kept(self, b: int, cand: tuple, cuts: tuple) -> list[int]:
        """The actions of ``cand`` that are no penalty rule for any of ``cuts`` at the row of view item ``b`` (KIND-4).

        ``cuts`` is ``_cuts(mask)`` of the row's mask: the other kinds have no ``Np_k > 0`` here.
        """
        nv = self._nv
        kept = []
        for i in cand:
            k = nv[b + i]
            if k:
                for pv, gamma in cuts:
                    p = pv[b + i]
                    if p and p / k > gamma:
                        break
                else:
                    kept.append(i)
            else:  # never selected: every PL_k is 0
                kept.append(i)
        return kept
