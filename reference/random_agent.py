"""The random agent: uniform over the action set, learns nothing.

The second baseline of ``xol compare`` (paper §4.2: "the initial point of
these plots are the results of random walk"; §5.4).  Spec
``spec/learners.md`` section *Random agent* (RND-*).
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Hashable
from dataclasses import dataclass
from itertools import accumulate
from typing import Any

from .agent import Agent, AgentConfig
from .fast_paths import is_plain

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

    #: The methods the fast :meth:`act` writes out: a subclass that overrides one takes ``Agent.act``.
    FAST_HOOKS = ("_distribution", "_record", "_take", "_row")

    def __init__(self, actions: Any, config: AgentConfig | None = None, seed: Any = None, *, observations: Any = None):
        super().__init__(actions, config, seed, observations=observations)
        self._plain = is_plain(self, RandomAgent, self.FAST_HOOKS)  # inside spec_paths() too
        #: The walk's running sums over the uniform policy, in action order (SEL-7).
        self._cumulative = list(accumulate(self._uniform.values()))

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        if "_cumulative" not in state:  # pickled before the fast act existed
            self._plain = is_plain(self, RandomAgent, self.FAST_HOOKS)
            self._cumulative = list(accumulate(self._uniform.values()))

    def act(self, observation: Hashable) -> Hashable:
        """Fast form of :meth:`~xol.agent.Agent.act_spec` (AG-3): the same draw and action, by bisection.

        The walk of :meth:`Agent.act` stops at the first action whose running
        sum of ``1/M`` exceeds the draw ``u``, which is ``bisect_right`` of
        ``u`` in the running sums; past the end (rounding) it is the last
        action.  The tests check it against ``act_spec``.
        """
        if self._plain:
            return Agent.act(self, observation)
        row = self._row(observation)
        ai = bisect_right(self._cumulative, self.rng.random())
        if ai == self.n_actions:
            ai -= 1
        self._trace.append((row, ai))  # _take: a random agent records nothing more
        return self.actions[ai]
