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
