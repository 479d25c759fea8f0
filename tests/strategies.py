"""Shared hypothesis strategies for rules, episodes and transition graphs.

They draw lists and dicts directly (never a size and then a list), over a
small alphabet of states and actions, so that repeats, loops and overlaps
are common and failures shrink to a few rules.
"""

from __future__ import annotations

from hypothesis import strategies as st

#: A few states of mixed hashable types, so no code can rely on strings.
STATES = ["x", "y", "z", "w", 0, 1, ("t", 2)]
ACTIONS = ["a", "b", "c"]

states = st.sampled_from(STATES)
actions = st.sampled_from(ACTIONS)
rules = st.tuples(states, actions)
episodes = st.lists(rules, min_size=1, max_size=25)
#: Episodes over few states: many loops and overlapping detours.
loopy_episodes = st.lists(
    st.tuples(st.sampled_from(["x", "y", "z"]), st.sampled_from(["a", "b"])), min_size=1, max_size=25
)
transitions = st.dictionaries(rules, st.frozensets(states, max_size=3), max_size=18)


@st.composite
def subset_of(draw, items):
    """A subset of ``items`` (a sorted-by-repr list keeps shrinking stable)."""
    items = sorted(set(items), key=repr)
    if not items:
        return frozenset()
    return frozenset(draw(st.lists(st.sampled_from(items), unique=True)))


@st.composite
def prj_inputs(draw):
    """``(transitions, penalized, irrational)`` over one shared rule set."""
    T = draw(transitions)
    pool = list(T) + draw(st.lists(rules, max_size=3))
    penalized = draw(subset_of(pool))
    irrational = draw(subset_of(pool))
    return T, penalized, irrational


@st.composite
def prj_episode_inputs(draw):
    """``(episode, known_rules, penalty_rules, irrational)`` as a learner holds them."""
    episode = draw(episodes)
    extra = draw(st.lists(rules, max_size=8))
    known = frozenset(episode) | frozenset(extra)
    penalty = draw(subset_of(known))
    irrational = draw(subset_of(known))
    return episode, known, penalty, irrational


counts = st.integers(min_value=0, max_value=10_000)
ratios = st.floats(min_value=1e-6, max_value=1.0, exclude_min=False)
rewards = st.floats(min_value=1e-3, max_value=1e6)
