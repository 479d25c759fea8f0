"""Deliberately wrong implementations: the suite must fail every one.

Each mutant is the reference adapter with one bug: a core function replaced
(:func:`core_mutant`) or a learner subclassed (:func:`learner_mutant`).
``tests/conformance/test_mutants.py`` runs the whole suite in-process
against each and names any mutant the suite lets through; the score is
``killed / len(MUTANTS)``.  A mutant is also usable from the command line:
``xol conform --python tests.conformance.mutants:<name>``.
"""

from __future__ import annotations

import dataclasses
import math
from collections import defaultdict
from collections.abc import Callable
from contextlib import ExitStack
from dataclasses import dataclass
from fractions import Fraction
from unittest import mock

import numpy as np

import xol
from xol.agent import Outcome
from xol.conformance import encoding, operations
from xol.conformance.adapter import ReferenceAdapter
from xol.conformance.learner_families import _maker, reference_learners
from xol.conformance.operations import reference_core, sample_walk
from xol.kinds import kinds_policy
from xol.parp import LEVEL_READINGS, point_level, wilson_upper
from xol.tables import IRRATIONAL, RATIONAL, rules_where

__all__ = ["Mutant", "MUTANTS", "BEYOND_MUTANTS"]


@dataclass(frozen=True)
class Mutant:
    """A named bug and the factory of the adapter that has it.

    ``killers``, when given, are the vectors (ids, or id prefixes ending in
    ``-``) written to catch this bug: the suite must catch it by a wrong
    answer in one of them, and in no other required vector, which shows
    that the suite did not catch it before they were added.
    """

    name: str
    bug: str
    factory: Callable[[], ReferenceAdapter]
    killers: tuple[str, ...] = ()


def core_mutant(**replacements) -> Callable[[], ReferenceAdapter]:
    """A factory of the reference adapter with some core functions replaced."""

    def factory() -> ReferenceAdapter:
        core = reference_core()
        for name, fn in replacements.items():
            setattr(core, name, fn)
        return ReferenceAdapter(core=core, name="mutant")

    return factory


def learner_mutant(name: str, cls) -> Callable[[], ReferenceAdapter]:
    """A factory of the reference adapter whose learner ``name`` is ``cls``."""

    def factory() -> ReferenceAdapter:
        return ReferenceAdapter(learners={**reference_learners(), name: _maker(cls)}, name="mutant")

    return factory


# --- detours and rationality ----------------------------------------------------


def _path_first_occurrence(episode):
    """DET-1/DET-2 with the first occurrence of each state instead of the last."""
    states = [s for s, _ in episode]
    first = {}
    for i, s in enumerate(states):
        first.setdefault(s, i)
    path = [first[states[0]]]
    while path[-1] != len(states) - 1:
        nxt = path[-1] + 1
        path.append(max(first[states[nxt]], nxt))  # never step back, so it ends
    return path


def _detours_closed(episode):
    """Detours as closed ranges ``(i, j - 1)`` instead of half-open ``(i, j)``."""
    return [(i, j - 1) for i, j in xol.detours(episode)]


def _rational_all_rules(episode):
    """Every rule of the episode rational, detours included."""
    return frozenset(xol.check_episode(episode))


def _classify_with_penalty_episodes(pairs):
    """Rational rules taken from penalty-ended episodes too (RAT-5 broken)."""
    return xol.classify([e for e, _ in pairs])


def _classify_last_episode_only(pairs):
    """Only the last reward-ended episode counts: rational does not stay rational (RAT-2)."""
    rewarded = [e for e, o in pairs if o == "reward"]
    return xol.classify(rewarded[-1:])


# --- PRJ ------------------------------------------------------------------------


def _prj_ignoring_irrational(transitions, penalized, irrational=frozenset()):
    """A state marked only when all its rules are penalty rules: irrational ones count as live."""
    T = {r: set(s) for r, s in transitions.items()} | {r: set(transitions.get(r, ())) for r in irrational}
    return xol.prj(T, penalized, frozenset())


def _prj_all_successors(transitions, penalized, irrational=frozenset()):
    """A rule marked only when *all* its successors are penalty states (PEN-1 says any)."""
    penalized, irrational = frozenset(penalized), frozenset(irrational)
    known = set(transitions) | penalized | irrational
    rules: set = set()
    while True:
        states = _penalty_states(known, rules, irrational)
        new = set(penalized) | {r for r in known if transitions.get(r) and all(s in states for s in transitions[r])}
        if new == rules:
            return xol.Judgment(frozenset(rules), frozenset(states))
        rules = new


def _penalty_states(known, penalty, irrational):
    at = defaultdict(list)
    for r in known:
        at[r[0]].append(r)
    return {s for s, rs in at.items() if all(r in penalty or r in irrational for r in rs)}


def _prj_unknown_states_penal(transitions, penalized, irrational=frozenset()):
    """A state with no known rule taken for a penalty state (PEN-3 broken)."""
    known_states = {r[0] for r in set(transitions) | set(penalized) | set(irrational)}
    fakes = {(s, "__none__") for succ in transitions.values() for s in succ if s not in known_states}
    j = xol.prj({**transitions, **{f: () for f in fakes}}, penalized, set(irrational) | fakes)
    return xol.Judgment(j.rules - fakes, j.states)


def _prj_episode_ignoring_known(episode, known_rules, penalty_rules=frozenset(), irrational=frozenset()):
    """PRJ[episode] that ignores the agent's known rules (PRJE-3 broken)."""
    ep = set(episode)
    return xol.prj_episode(episode, ep, set(penalty_rules) & ep, set(irrational) & ep)


