"""Every learner's policy equals a plain-dict model of its clauses after every step of random programs.

A program mixes ``act`` (the agent samples), ``take`` (an outside choice),
``end_episode`` with either outcome, and ``reset_episode``, and asks for the
policy at every state between steps, mid-episode included (IPARP-1 makes
``N`` visible at once).  Improved PARP's fast policy is also compared with its
spec form, exactly (IPARP-4, L-7).
"""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol
from tests.learners.models import Model
from tests.learners.strategies_learners import LEARNERS

STATES = ["x", "y", "z", 0, ("t", 1)]
ACTS = ["a", "b", "c"]

CONFIGS = {
    "ProfitSharing": [None, xol.ProfitSharingConfig(reward=2.0, ratio=0.5)],
    "RPM": [None],
    "RandomAgent": [None],
    "QLearning": [None, xol.QLearningConfig(epsilon=0.0, alpha=0.5, step_reward=-0.1)],
    "PAPS": [None, xol.PAPSConfig(penalty=3.0), xol.PAPSConfig(known="selected")],
    "PARP": [
        None,
        xol.PARPConfig(selection="rpm", confidence=0.5),
        xol.PARPConfig(known="selected"),
        xol.PARPConfig(level="wilson-lower"),
        xol.PARPConfig(level="wilson-lower", confidence=0.5, known="selected"),
    ],
    "ImprovedPARP": [
        xol.ImprovedPARPConfig(gamma=g, selection=m, counting=c, known=k)
        for g in (0.0, 1 / 3, 0.5, 0.8, 1.0)
        for m in ("ps", "rpm")
        for c in ("selections", "once")
        for k in ("actions", "selected")
    ],
}

FEW = STATES[:3]  # few states: shared states, loops and judged chains are common
op = st.one_of(
    st.tuples(st.just("act"), st.sampled_from(FEW)),
    st.tuples(st.just("take"), st.sampled_from(FEW), st.sampled_from(ACTS)),
    st.tuples(st.just("take"), st.sampled_from(FEW), st.sampled_from(ACTS)),
    st.tuples(st.just("end"), st.sampled_from(["reward", "penalty", "penalty"])),
    st.tuples(st.just("end"), st.sampled_from(["reward", "penalty", "penalty"])),
    st.tuples(st.just("reset")),
)
programs = st.lists(op, min_size=30, max_size=120)


def _same(p, q):
    return list(p) == list(q) and all(math.isclose(p[a], q[a], rel_tol=1e-12, abs_tol=1e-15) for a in p)


def check_program(cls, config, program, seed):
    ag = cls(ACTS, config, seed=seed)
    model = Model(cls.__name__, ACTS, ag.config)
    for step, o in enumerate(program):
        if o[0] == "act":
            model.take(o[1], ag.act(o[1]))
        elif o[0] == "take":
            ag.take(o[1], o[2])
            model.take(o[1], o[2])
        elif o[0] == "end":
            if not ag.episode:
                continue
            ag.end_episode(o[1])
            model.end(o[1])
        else:
            ag.reset_episode()
            model.reset()
        for s in STATES:
            p = ag.policy(s)
            assert _same(p, model.policy(s)), (cls.__name__, step, s, p, model.policy(s))
            if cls is xol.ImprovedPARP:
                assert p == ag.policy_spec(s)


@pytest.mark.spec(
    "KNOW-1",
    "KNOW-3",
    "PSL-1",
    "PSL-2",
    "PSL-3",
    "RPM-1",
    "RPM-2",
    "RPM-3",
    "PARP-2",
    "PARP-3",
    "PARP-4",
    "PARP-4b",
    "PAPS-1",
    "PAPS-2",
    "PAPS-3",
    "PAPS-4",
    "IPARP-1",
    "IPARP-2",
    "IPARP-3",
    "IPARP-4",
    "QL-2",
    "QL-3",
    "QL-4",
    "RND-1",
    "AG-1",
    "AG-2",
    "AG-4",
)
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
@settings(max_examples=60)
@given(data=st.data(), program=programs, seed=st.integers(0, 2**16))
def test_policy_equals_the_model_after_every_step(cls, data, program, seed):
    config = data.draw(st.sampled_from(CONFIGS[cls.__name__]))
    check_program(cls, config, program, seed)


@pytest.mark.spec("IPARP-4", "SEL-5", "PL-3")
def test_improved_parp_fast_policy_on_levels_at_the_cut_and_ties():
    # PL exactly gamma (not a penalty rule, PL-3), equal levels reached by
    # different counts (1/2 and 2/4 tie exactly, SEL-5), and never-selected
    # rules at level 0 beside selected ones at 0.
    for gamma in (0.5, 0.0, 1.0):
        ag = xol.ImprovedPARP(ACTS, xol.ImprovedPARPConfig(gamma=gamma), seed=0)
        model = Model("ImprovedPARP", ACTS, ag.config)
        script = [
            ([("x", "a")], "penalty"),
            ([("x", "a")], "reward"),
            ([("x", "b")], "penalty"),
            ([("x", "b")], "penalty"),
            ([("x", "b")], "reward"),
            ([("x", "b")], "reward"),
            ([("x", "c"), ("y", "a")], "reward"),
        ]
        for episode, outcome in script:
            for s, a in episode:
                ag.take(s, a)
                model.take(s, a)
                assert ag.policy("x") == ag.policy_spec("x")
                assert _same(ag.policy("x"), model.policy("x"))
            ag.end_episode(outcome)
            model.end(outcome)
            for s in ("x", "y", "w"):
                assert ag.policy(s) == ag.policy_spec(s) and _same(ag.policy(s), model.policy(s))
