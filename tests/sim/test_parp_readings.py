"""The experiment behind interpretation L-3 (``xol.sim.parp_readings``): its marks and its learners."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol
from xol.sim import parp_readings as pr


def test_fig2_mark_leaves_a_state_with_a_safe_successor_unmarked():
    # x.a has led to y (whose only rule was penalised) and to w (whose rule was
    # rewarded).  §2.1 (PEN-2): x knows only x.a, a penalty rule, so x is a
    # penalty state.  Fig. 2: x.a can transit to the unmarked w, so x is not.
    T = {("x", "a"): {"y", "w"}, ("y", "a"): set(), ("w", "a"): set()}
    penalized, rewarded = {("y", "a")}, {("w", "a")}
    assert xol.prj(T, penalized).states == {"x", "y"}
    rules, states = pr.prj_fig2(T, penalized, set(), rewarded)
    assert states == {"y"} and rules == {("x", "a"), ("y", "a")}


def test_fig2_episode_mark_needs_every_successor_in_the_episode_marked():
    ep = [("x", "a"), ("y", "a"), ("x", "a"), ("z", "a")]
    # x.a is followed by y and by z; z's only rule ends the episode (closed),
    # y's only rule leads to x.  Fig. 2 marks z only (x.a can go to y, y.a to
    # x), and judges z.a and x.a, which is followed by z once.  §2.1 marks x
    # too (its only rule is a penalty rule), hence y, and judges y.a as well.
    judged = pr.prj_episode_fig2(ep, set(ep), set(), set())
    assert judged == {("x", "a"), ("z", "a")}
    assert xol.prj_episode(ep, set(ep)) == {("x", "a"), ("y", "a"), ("z", "a")}


ACTS = ["a", "b", "c"]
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
    ref, exp = xol.PARP(ACTS, seed=0), pr.learner("PARP/point/s2.1", ACTS, 0)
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
    row = pr.run("world-100", "IPARP/0/fig2", 0, trials=20)
    assert 0.0 <= row["success"] <= 1.0