def _prj_episode_keeps_prior(episode, known_rules, penalty_rules=frozenset(), irrational=frozenset()):
    """PRJ[episode] that also returns the prior penalty rules of the episode (PRJE-4 broken)."""
    judged = xol.prj_episode(episode, known_rules, penalty_rules, irrational)
    return judged | (frozenset(penalty_rules) & frozenset(episode))


# --- penalty level and selection ----------------------------------------------------


def _is_penalty_rule_ge(level, gamma):
    """PL >= gamma instead of PL > gamma (PL-3)."""
    return float(level) >= xol.check_gamma(gamma)


def _penalty_level_unselected_one(n_penalty, n_selected):
    """A rule never selected given PL 1 instead of 0 (PL-1)."""
    return 1.0 if n_selected == 0 else xol.penalty_level(n_penalty, n_selected)


def _np_increments_once(episode, judged, counting="selections"):
    """Np grows by one per judged rule whatever the counting (PL-6 broken)."""
    return xol.np_increments(episode, judged, "once")


def _policy_roulette_all(actions, rational, penalty, weights, levels, *, mode="ps"):
    """Roulette over every action's weight instead of the candidates' (SEL-3)."""
    cand = [a for a in actions if a in rational and a not in penalty]
    if cand and mode == "ps" and math.fsum(weights.get(a, 0.0) for a in actions) > 0:
        return xol.roulette({a: weights.get(a, 0.0) for a in actions})
    return xol.penalty_avoiding_policy(actions, rational, penalty, weights, levels, mode=mode)


def _policy_ties_first(actions, rational, penalty, weights, levels, *, mode="ps"):
    """Ties of least PL broken by the first action instead of uniformly (SEL-5)."""
    dist = xol.penalty_avoiding_policy(actions, rational, penalty, weights, levels, mode=mode)
    if any(a in rational and a not in penalty for a in actions):
        return dist
    first = next(a for a in actions if dist[a] > 0)
    return {a: (1.0 if a == first else 0.0) for a in actions}


def _policy_unclassified_candidates(actions, rational, penalty, weights, levels, *, mode="ps"):
    """Every non-penalty rule a candidate, rational or not (SEL-2)."""
    return xol.penalty_avoiding_policy(actions, set(actions), penalty, weights, levels, mode=mode)


def _policy_zero_weights_to_levels(actions, rational, penalty, weights, levels, *, mode="ps"):
    """Candidates whose weights are all 0 ignored: selection falls to the levels (SEL-3)."""
    cand = [a for a in actions if a in rational and a not in penalty]
    if cand and mode == "ps" and all(weights.get(a, 0.0) == 0 for a in cand):
        return xol.penalty_avoiding_policy(actions, set(), set(), {}, levels)
    return xol.penalty_avoiding_policy(actions, rational, penalty, weights, levels, mode=mode)


def _sample_walk_le(distribution, u):
    """The SEL-7 walk with ``u <= cumulative`` instead of ``<``."""
    cumulative, last = 0.0, None
    for a, p in distribution.items():
        if p <= 0.0:
            continue
        cumulative += p
        last = a
        if u <= cumulative:
            return a
    return last if last is not None else sample_walk(distribution, u)


# --- Profit Sharing ------------------------------------------------------------------


def _ps_credits_off_by_one(length, reward, ratio):
    """Every credit one step too far from the end: ``R * ratio ** (W - i)``."""
    return [c * ratio for c in xol.ps_credits(length, reward, ratio)]


def _satisfies_rationality_le(credits, n_competing):
    """PS-3 with ``<=`` instead of ``<``."""
    from fractions import Fraction

    f = [Fraction(c) for c in reversed(list(credits))]
    return all(n_competing * sum(f[i:]) <= f[i - 1] for i in range(1, len(f)))


def _reinforce_once(weights, episode, reward, ratio):
    """A rule that occurs twice reinforced once, at its last position (PS-5)."""
    rules = list(episode)
    credits = xol.ps_credits(len(rules), reward, ratio)
    new = dict(weights)
    for r, c in {r: c for r, c in zip(rules, credits)}.items():
        new[r] = new.get(r, 0.0) + c
    return new


# --- misreadings found by an outside implementer (issue 15) ---------------------------


def _prj_string_one_is_integer_one(transitions, penalized, irrational=frozenset()):
    """PRJ keying states by their text, so the string "1" and the integer 1 are one state (VEC-8)."""

    def key(rule):
        return (str(rule[0]), rule[1])

    j = xol.prj(
        {key(r): frozenset(str(s) for s in succ) for r, succ in transitions.items()},
        {key(r) for r in penalized},
        {key(r) for r in irrational},
    )
    known = set(transitions) | set(penalized) | set(irrational)
    states = {r[0] for r in known} | {s for succ in transitions.values() for s in succ}
    return xol.Judgment(
        frozenset(r for r in known if key(r) in j.rules), frozenset(s for s in states if str(s) in j.states)
    )


def _prj_irrational_not_known(transitions, penalized, irrational=frozenset()):
    """PRJ whose known rules are the transitions and penalized rules only.

    An irrational rule elsewhere is unknown (PRJ-3).
    """
    known = set(transitions) | set(penalized)
    return xol.prj(transitions, penalized, frozenset(irrational) & known)


def _penalty_level_times_reciprocal(n_penalty, n_selected):
    """``PL = Np * (1 / N)`` instead of ``Np / N``: two roundings, not one (PL-1)."""
    level = xol.penalty_level(n_penalty, n_selected)
    return level if n_selected == 0 else n_penalty * (1 / n_selected)


def _np_with_zero_entries(episode, judged, counting="selections"):
    """The ``np`` map listing every rule of the episode, the unjudged ones with 0 (VEC-18)."""
    increments = xol.np_increments(episode, judged, counting)
    return {**{r: 0 for r in episode}, **increments}


