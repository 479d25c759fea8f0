"""Outcome mappings for every toy-text environment Gymnasium ships (GYM-7).

===========================  ============================  ================================
environment                  reward                        penalty (kind)
===========================  ============================  ================================
``FrozenLake-v1``,           reaching the goal:            falling in a hole ("hole"):
``FrozenLake8x8-v1``         terminated with r = 1         terminated with r = 0
``CliffWalking-v1``,         reaching the goal             stepping off the cliff
``CliffWalkingSlippery-v1``  (terminated)                  ("cliff"): r = -100; the
                                                           environment goes on from its
                                                           start
``Taxi-v4``                  a correct drop-off (r = 20)   an illegal pick-up or drop-off
                                                           ("illegal"): r = -10
``Blackjack-v1``             a win: terminated, r > 0      a loss ("loss"): terminated,
                                                           r < 0; a draw is neither
all                                                        truncation ("timeout"), only
                                                           with ``truncation="penalty"``
===========================  ============================  ================================

The -1 per step of CliffWalking and Taxi is neither a reward nor a penalty
(interpretation W-3).  :func:`make` builds the environment with the
preset's step limit (``max_episode_steps``): Gymnasium registers none for
CliffWalking, where a learner that keeps off the cliff and off the goal
would otherwise walk for ever.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass

import gymnasium

from xol.errors import ConfigError

from .outcomes import StepMapping

__all__ = ["Preset", "PRESETS", "preset", "make", "frozen_lake_rule", "cliff_rule", "taxi_rule", "blackjack_rule"]


def frozen_lake_rule(reward: float, terminated: bool) -> tuple[str | None, Hashable]:
    """FrozenLake: the goal (terminated, r > 0) is a reward, a hole (terminated, r = 0) a penalty "hole"."""
    if not terminated:
        return None, None
    return ("reward", None) if reward > 0 else ("penalty", "hole")


def cliff_rule(reward: float, terminated: bool) -> tuple[str | None, Hashable]:
    """CliffWalking: a step off the cliff (r <= -100) is a penalty "cliff", the goal (terminated) a reward."""
    if reward <= -100:
        return "penalty", "cliff"
    return ("reward", None) if terminated else (None, None)


def taxi_rule(reward: float, terminated: bool) -> tuple[str | None, Hashable]:
    """Taxi: a drop-off at the destination (r >= 20) is a reward, an illegal move (r <= -10) a penalty "illegal"."""
    if reward >= 20:
        return "reward", None
    return ("penalty", "illegal") if reward <= -10 else (None, None)


def blackjack_rule(reward: float, terminated: bool) -> tuple[str | None, Hashable]:
    """Blackjack: a win (terminated, r > 0) is a reward, a loss (r < 0) a penalty "loss", a draw nothing."""
    if not terminated:
        return None, None
    if reward > 0:
        return "reward", None
    return ("penalty", "loss") if reward < 0 else (None, None)


@dataclass(frozen=True)
class Preset:
    """One environment id with its outcome rule and step limit (GYM-7).

    Attributes
    ----------
    env_id : str
    rule : callable
        ``rule(reward, terminated) -> (outcome, kind)``.
    max_episode_steps : int or None
        The step limit :func:`make` sets (None: the environment's own).
    """

    env_id: str
    rule: Callable[[float, bool], tuple[str | None, Hashable]]
    max_episode_steps: int | None

    def outcome(self, truncation: str = "discard") -> StepMapping:
        """The outcome function of this environment, with the given truncation reading (GYM-3)."""
        return StepMapping(self.rule, truncation)


#: Every toy-text id of Gymnasium 1.4, with its mapping (the table above).
PRESETS: dict[str, Preset] = {
    p.env_id: p
    for p in (
        Preset("FrozenLake-v1", frozen_lake_rule, 100),
        Preset("FrozenLake8x8-v1", frozen_lake_rule, 200),
        Preset("CliffWalking-v1", cliff_rule, 200),
        Preset("CliffWalkingSlippery-v1", cliff_rule, 200),
        Preset("Taxi-v4", taxi_rule, 200),
        Preset("Blackjack-v1", blackjack_rule, None),
    )
}


def preset(env_id: str) -> Preset:
    """The preset of ``env_id``.

    Raises
    ------
    ConfigError
        GYM-7 for an id without a preset.
    """
    try:
        return PRESETS[env_id]
    except (KeyError, TypeError):
        raise ConfigError(
            "GYM-7", f"no outcome mapping for this environment; known: {sorted(PRESETS)}", env_id
        ) from None


def make(env_id: str, max_episode_steps: int | None = None, **kwargs) -> gymnasium.Env:
    """``gymnasium.make`` of a preset id, with the preset's step limit unless one is given.

    >>> env = make("CliffWalking-v1")
    >>> env.spec.max_episode_steps
    200
    """
    p = preset(env_id)
    steps = p.max_episode_steps if max_episode_steps is None else max_episode_steps
    return gymnasium.make(env_id, max_episode_steps=steps, **kwargs)
