"""Plain-dict models of the seven learners, written from ``spec/learners.md`` with the core's spec forms.

Each model holds its state the slow, obvious way (counters and dicts keyed
by ``(observation, action)``) and computes the policy from the clauses each
time it is asked; ``tests/learners/test_against_models.py`` drives a learner
and its model with the same selections and outcomes and compares them.
"""

from __future__ import annotations

import math
from collections import Counter
from statistics import NormalDist

import xol
from xol import spec_forms


def wilson_lower_textbook(k: int, n: int, confidence: float) -> float:
    """The Wilson score interval's lower bound as usually written, for ``k`` in ``n >= 1`` (PARP-4b).

    ``(p + z²/2n − z·sqrt(p(1−p)/n + z²/4n²)) / (1 + z²/n)``, ``p = k/n``, ``z`` the normal quantile of
    ``1/2 + confidence/2``: the form the reference rewrites without its cancellation.
    """
    z = NormalDist().inv_cdf(0.5 + confidence / 2)
    p = k / n
    return (p + z * z / (2 * n) - z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))) / (1 + z * z / n)


class Model:
    """The model of one learner class (``kind`` is its class name) with the learner's config."""

    def __init__(self, kind: str, actions, config):
        self.kind, self.A, self.cfg = kind, list(actions), config
        self.trace: list = []
        self.rewarded: list = []  # reward-ended episodes, for classify (RAT-2..RAT-5)
        self.n: Counter = Counter()  # selections, discarded episodes included (PL-5, IPARP-1)
        self.npen: Counter = Counter()
        self.w: dict = {}  # PS[+]
        self.wm: dict = {}  # PS[-]
        self.known: set = set()
        self.marked: set = set()
        self.stored: dict = {}  # PARP: rule -> Counter of successors (PARP-1)
        self.penalized: set = set()
        self.consequences: Counter = Counter()
        self.n_penalized: Counter = Counter()
        self.q: dict = {}
        ratio = getattr(config, "ratio", None)
        self.ratio = ratio if ratio is not None else xol.rational_ratio(len(self.A) - 1)

    def _q(self, r):
        return self.q.get(r, self.cfg.initial_q)

    def take(self, s, a):
        if self.kind == "QLearning" and self.trace:  # QL-2
            c, prev = self.cfg, self.trace[-1]
            target = c.step_reward + c.discount * max(self._q((s, b)) for b in self.A)
            self.q[prev] = self._q(prev) + c.alpha * (target - self._q(prev))
        self.trace.append((s, a))
        self.n[(s, a)] += 1
        self.known.add((s, a))

    def reset(self):
        self.trace = []  # AG-1

    def end(self, outcome):
        ep, self.trace = self.trace, []
        if self.kind == "QLearning":  # QL-3
            c, last = self.cfg, ep[-1]
            value = c.reward if outcome == "reward" else c.penalty
            self.q[last] = self._q(last) + c.alpha * (value - self._q(last))
            return
        every = getattr(self.cfg, "known", "actions") == "actions"  # KNOW-1; KNOW-3: the rules selected
        at_ep = {(s, a) for s, _ in ep for a in self.A} if every else set()
        if self.kind == "PARP":  # PARP-1
            for r in [*ep, *at_ep]:
                self.stored.setdefault(r, Counter())
            for r, nxt in zip(ep, ep[1:]):
                self.stored[r][nxt[0]] += 1
                self.consequences[r] += 1
            self.consequences[ep[-1]] += 1
            if outcome == "penalty":
                self.penalized.add(ep[-1])
                self.n_penalized[ep[-1]] += 1
        if outcome == "reward":
            self.rewarded.append(list(ep))
            self.w = xol.reinforce(self.w, ep, getattr(self.cfg, "reward", 1.0), self.ratio)
            return
        irrational = spec_forms.classify(self.rewarded).irrational
        if self.kind == "ImprovedPARP":  # IPARP-2
            g = self.cfg.gamma
            current = {r for r in self.n if spec_forms.penalty_level(self.npen[r], self.n[r]) > g}
            judged = spec_forms.prj_episode(ep, set(self.n) | at_ep, current, irrational)
            for r, k in xol.np_increments(ep, judged, self.cfg.counting).items():
                self.npen[r] += k
        elif self.kind == "PAPS":  # PAPS-1, PAPS-2
            self.marked |= spec_forms.prj_episode(ep, self.known | at_ep, self.marked, irrational)
            self.wm = xol.reinforce(self.wm, ep, self.cfg.penalty, self.ratio)

    def policy(self, s) -> dict:
        A, kind = self.A, self.kind
        uniform = {a: 1 / len(A) for a in A}
        rational = {a for a in A if (s, a) in spec_forms.classify(self.rewarded).rational}
        weights = {a: self.w.get((s, a), 0.0) for a in A}
        if kind == "RandomAgent":  # RND-1
            return uniform
        if kind == "ProfitSharing":  # PSL-1
            total = math.fsum(weights.values())
            return {a: weights[a] / total for a in A} if total else uniform
        if kind == "RPM":  # RPM-1, RPM-2
            return {a: (1 / len(rational) if a in rational else 0.0) for a in A} if rational else uniform
        if kind == "QLearning":  # QL-4
            eps, q = self.cfg.epsilon, [self._q((s, a)) for a in A]
            best = max(q)
            return {a: eps / len(A) + ((1 - eps) / q.count(best) if v == best else 0.0) for a, v in zip(A, q)}
        if kind == "PAPS":  # PAPS-3, PAPS-4
            free = [a for a in A if (s, a) not in self.marked]
            if free:
                total = math.fsum(weights[a] for a in free)
                return {a: ((weights[a] / total if total else 1 / len(free)) if a in free else 0.0) for a in A}
            wm = {a: self.wm.get((s, a), 0.0) for a in A}
            ties = [a for a in A if wm[a] == min(wm.values())]
            return {a: (1 / len(ties) if a in ties else 0.0) for a in A}
        if kind == "ImprovedPARP":  # IPARP-4
            levels = {a: spec_forms.penalty_level(self.npen[(s, a)], self.n[(s, a)]) for a in A}
            penalty = {a for a in A if levels[a] > self.cfg.gamma}
            return spec_forms.penalty_avoiding_policy(A, rational, penalty, weights, levels, mode=self.cfg.selection)
        if kind == "PARP":  # PARP-2..PARP-4
            irrational = spec_forms.classify(self.rewarded).irrational
            judged = spec_forms.prj({r: set(c) for r, c in self.stored.items()}, self.penalized, irrational)
            penalty = {a for a in A if (s, a) in judged.rules}
            levels = {}
            for a in A:
                r = (s, a)
                k = self.n_penalized[r] + sum(c for s2, c in self.stored.get(r, {}).items() if s2 in judged.states)
                n = self.consequences[r]
                if self.cfg.level == "wilson-lower":  # PARP-4b: the Wilson lower bound, 0 when k = 0
                    levels[a] = wilson_lower_textbook(k, n, self.cfg.confidence) if k else 0.0
                else:  # PARP-4, L-3
                    levels[a] = k / n if n else 0.0
            return spec_forms.penalty_avoiding_policy(A, rational, penalty, weights, levels, mode=self.cfg.selection)
        raise AssertionError(kind)
