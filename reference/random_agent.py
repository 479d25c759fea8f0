"""The random agent: uniform over the action set, learns nothing.

The second baseline of ``xol compare`` (paper §4.2: "the initial point of
these plots are the results of random walk"; §5.4).  Spec
``spec/learners.md`` section *Random agent* (RND-*).
"""

from __future__ import annotations

from dataclasses import dataclass

from .agent import Agent, AgentConfig

__all__ = ["RandomAgent", "RandomConfig"]


@dataclass(frozen=True)
class RandomConfig(AgentConfig):
    """The random agent has no parameters (RND-1)."""


class RandomAgent(Agent):
    """Uniform selection, no tables (RND-1, RND-2).

    >>> RandomAgent(["a", "b"], seed=0).policy("x")
    {'a': 0.5, 'b': 0.5}
    """

    Config = RandomConfig
    name = "random"
