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

import numpy as np

from .agent import Agent, AgentConfig, Outcome
from .errors import ConfigError, check_magnitude, check_real, check_unit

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
