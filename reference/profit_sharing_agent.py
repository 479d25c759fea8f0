"""Profit Sharing (PS): roulette selection over weights reinforced by rewards.

Every rule of a reward-ended episode is reinforced by its geometric credit
``R * ratio**k`` (``k`` steps before the reward); the ratio comes from the
rationality theorem, ``1 / (L + 1)`` with ``L = M - 1`` by default, so rational
rules come to outweigh irrational ones.  Penalties are not used.  Paper §1
and §2.2 (PS, Miyazaki et al. 1994); spec ``spec/learners.md`` section
*Profit Sharing* (PSL-*), core clauses PS-1..PS-5 and SEL-3.
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass

import numpy as np

from .agent import Agent, CreditConfig, Outcome
from .credit import add_credits
from .errors import ConfigError, check_magnitude, check_real
from .selection import roulette

__all__ = ["ProfitSharing", "ProfitSharingConfig"]


@dataclass(frozen=True)
class ProfitSharingConfig(CreditConfig):
    """Configuration of :class:`ProfitSharing` (PSL-1, PSL-2).

    Attributes
    ----------
    reward, ratio, competing
        As :class:`~xol.agent.CreditConfig`.
    initial_weight : float
        The weight of a rule never reinforced.  Default 0.0, so a state whose
        rules are all unreinforced is sampled uniformly (SEL-3).
    """

    initial_weight: float = 0.0

    def __post_init__(self) -> None:
        super().__post_init__()
        w = self.initial_weight
        if check_real(w, "PSL-1", "initial_weight", error=ConfigError) < 0:
            raise ConfigError("PSL-1", "initial_weight must be non-negative", w)
        check_magnitude(w, "AG-9a", "initial_weight", error=ConfigError)


class ProfitSharing(Agent):
    """Profit Sharing with roulette selection (PSL-1..PSL-3).

    Tables: ``weights``, shape ``(rows, M)``, float64.

    Examples
    --------
    >>> ps = ProfitSharing(["a", "b"], seed=0)
    >>> ps.take("x", "b"); ps.end_episode("reward")
    >>> ps.policy("x")
    {'a': 0.0, 'b': 1.0}
    """

    Config = ProfitSharingConfig
    name = "PS"
    TABLES = {"weights": (np.float64, "initial_weight")}
    config: ProfitSharingConfig
    #: PS weight of each rule, ``(rows, M)`` float64 (made from TABLES).
    weights: np.ndarray

    def _distribution(self, row: int) -> dict:
        # PSL-1: roulette over every action's weight (all zero: uniform).
        return roulette(dict(zip(self.actions, self.weights[row].tolist())))

    def _learn(self, outcome: Outcome, kind: Hashable | None) -> None:
        if outcome is Outcome.REWARD:  # PSL-3: a penalty teaches PS nothing
            add_credits(self.weights, self._trace, self.config.reward, self.ratio)