def _policy_levels_with_tolerance(actions, rational, penalty, weights, levels, *, mode="ps"):
    """Least penalty levels compared within 1e-9 instead of exactly (SEL-5)."""
    if not actions or any(a in rational and a not in penalty for a in actions):
        return xol.penalty_avoiding_policy(actions, rational, penalty, weights, levels, mode=mode)
    least = min(levels.get(a, 0.0) for a in actions)
    tied = [a for a in actions if levels.get(a, 0.0) - least <= 1e-9]
    return {a: (1 / len(tied) if a in tied else 0.0) for a in actions}


def _sample_walk_last_action(distribution, u):
    """The SEL-7 walk returning the last action, of probability 0 or not, when ``u`` is past the total."""
    cumulative = 0.0
    for a, p in distribution.items():
        if p <= 0.0:
            continue
        cumulative += p
        if u < cumulative:
            return a
    return list(distribution)[-1]


def _satisfies_rationality_float(credits, n_competing):
    """PS-3 with a float running sum instead of exact arithmetic (I-6)."""
    f = list(reversed(list(credits)))
    suffix = 0.0
    for i in range(len(f) - 1, 0, -1):
        suffix += f[i]
        if not n_competing * suffix < f[i - 1]:
            return False
    return True


def _satisfies_rationality_reversed(credits, n_competing):
    """PS-3 reading the credits as counted from the end already: the first element taken for ``f_0``."""
    f = [Fraction(c) for c in credits]
    return all(n_competing * sum(f[i:]) < f[i - 1] for i in range(1, len(f)))


def _prj_episode_reading(episode, known_rules, penalty_rules, irrational, *, positions="all"):
    """PRJE-1..PRJE-3 to a fixpoint; ``positions="last"`` looks only at a rule's last position."""
    rules = list(xol.check_episode(episode))
    prior, irr = set(penalty_rules), set(irrational)
    known = set(known_rules) | prior | irr | set(rules)
    last_at = {r: i for i, r in enumerate(rules)}
    judged: set = set()
    while True:
        states = _penalty_states(known, judged | prior, irr)
        at = range(len(rules) - 1) if positions == "all" else [i for r, i in last_at.items() if i < len(rules) - 1]
        new = {rules[-1]} | {rules[i] for i in at if rules[i + 1][0] in states}
        if new == judged:
            return frozenset(judged)
        judged = new


def _prj_episode_ignores_prior(episode, known_rules, penalty_rules=frozenset(), irrational=frozenset()):
    """PRJ[episode] blind to the rules that are penalty rules already (PRJE-3)."""
    return xol.prj_episode(episode, known_rules, frozenset(), irrational)


def _prj_episode_ignores_irrational(episode, known_rules, penalty_rules=frozenset(), irrational=frozenset()):
    """PRJ[episode] blind to the irrational flags (PRJE-3)."""
    return xol.prj_episode(episode, known_rules, penalty_rules, frozenset())


def _prj_episode_last_position(episode, known_rules, penalty_rules=frozenset(), irrational=frozenset()):
    """PRJ[episode] judging a repeated rule by the state after its last position only (PRJE-2 says any)."""
    return _prj_episode_reading(episode, known_rules, penalty_rules, irrational, positions="last")


def _lax_atom(value, path):
    """A state or action accepted whatever its JSON type (VEC-8 broken)."""
    return tuple(value) if isinstance(value, list) else value


class _IntegralFloatsRejected(ReferenceAdapter):
    """The reference adapter taking ``2.0`` for a fraction, as the reference once did (VEC-17)."""

    def handle(self, message):
        with ExitStack() as stack:
            for module in (encoding, operations):
                stack.enter_context(mock.patch.object(module, "whole", lambda value: value))
            return super().handle(message)


class _LaxStates(ReferenceAdapter):
    """The reference adapter accepting booleans and floats as states and actions (VEC-8)."""

    def handle(self, message):
        with ExitStack() as stack:
            for module in (encoding, operations):
                stack.enter_context(mock.patch.object(module, "decode_atom", _lax_atom))
            return super().handle(message)


# --- learners ------------------------------------------------------------------------


class _KeepsEpisodeAfterPenalty(xol.ImprovedPARP):
    """Improved PARP that does not clear the episode after a penalty (EPI-3)."""

    def end_episode(self, outcome, kind=None):
        trace = list(self._trace)
        super().end_episode(outcome, kind)
        if outcome == "penalty":
            self._trace = trace


class _UnclassifiedAsIrrational(xol.ImprovedPARP):
    """Improved PARP whose PRJ[episode] counts unclassified rules as irrational (PEN-4, I-3)."""

    def _learn(self, outcome, kind):
        if outcome is Outcome.REWARD:
            return super()._learn(outcome, kind)
        trace = self._trace
        rows = self._states_rows()
        n = self.n[rows]
        levels = np.divide(self.n_penalty[rows], n, out=np.zeros(n.shape), where=n > 0)
        judged = xol.prj_episode(
            trace,
            known_rules=rules_where(rows, n > 0),
            penalty_rules=rules_where(rows, levels > self.gamma),
            irrational=rules_where(rows, (self.cls[rows] != RATIONAL) & (n > 0)),
        )
        for rule, k in xol.np_increments(trace, judged, self.config.counting).items():
            self.n_penalty[rule] += k


class _PenaltyCountsSelectionsOnce(xol.ImprovedPARP):
    """Improved PARP whose N counts a rule once per episode, not per selection (PL-5)."""

    def _record(self, row, ai):
        if (row, ai) not in self._trace:
            self.n[row, ai] += 1


