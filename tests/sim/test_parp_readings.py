"""The experiment behind interpretation L-3 (``xol.sim.parp_readings``): its marks and its learners."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol
from xol.sim import parp_readings as pr

ACTS = ["a", "b", "c"]


@pytest.mark.spec("PRJ-6")
def test_the_marks_are_the_learners_own_option():
    # The experiment sets the learners' mark (PRJ-6) rather than overriding their internals.
    for mark in ("fig2-literal", "fig2-closed"):
        for kind, cls in (("PARP/point", xol.PARP), ("IPARP/0.8", xol.ImprovedPARP), ("PAPS/-", xol.PAPS)):
            ag = pr.learner(f"{kind}/{mark}", ACTS, 0)
            assert isinstance(ag, cls) and ag.config.mark == mark
    ag = pr.learner("IPARP/0/s2.1", ACTS, 0)
    assert type(ag) is xol.ImprovedPARP and ag.config.mark == "s2.1" and not ag._plain


programs = st.lists(
    st.tuples(
        st.lists(st.tuples(st.integers(0, 5), st.sampled_from(ACTS)), min_size=1, max_size=12),
        st.sampled_from(["reward", "penalty"]),
    ),
    min_size=1,
    max_size=20,
)


@pytest.mark.spec("PARP-4")
@settings(max_examples=100, deadline=None)
@given(programs)
def test_the_point_reading_with_the_section_2_1_mark_is_the_reference_parp(program):
    ref, exp = xol.PARP(ACTS, xol.PARPConfig(level="point"), seed=0), pr.learner("PARP/point/s2.1", ACTS, 0)
    for episode, outcome in program:
        for ag in (ref, exp):
            for s, a in episode:
                ag.take(s, a)
            ag.end_episode(outcome)
        for s in range(6):
            assert ref.policy(s) == exp.policy(s)


def test_a_short_run_reports_success_and_penalty_fraction():
    row = pr.run("CliffWalking", "PARP/point/s2.1", 0, trials=60)
    assert row["task"] == "CliffWalking" and 0.0 <= row["success"] <= 1.0
    assert 0.0 < row["penalty_fraction"] < 1.0
    row = pr.run("world-100", "IPARP/0/fig2-literal", 0, trials=20)
    assert 0.0 <= row["success"] <= 1.0
