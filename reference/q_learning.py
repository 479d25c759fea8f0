"""Tabular Q-learning with epsilon-greedy selection, the DP-based baseline.

``Q(s, a) += alpha * (r + discount * max_b Q(s', b) - Q(s, a))`` after each
step, with ``r`` the step reward (0 by default), and
``Q(s, a) += alpha * (R - Q(s, a))`` for the last rule of an episode, with
``R`` +1 for a reward and -1 for a penalty by default.  Selection is
epsilon-greedy: each action ``epsilon / M``, and the rest split equally among
the actions of greatest ``Q`` (compared exactly).  Paper §1 (Watkins 1992)
and §5.4; spec ``spec/learners.md`` section *Q-learning* (QL-*).
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .agent import Agent, AgentConfig, Outcome
from .errors import ConfigError, check_magnitude, check_real, check_unit
from .fast_paths import is_plain

__all__ = ["QLearning", "QLearningConfig"]


@dataclass(frozen=True)
class QLearningConfig(AgentConfig):
    """Configuration of :class:`QLearning` (QL-1).

    Attributes
    ----------
    alpha : float
        Learning rate in (0, 1].  Default 0.1.
    discount : float
        Discount factor in [0, 1].  Default 0.9.
    epsilon : float
        Exploration probability in [0, 1].  Default 0.1.
    reward : float
        Terminal value of a reward.  Default +1.0.
    penalty : float
        Terminal value of a penalty.  Default -1.0.
    step_reward : float
        Value of every other step.  Default 0.0.
    initial_q : float
        Initial ``Q`` of every rule.  Default 0.0.

    Every value must be finite (a NaN is rejected, AG-9), and ``reward``,
    ``penalty``, ``step_reward`` and ``initial_q`` at most
    :data:`~xol.errors.MAX_MAGNITUDE` in magnitude (AG-9a).
    """

    alpha: float = 0.1
    discount: float = 0.9
    epsilon: float = 0.1
    reward: float = 1.0
    penalty: float = -1.0
    step_reward: float = 0.0
    initial_q: float = 0.0

    def __post_init__(self) -> None:
        check_unit(self.alpha, "QL-1", "alpha", open_low=True)
        check_unit(self.discount, "QL-1", "discount")
        check_unit(self.epsilon, "QL-1", "epsilon")
        for name in ("reward", "penalty", "step_reward", "initial_q"):
            check_real(getattr(self, name), "AG-9", name, error=ConfigError)
            check_magnitude(getattr(self, name), "AG-9a", name, error=ConfigError)


class QLearning(Agent):
    """Tabular epsilon-greedy Q-learning (QL-1..QL-4).

    Tables: ``q``, shape ``(rows, M)``, float64.

    >>> ql = QLearning(["a", "b"], QLearningConfig(epsilon=0.2), seed=0)
    >>> ql.take("x", "b"); ql.end_episode("reward")
    >>> ql.policy("x")
    {'a': 0.1, 'b': 0.9}
    """

    Config = QLearningConfig
    name = "Q-learning"
    TABLES = {"q": (np.float64, "initial_q")}
    config: QLearningConfig
    #: ``Q`` of each rule, ``(rows, M)`` float64 (made from TABLES).
    q: np.ndarray

    def _distribution(self, row: int) -> dict:
        q = self.q[row].tolist()
        best = max(q)
        greedy = [v == best for v in q]
        eps = self.config.epsilon
        share = (1.0 - eps) / sum(greedy)
        base = eps / self.n_actions
        return {a: base + (share if g else 0.0) for a, g in zip(self.actions, greedy)}

    #: The methods the fast :meth:`act` writes out: a subclass that overrides one takes ``Agent.act``.
    FAST_HOOKS = ("_distribution", "_record", "_take", "_row")

    def __init__(self, actions: Any, config: AgentConfig | None = None, seed: Any = None, *, observations: Any = None):
        super().__init__(actions, config, seed, observations=observations)
        self._plain = is_plain(self, QLearning, self.FAST_HOOKS)  # inside spec_paths() too

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        if "_plain" not in state:  # pickled before the fast act existed
            self._plain = is_plain(self, QLearning, self.FAST_HOOKS)

    def act(self, observation: Hashable) -> Hashable:
        """Fast form of :meth:`~xol.agent.Agent.act_spec` (AG-3, QL-2, QL-4), bit for bit.

        One list of the row gives both the epsilon-greedy probabilities of
        ``_distribution``, walked as :meth:`Agent.act` walks them, and the
        ``max Q(s', .)`` of QL-2's update of the previous rule (read before
        that update, as ``_record`` reads it).  The tests check it
        against ``act_spec`` and :meth:`Agent.act`.
        """
        if self._plain:
            return Agent.act(self, observation)
        row = self._row(observation)
        q = self.q[row].tolist()
        best = max(q)
        cfg = self.config
        eps = cfg.epsilon
        base = eps / self.n_actions
        greedy = base + (1.0 - eps) / q.count(best)  # the greedy actions compared exactly, as in _distribution
        u = self.rng.random()
        cumulative, ai = 0.0, 0
        for i, v in enumerate(q):
            p = greedy if v == best else base + 0.0
            if p > 0.0:
                cumulative += p
                ai = i
                if u < cumulative:
                    break
        trace = self._trace
        trace.append((row, ai))
        if len(trace) >= 2:  # QL-2, as in _record
            prev = trace[-2]
            target = cfg.step_reward + cfg.discount * best
            value = self.q.item(prev)  # a Python float: the same IEEE arithmetic as numpy's float64
            self.q[prev] = value + cfg.alpha * (target - value)
        return self.actions[ai]

    def _record(self, row: int, ai: int) -> None:
        if len(self._trace) >= 2:  # QL-2: the previous step's update, now that s' is known
            cfg = self.config
            prev = self._trace[-2]
            target = cfg.step_reward + cfg.discount * float(self.q[row].max())
            self.q[prev] += cfg.alpha * (target - self.q[prev])

    def _learn(self, outcome: Outcome, kind: Hashable | None) -> None:
        cfg = self.config
        last = self._trace[-1]
        value = cfg.reward if outcome is Outcome.REWARD else cfg.penalty  # QL-3
        self.q[last] += cfg.alpha * (value - self.q[last])
