"""Hypothesis strategies for driving learners: histories of episodes with outcomes.

A *history* is a list of ``(episode, outcome)`` with episodes over the
shared small alphabet of ``tests.strategies`` (so loops, revisits and
shared states are common) and outcomes ``"reward"`` or ``"penalty"``.
"""

from __future__ import annotations

from hypothesis import strategies as st

import xol
from tests import strategies as S

#: Every learner class with the interface of ``xol.Agent``.
LEARNERS = [xol.ProfitSharing, xol.RPM, xol.PARP, xol.PAPS, xol.ImprovedPARP, xol.QLearning, xol.RandomAgent]

outcomes = st.sampled_from(["reward", "penalty"])
history = st.lists(st.tuples(S.loopy_episodes, outcomes), min_size=1, max_size=12)
wide_history = st.lists(st.tuples(S.episodes, outcomes), min_size=1, max_size=12)
gammas = st.sampled_from([0.0, 0.25, 0.5, 0.8, 1.0])


def feed(agent, history):
    """Drive ``agent`` with ``take`` through a history; yields after each episode."""
    for episode, outcome in history:
        for s, a in episode:
            agent.take(s, a)
        agent.end_episode(outcome)
        yield episode, outcome


def run(agent, history):
    """Feed a whole history; return the agent."""
    for _ in feed(agent, history):
        pass
    return agent


def state_of(agent):
    """Everything an agent has learned or holds, by value: its tables, episode and generator state.

    ``memory()`` reports only sizes, so two agents with tables of equal shape
    but different contents compare equal under it; this compares contents.
    """
    import numpy as np

    def plain(v):
        if isinstance(v, np.ndarray):
            return ("array", v.dtype.str, v.shape, v.tobytes())
        if isinstance(v, dict):
            return ("dict", sorted(((repr(k), plain(x)) for k, x in v.items())))
        if isinstance(v, (set, frozenset)):
            return ("set", sorted(repr(x) for x in v))
        if isinstance(v, (list, tuple)):
            return ("seq", [plain(x) for x in v])
        return v

    return (
        plain(dict(agent._tables())),
        agent.episode,
        plain(agent.index.tables()),
        repr(agent.rng.bit_generator.state),
    )