class _NoIrrationalFlag(xol.ImprovedPARP):
    """Improved PARP that never marks a rule irrational after a reward (RAT-3)."""

    def _learn(self, outcome, kind):
        super()._learn(outcome, kind)
        self.cls[self.cls == IRRATIONAL] = 0


class _ParpWilsonUpper(xol.PARP):
    """PARP with the old reading of L-3: the Wilson upper bound, untried rules at 1 (PARP-4)."""

    def _distribution(self, row):
        acts = self.actions
        return xol.penalty_avoiding_policy(
            acts,
            [a for a, c in zip(acts, self.cls[row].tolist()) if c == RATIONAL],
            [a for ai, a in enumerate(acts) if (row, ai) in self.penalty_rules],
            dict(zip(acts, self.weights[row].tolist())),
            {a: wilson_upper(*self.penalty_counts(row, ai), self.z) for ai, a in enumerate(acts)},
            mode=self.config.selection,
        )


class _ParpNeverUnmarks(xol.PARP):
    """PARP that keeps a mark when a penalty state gains a live rule (PARP-2, PARP-6)."""

    def _revisit(self, seeds):
        pass


class _ProfitSharingLearnsFromPenalty(xol.ProfitSharing):
    """Profit Sharing that reinforces penalty-ended episodes as if rewarded (PSL-3)."""

    def _learn(self, outcome, kind):
        super()._learn(Outcome.REWARD, kind)


class _QLearningUpdatesAtTheEnd(xol.QLearning):
    """Q-learning that makes QL-2's step updates only when the episode ends, not at the next selection."""

    def _record(self, row, ai):
        pass  # no update now

    def _learn(self, outcome, kind):
        cfg = self.config
        for prev, (row, _) in zip(self._trace, self._trace[1:]):
            target = cfg.step_reward + cfg.discount * float(self.q[row].max())
            self.q[prev] += cfg.alpha * (target - self.q[prev])
        super()._learn(outcome, kind)


# --- issue 30: the state marks, the refusals MUST clauses ask for, learner corners -----------


def config_mutant(learner: str, rewrite: Callable[[dict], dict]) -> Callable[[], ReferenceAdapter]:
    """A factory of the reference adapter whose learner ``learner`` reads its ``config`` through ``rewrite``."""

    def factory() -> ReferenceAdapter:
        learners = reference_learners()
        make = learners[learner]
        learners[learner] = lambda actions, config: make(actions, rewrite(dict(config)))
        return ReferenceAdapter(learners=learners, name="mutant")

    return factory


def _mark_as(mapping: dict) -> Callable[[dict], dict]:
    """A config rewrite that reads the mark ``m`` as ``mapping.get(m, m)``."""
    return lambda config: {**config, "mark": mapping.get(config.get("mark", "s2.1"), config.get("mark", "s2.1"))}


def _default_if_unknown(field: str, names: tuple, default: str) -> Callable[[dict], dict]:
    """A config rewrite that takes a value of ``field`` outside ``names`` for ``default``, refusing nothing."""
    return lambda config: {**config, field: default} if field in config and config[field] not in names else config


def _level_point_when_absent(config: dict) -> dict:
    """A config rewrite that reads a PARP config without ``level`` as ``"point"``, the default before L-3 (PARP-4b)."""
    return {"level": "point", **config}


def _drop_unknown_fields(learner: str) -> Callable[[dict], dict]:
    """A config rewrite that drops the fields ``learner`` does not have instead of refusing them (AG-9b)."""
    cls = next(e.cls for e in xol.LEARNERS.values() if e.cls.__name__ == learner)
    have = {f.name for f in dataclasses.fields(cls.Config)}
    return lambda config: {k: v for k, v in config.items() if k in have}


def _prj_literal_as_s2_1(transitions, penalized, irrational=frozenset(), rational=frozenset()):
    """Fig. 2 as written computed as s2.1: the rational rules ignored (PRJ-8)."""
    return xol.prj({**{r: () for r in rational}, **transitions}, penalized, irrational)


def _prj_literal_any_rational(transitions, penalized, irrational=frozenset(), rational=frozenset()):
    """Fig. 2's first clause read as "no rational rule at all": a state with a rational rule, marked or not, is safe."""
    rational, irrational = frozenset(rational), frozenset(irrational)
    known = set(transitions) | set(penalized) | irrational | rational
    safe = {r[0] for r in rational}
    fakes = {(s, "__rational__") for s in safe}  # one live rule at each state with a rational rule
    dead = {r for r in known if r not in rational}
    j = xol.prj({**{r: () for r in known}, **transitions, **{f: () for f in fakes}}, penalized, dead)
    return xol.Judgment(j.rules - fakes, j.states)


def _prj_literal_drops_overlap(transitions, penalized, irrational=frozenset(), rational=frozenset()):
    """A rule given as rational and irrational taken for irrational, not refused (PRJ-8)."""
    return xol.prj_literal(transitions, penalized, irrational, frozenset(rational) - frozenset(irrational))


def _prj_closed_ignores_rewarded(transitions, penalized, irrational=frozenset(), rewarded=frozenset()):
    """Fig. 2's second clause with a rewarded rule taken for closed: rewarded ignored (PRJ-7)."""
    T = {**{r: () for r in rewarded}, **transitions}
    return xol.prj_closed(T, penalized, irrational, frozenset())


def _prj_episode_closed_as_s2_1(episode, known_rules, penalty_rules=frozenset(), irrational=frozenset()):
    """PRJ[episode] under fig2-closed judging with PRJE-3's state mark (PRJE-7)."""
    return xol.prj_episode(episode, known_rules, penalty_rules, irrational)


