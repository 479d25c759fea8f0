"""The Rational Policy Making algorithm (RPM): rational rules, no weights.

RPM keeps only each rule's class (rational, irrational, unclassified) and
selects uniformly among the rational rules of the current state; where it
knows none, it explores uniformly over the whole action set.  The paper
names RPM (§1, §2.2, §3.3) but gives no procedure: this choice is
interpretation L-2 of ``spec/learners.md`` (RPM-*).
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass

import numpy as np

from .agent import Agent, AgentConfig, Outcome
from .credit import classify_reward_episode
from .selection import uniform
from .tables import RATIONAL

__all__ = ["RPM", "RPMConfig"]


@dataclass(frozen=True)
class RPMConfig(AgentConfig):
    """RPM has no parameters (RPM-1)."""


class RPM(Agent):
    """Rational Policy Making (RPM-1..RPM-3).

    Tables: ``cls``, shape ``(rows, M)``, int8: 0 unclassified, 1
    irrational, 2 rational.

    Examples
    --------
    >>> rpm = RPM(["a", "b", "c"], seed=0)
    >>> for a in ["a", "b"]:
    ...     rpm.take("x", a)
    >>> rpm.end_episode("reward")  # xa is a detour, xb is on the path
    >>> rpm.policy("x")
    {'a': 0.0, 'b': 1.0, 'c': 0.0}
    """

    Config = RPMConfig
    name = "RPM"
    TABLES = {"cls": (np.int8, 0)}
    config: RPMConfig
    #: Each rule's class: 0 unclassified, 1 irrational, 2 rational, ``(rows, M)`` int8 (made from TABLES).
    cls: np.ndarray

    def _distribution(self, row: int) -> dict:
        rational = [a for a, c in zip(self.actions, self.cls[row].tolist()) if c == RATIONAL]
        if not rational:  # RPM-2: nothing rational known here: explore
            return self._uniform
        chosen = uniform(rational)  # RPM-1
        return {a: chosen.get(a, 0.0) for a in self.actions}

    def _learn(self, outcome: Outcome, kind: Hashable | None) -> None:
        if outcome is Outcome.REWARD:  # RPM-3, RAT-5
            classify_reward_episode(self.cls, self._trace)
