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

from collections.abc import Hashable
from dataclasses import dataclass

import numpy as np

from .agent import IRRATIONAL, Agent, CreditConfig, Outcome, add_credits, classify_reward_episode
from .agent import finite_positive, rules_where
from .prj_episode import prj_episode
from .selection import least, roulette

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
    """

    penalty: float = 1.0

    def __post_init__(self) -> None:
        super().__post_init__()
        finite_positive(self.penalty, "AG-9", "penalty")


class PAPS(Agent):
    """Penalty Avoiding Profit Sharing (PAPS-1..PAPS-5).

    Tables (each ``(rows, M)``): ``weights`` float64 (PS[+]),
    ``weights_minus`` float64 (PS[-]), ``marked`` bool (penalty rule, for
    good), ``known`` bool (selected at least once), ``cls`` int8.

    Examples
    --------
    >>> ag = PAPS(["a", "b"], seed=0)
    >>> ag.take("x", "a"); ag.end_episode("penalty")
    >>> ag.policy("x")  # xa is marked; xb is not
    {'a': 0.0, 'b': 1.0}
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

    def _distribution(self, row: int) -> dict:
        acts = self.actions
        free = [a for a, m in zip(acts, self.marked[row].tolist()) if not m]
        if free:  # PAPS-3: PS[+] roulette over the non-penalty rules
            chosen = roulette(dict(zip(free, self.weights[row][~self.marked[row]].tolist())))
        else:  # PAPS-4: the rule least reinforced by PS[-]
            chosen = least(dict(zip(acts, self.weights_minus[row].tolist())))
        return {a: chosen.get(a, 0.0) for a in acts}

    def _record(self, row: int, ai: int) -> None:
        self.known[row, ai] = True

    def _learn(self, outcome: Outcome, kind: Hashable | None) -> None:
        trace = self._trace
        if outcome is Outcome.REWARD:
            add_credits(self.weights, trace, self.config.reward, self.ratio)
            classify_reward_episode(self.cls, trace)
            return
        rows = self._states_rows()
        judged = prj_episode(  # PAPS-1: marks are permanent penalty status
            trace,
            known_rules=rules_where(rows, self.known[rows]),
            penalty_rules=rules_where(rows, self.marked[rows]),
            irrational=rules_where(rows, self.cls[rows] == IRRATIONAL),
        )
        for rule in judged:
            self.marked[rule] = True
        add_credits(self.weights_minus, trace, self.config.penalty, self.ratio)  # PS[-]