def _prj_episode_literal_as_s2_1(episode, known_rules, penalty_rules=frozenset(), irrational=frozenset(), rational=()):
    """PRJ[episode] under fig2-literal judging with PRJE-3's state mark, the rational rules ignored (PRJE-8)."""
    return xol.prj_episode(episode, set(known_rules) | set(rational), penalty_rules, irrational)


class _MarkUnchecked(ReferenceAdapter):
    """The reference adapter taking a mark of no known name for "s2.1" (PRJ-6)."""

    def handle(self, message):
        lax = lambda mark: mark if mark in xol.marks.PRJ_MARKS else "s2.1"  # noqa: E731
        with mock.patch.object(operations, "check_mark", lax):
            return super().handle(message)


def _np_counting_unchecked(episode, judged, counting="selections"):
    """A counting of no known name taken for "selections" (PL-7)."""
    return xol.np_increments(episode, judged, counting if counting in ("selections", "once") else "selections")


def _np_judged_outside_dropped(episode, judged, counting="selections"):
    """A judged rule outside the episode dropped instead of refused (PL-6)."""
    return xol.np_increments(episode, set(judged) & set(episode), counting)


def _rationality_competing_floored(credits, n_competing):
    """A fractional or negative number of competing rules rounded into range, not refused (PS-3)."""
    return xol.satisfies_rationality(credits, max(0, int(n_competing)))


def _policy_mode_unchecked(actions, rational, penalty, weights, levels, *, mode="ps"):
    """A selection mode of no known name taken for "ps" (SEL-4)."""
    mode = mode if mode in ("ps", "rpm") else "ps"
    return xol.penalty_avoiding_policy(actions, rational, penalty, weights, levels, mode=mode)


class _RpmFallbackSkipsIrrational(xol.RPM):
    """RPM whose fallback (RPM-2) leaves the irrational rules out, uniform over the others when there are any."""

    def _distribution(self, row):
        classes = self.cls[row].tolist()
        if RATIONAL in classes:
            return super()._distribution(row)
        others = [a for a, c in zip(self.actions, classes) if c != IRRATIONAL]
        if not others:
            return super()._distribution(row)
        return {a: (1 / len(others) if a in others else 0.0) for a in self.actions}


class _ParpRewardedClosed(xol.PARP):
    """PARP under fig2-closed passing no rewarded rules to prj_closed: a rewarded rule taken for closed (PRJ-7)."""

    def rewarded_rules(self):
        return set()


class _ParpUntriedClosed(xol.PARP):
    """PARP under fig2-closed taking its never-selected known rules for closed (KNOW-2)."""

    def untried_rules(self):
        return set()


class _RejectedEndClearsEpisode(xol.ImprovedPARP):
    """Improved PARP with kinds that drops the episode under way when it refuses a penalty's kind (KIND-3)."""

    def end_episode(self, outcome, kind=None):
        try:
            super().end_episode(outcome, kind)
        except xol.SpecError:
            self._trace.clear()
            raise


def _kinds_know_selected(config: dict) -> dict:
    """KIND-3 read to the letter: with kinds, the known rules those of N > 0 whatever ``known`` says (B-1)."""
    return {**config, "known": "selected"} if config.get("kinds") else config


class _SetGammaWithoutGammaAccepted(ReferenceAdapter):
    """The reference adapter answering a set_gamma to a learner without gamma with an empty result (PROTO-13)."""

    def handle(self, message):
        agent = self.agents.get(message.get("agent")) if message.get("cmd") == "set_gamma" else None
        if agent is not None and not hasattr(agent, "set_gamma"):
            return {"seq": message.get("seq", 0), "result": {}}
        return super().handle(message)


# --- penalty kinds and set_gamma (the optional family beyond, spec/beyond.md) -------------


class _KindsOrderReversed(xol.ImprovedPARP):
    """Improved PARP whose fallback compares the level vectors least important kind first (KIND-5)."""

    def _policy_kinds_row(self, row):
        acts = self.actions
        return kinds_policy(
            acts,
            [a for a, c in zip(acts, self.cls[row].tolist()) if c == RATIONAL],
            dict(zip(acts, self.weights[row].tolist())),
            self._kind_levels(row)[::-1],
            self.gammas[::-1],
            mode=self.config.selection,
        )


class _NpGrownForEveryKind(xol.ImprovedPARP):
    """Improved PARP that grows every kind's Np by a penalty's judgment, not only its kind's (KIND-3)."""

    def _learn_kinds(self, outcome, kind):
        if outcome is not Outcome.PENALTY:
            return super()._learn_kinds(outcome, kind)
        table = self._np_table(kind, "KIND-3")
        before = table.copy()
        super()._learn_kinds(outcome, kind)
        for name in self._kind_tables:
            other = getattr(self, name)
            if other is not table:
                other += table - before


class _SetGammaResetsCounts(xol.ImprovedPARP):
    """Improved PARP whose set_gamma also zeroes N and every Np (GAM-2)."""

    def set_gamma(self, gamma):
        super().set_gamma(gamma)
        for name in ("n", *getattr(self, "_kind_tables", ("n_penalty",))):
            getattr(self, name)[...] = 0
        self.tables_changed()


class _OneCutForAllKinds(xol.ImprovedPARP):
    """Improved PARP that cuts every kind at the most important kind's gamma (KIND-2, KIND-4)."""

    def _set_cut(self, gamma):
        super()._set_cut(gamma)
        if self.kinds is not None:
            self.gammas = (self.gammas[0],) * len(self.kinds)
            self.gamma = dict(zip(self.kinds, self.gammas))


class _KnownSelectedEpisodeOnly(xol.ImprovedPARP):
    """Improved PARP under ``known="selected"`` knowing only this episode's rules, not every rule of N > 0 (KNOW-3a)."""

    def _known_counts(self, pv, gamma, bit):
        live, prior, irrational = super()._known_counts(pv, gamma, bit)
        if self.config.known != "selected":
            return live, prior, irrational
        live = dict.fromkeys(live, 0)
        for rule in set(self._trace):
            if rule not in prior and rule not in irrational:
                live[rule[0]] += 1
        return live, prior, irrational


class _ParpPointUnderWilsonLower(xol.PARP):
    """PARP comparing ``k/n`` whatever its ``level`` says: ``"wilson-lower"`` read as ``"point"`` (PARP-4b)."""

    def penalty_level(self, row, ai):
        return point_level(*self.penalty_counts(row, ai))


MUTANTS: list[Mutant] = [
    Mutant(
        "detour_first_occurrence",
        "the detour walk jumps to the first occurrence instead of the last",
        core_mutant(detour_free_path=_path_first_occurrence),
    ),
    Mutant("detours_closed_ranges", "detours reported as closed ranges", core_mutant(detours=_detours_closed)),
    Mutant("rational_all_rules", "every rule of an episode rational", core_mutant(rational_rules=_rational_all_rules)),
    Mutant(
        "rational_from_penalty_episodes",
        "rational rules taken from penalty episodes",
        core_mutant(classify_outcomes=_classify_with_penalty_episodes),
    ),
    Mutant(
        "classify_last_episode_only",
        "rationality forgotten between episodes",
        core_mutant(classify_outcomes=_classify_last_episode_only),
    ),
    Mutant(
        "prj_ignores_irrational",
        "PRJ marks a state only when all its rules are penalty rules, ignoring irrational ones",
        core_mutant(prj=_prj_ignoring_irrational),
    ),
    Mutant(
        "prj_all_successors",
        "a rule marked only when all its successors are penalty states",
        core_mutant(prj=_prj_all_successors),
    ),
    Mutant(
        "prj_unknown_state_penal",
        "a state with no known rule counted as a penalty state",
        core_mutant(prj=_prj_unknown_states_penal),
    ),
    Mutant(
        "prj_episode_ignores_known",
        "PRJ[episode] ignoring the agent's known rules",
        core_mutant(prj_episode=_prj_episode_ignoring_known),
    ),
    Mutant(
        "prj_episode_keeps_prior",
        "PRJ[episode] returns prior penalty rules it did not judge",
        core_mutant(prj_episode=_prj_episode_keeps_prior),
    ),
    Mutant("pl_ge_gamma", "PL >= gamma instead of >", core_mutant(is_penalty_rule=_is_penalty_rule_ge)),
    Mutant(
        "unselected_pl_one", "unselected rules given PL 1", core_mutant(penalty_level=_penalty_level_unselected_one)
    ),
    Mutant(
        "np_once",
        "Np grows by one per judged rule instead of by its selections",
        core_mutant(np_increments=_np_increments_once),
    ),
    Mutant(
        "roulette_all_rules",
        "roulette over all rules instead of the candidates",
        core_mutant(penalty_avoiding_policy=_policy_roulette_all),
    ),
    Mutant(
        "ties_first_action",
        "ties broken by first action instead of uniformly",
        core_mutant(penalty_avoiding_policy=_policy_ties_first),
    ),
    Mutant(
        "unclassified_candidates",
        "unclassified and irrational rules taken as candidates",
        core_mutant(penalty_avoiding_policy=_policy_unclassified_candidates),
    ),
    Mutant(
        "zero_weights_to_levels",
        "candidates of weight 0 ignored",
        core_mutant(penalty_avoiding_policy=_policy_zero_weights_to_levels),
    ),
    Mutant("sample_walk_le", "the sampling walk compares u <= cumulative", core_mutant(sample_walk=_sample_walk_le)),
    Mutant("ps_credit_off_by_one", "a PS credit off by one step", core_mutant(ps_credits=_ps_credits_off_by_one)),
    Mutant(
        "rationality_le",
        "the PS rationality condition with <=",
        core_mutant(satisfies_rationality=_satisfies_rationality_le),
    ),
    Mutant("reinforce_once", "a repeated rule reinforced once", core_mutant(reinforce=_reinforce_once)),
    Mutant(
        "episode_kept_after_penalty",
        "the episode not cleared after a penalty",
        learner_mutant("ImprovedPARP", _KeepsEpisodeAfterPenalty),
    ),
    Mutant(
        "unclassified_as_irrational",
        "unclassified rules counted as irrational (in Improved PARP's PRJ[episode])",
        learner_mutant("ImprovedPARP", _UnclassifiedAsIrrational),
    ),
    Mutant(
        "n_once_per_episode",
        "N counted once per episode instead of per selection",
        learner_mutant("ImprovedPARP", _PenaltyCountsSelectionsOnce),
    ),
    Mutant(
        "parp_wilson_upper",
        "PARP's level the Wilson upper bound with untried rules at 1 (the old L-3)",
        learner_mutant("PARP", _ParpWilsonUpper),
    ),
    Mutant(
        "parp_never_unmarks",
        "PARP keeps its marks when a penalty state gains a live rule",
        learner_mutant("PARP", _ParpNeverUnmarks),
    ),
    Mutant(
        "ps_learns_from_penalty",
        "Profit Sharing reinforced by penalty-ended episodes too",
        learner_mutant("ProfitSharing", _ProfitSharingLearnsFromPenalty),
    ),
    Mutant(
        "q_updates_at_episode_end",
        "Q-learning's step updates (QL-2) deferred to the end of the episode",
        learner_mutant("QLearning", _QLearningUpdatesAtTheEnd),
    ),
    Mutant(
        "no_irrational_flag",
        "Improved PARP forgets which rules are irrational",
        learner_mutant("ImprovedPARP", _NoIrrationalFlag),
    ),
    # issue 15: the misreadings that survived version 1 of the suite, and their kin
    Mutant(
        "prj_string_one_is_integer_one",
        'PRJ conflates the string "1" with the integer 1',
        core_mutant(prj=_prj_string_one_is_integer_one),
    ),
    Mutant(
        "prj_irrational_not_known",
        "PRJ does not count an irrational rule outside transitions as known",
        core_mutant(prj=_prj_irrational_not_known),
    ),
    Mutant(
        "level_times_reciprocal",
        "PL = Np * (1/N) instead of Np / N",
        core_mutant(penalty_level=_penalty_level_times_reciprocal),
    ),
    Mutant("integral_floats_rejected", "whole numbers written 2.0 rejected as fractional", _IntegralFloatsRejected),
    Mutant(
        "np_zero_entries", "the np map lists unjudged rules with 0", core_mutant(np_increments=_np_with_zero_entries)
    ),
    Mutant(
        "levels_with_tolerance",
        "near-equal least penalty levels tied within 1e-9",
        core_mutant(penalty_avoiding_policy=_policy_levels_with_tolerance),
    ),
    Mutant(
        "sample_past_total_last_action",
        "u past the total returns the last action even of probability 0",
        core_mutant(sample_walk=_sample_walk_last_action),
    ),
    Mutant(
        "rationality_float_sum",
        "the PS rationality test summed in floats",
        core_mutant(satisfies_rationality=_satisfies_rationality_float),
    ),
    Mutant(
        "rationality_credits_reversed",
        "the credits of the rationality test read from the end",
        core_mutant(satisfies_rationality=_satisfies_rationality_reversed),
    ),
    Mutant(
        "prj_episode_ignores_prior",
        "PRJ[episode] ignores the current penalty rules",
        core_mutant(prj_episode=_prj_episode_ignores_prior),
    ),
    Mutant(
        "prj_episode_ignores_irrational",
        "PRJ[episode] ignores the irrational flags",
        core_mutant(prj_episode=_prj_episode_ignores_irrational),
    ),
    Mutant(
        "prj_episode_last_position",
        "PRJ[episode] judges a repeated rule at its last position only",
        core_mutant(prj_episode=_prj_episode_last_position),
    ),
    Mutant("lax_states", "booleans and floats accepted as states and actions", _LaxStates),
    # the optional family beyond (spec/beyond.md): penalty kinds and set_gamma
    Mutant(
        "kinds_order_reversed",
        "the lexicographic fallback compares the least important kind first",
        learner_mutant("ImprovedPARP", _KindsOrderReversed),
    ),
    Mutant(
        "np_grown_for_every_kind",
        "a penalty's judgment grows Np of every kind, not only of the episode's kind",
        learner_mutant("ImprovedPARP", _NpGrownForEveryKind),
    ),
    Mutant(
        "set_gamma_resets_counts",
        "set_gamma zeroes N and Np",
        learner_mutant("ImprovedPARP", _SetGammaResetsCounts),
    ),
    Mutant(
        "one_cut_for_all_kinds",
        "every kind cut at the most important kind's gamma, the per-kind cuts ignored",
        learner_mutant("ImprovedPARP", _OneCutForAllKinds),
    ),
    # issue 30: the state marks through the core operations and the learners
    Mutant(
        "prj_literal_as_s2_1",
        "PRJ under fig2-literal computed under s2.1",
        core_mutant(prj_literal=_prj_literal_as_s2_1),
        ("prj/three-marks-fig2-literal", "prj/fig2-literal-", "prj/rational-and-irrational"),
    ),
    Mutant(
        "prj_literal_any_rational",
        'Fig. 2 as written read as "no rational rule at all"',
        core_mutant(prj_literal=_prj_literal_any_rational),
        ("prj/fig2-literal-", "prj/three-marks-fig2-literal", "prj/rational-and-irrational"),
    ),
    Mutant(
        "prj_literal_overlap_accepted",
        "a rule both rational and irrational taken for irrational, not refused",
        core_mutant(prj_literal=_prj_literal_drops_overlap),
        ("prj/rational-and-irrational",),
    ),
    Mutant(
        "prj_closed_ignores_rewarded",
        "PRJ under fig2-closed taking a rewarded rule for closed",
        core_mutant(prj_closed=_prj_closed_ignores_rewarded),
        ("prj/three-marks-fig2-closed", "prj/two-marks-of-0.1-closed", "prj/fig2-closed-"),
    ),
    Mutant(
        "prj_episode_closed_as_s2_1",
        "PRJ[episode] under fig2-closed judging with PRJE-3's mark",
        core_mutant(prj_episode_closed=_prj_episode_closed_as_s2_1),
        ("prj_episode/three-marks-fig2-closed", "prj_episode/fig2-closed-"),
    ),
    Mutant(
        "prj_episode_literal_as_s2_1",
        "PRJ[episode] under fig2-literal judging with PRJE-3's mark",
        core_mutant(prj_episode_literal=_prj_episode_literal_as_s2_1),
        ("prj_episode/three-marks-fig2-literal", "prj_episode/fig2-literal-", "prj_episode/rational-and-irrational"),
    ),
    Mutant(
        "mark_unchecked",
        "a mark of no known name taken for s2.1",
        _MarkUnchecked,
        ("prj/mark-name-fig2", "prj_episode/mark-name-literal"),
    ),
    *(
        Mutant(
            f"{key}_{name}",
            f"{learner} {bug}",
            config_mutant(learner, _mark_as(mapping)),
            (f"learner_{key}/fig2-",),
        )
        for learner, key in (("PARP", "parp"), ("PAPS", "paps"), ("ImprovedPARP", "improved_parp"))
        for name, bug, mapping in (
            (
                "marks_read_as_s2_1",
                "judging under s2.1 whatever its mark",
                {"fig2-literal": "s2.1", "fig2-closed": "s2.1"},
            ),
            (
                "fig2_marks_swapped",
                "taking fig2-literal for fig2-closed and back",
                {"fig2-literal": "fig2-closed", "fig2-closed": "fig2-literal"},
            ),
        )
    ),
    Mutant(
        "parp_rewarded_closed",
        "PARP under fig2-closed taking a rewarded rule for closed",
        learner_mutant("PARP", _ParpRewardedClosed),
        ("learner_parp/fig2-closed-",),
    ),
    Mutant(
        "parp_untried_closed",
        "PARP under fig2-closed taking a never-selected known rule for closed",
        learner_mutant("PARP", _ParpUntriedClosed),
        ("learner_parp/fig2-closed-",),
    ),
    # issue 30: refusals that MUST be made, each of them once a MAY clause's
    *(
        Mutant(
            f"{key}_{field}_unchecked",
            f"{learner} taking a {field} of no known name for {default!r}",
            config_mutant(learner, _default_if_unknown(field, names, default)),
            tuple(f"learner_{key}/{vid}" for vid in killers),
        )
        for learner, key, field, names, default, killers in (
            ("PARP", "parp", "known", ("actions", "selected"), "actions", ("known-all",)),
            ("PAPS", "paps", "mark", ("s2.1", "fig2-literal", "fig2-closed"), "s2.1", ("mark-s2",)),
            ("ImprovedPARP", "improved_parp", "counting", ("selections", "once"), "selections", ("counting-twice",)),
        )
    ),
    *(
        Mutant(
            f"{key}_unknown_fields_dropped",
            f"{learner} dropping a configuration field it does not have instead of refusing it",
            config_mutant(learner, _drop_unknown_fields(learner)),
            (f"learner_{key}/field-",),
        )
        for learner, key in (("RPM", "rpm"), ("PARP", "parp"), ("ImprovedPARP", "improved_parp"))
    ),
    Mutant(
        "np_counting_unchecked",
        "episode_counts taking a counting of no known name for selections",
        core_mutant(np_increments=_np_counting_unchecked),
        ("penalty_level/counting-twice",),
    ),
    Mutant(
        "np_judged_outside_dropped",
        "episode_counts dropping a judged rule outside the episode",
        core_mutant(np_increments=_np_judged_outside_dropped),
        ("penalty_level/judged-outside-episode",),
    ),
    Mutant(
        "rationality_competing_floored",
        "a fractional or negative number of competing rules rounded, not refused",
        core_mutant(satisfies_rationality=_rationality_competing_floored),
        ("ps_credits/fractional-competing", "ps_credits/negative-competing"),
    ),
    Mutant(
        "policy_mode_unchecked",
        "a selection mode of no known name taken for ps",
        core_mutant(penalty_avoiding_policy=_policy_mode_unchecked),
        ("selection/mode-greedy",),
    ),
    Mutant(
        "set_gamma_without_gamma_accepted",
        "a set_gamma to a learner without gamma answered as if it had one",
        _SetGammaWithoutGammaAccepted,
        ("beyond/set-gamma-rpm",),
    ),
    Mutant(
        "rejected_end_clears_episode",
        "with kinds, a refused penalty end drops the episode under way",
        learner_mutant("ImprovedPARP", _RejectedEndClearsEpisode),
    ),
    Mutant(
        "kinds_know_only_selected",
        "with kinds, the known rules those of N > 0 (KIND-3 read to the letter, not B-1)",
        config_mutant("ImprovedPARP", _kinds_know_selected),
    ),
    Mutant(
        "rpm_fallback_skips_irrational",
        "RPM's fallback leaving the irrational rules out",
        learner_mutant("RPM", _RpmFallbackSkipsIrrational),
        ("learner_rpm/irrational-only-state-uniform",),
    ),
    Mutant(
        "known_selected_episode_only",
        'Improved PARP under known="selected" knowing only the rules of the episode it judges',
        learner_mutant("ImprovedPARP", _KnownSelectedEpisodeOnly),
        ("learner_improved_parp/known-selected-earlier-episodes",),
    ),
    # No killers of its own since "wilson-lower" became the default (L-3, format 1.3): 15 PARP vectors catch it.
    Mutant(
        "parp_point_under_wilson_lower",
        'PARP comparing k/n under level="wilson-lower", not the Wilson lower bound',
        learner_mutant("PARP", _ParpPointUnderWilsonLower),
    ),
    Mutant(
        "parp_level_unchecked",
        'PARP taking a level of no known name for "point"',
        config_mutant("PARP", _default_if_unknown("level", LEVEL_READINGS, "point")),
        ("learner_parp/level-wilson-upper",),
    ),
    Mutant(
        "parp_default_point",
        'PARP whose default level is still "point": a config without level read as k/n (PARP-4b, L-3)',
        config_mutant("PARP", _level_point_when_absent),
        ("learner_parp/level-absent-every-rule-penalised",),
    ),
]

#: The mutants of the optional family beyond: each must fail a vector of that family (CONF-12, CONF-18).
BEYOND_MUTANTS = (
    "kinds_order_reversed",
    "np_grown_for_every_kind",
    "set_gamma_resets_counts",
    "one_cut_for_all_kinds",
    "set_gamma_without_gamma_accepted",
    "rejected_end_clears_episode",
    "kinds_know_only_selected",
)

# ``xol conform --python tests.conformance.mutants:<name>``
globals().update({m.name: m.factory for m in MUTANTS})
