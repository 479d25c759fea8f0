"""PARP's incremental judgment against full PRJ, and its fast policy against its spec form (PARP-2..PARP-4, PARP-6)."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol
from xol.tables import IRRATIONAL

ACTS = ["a", "b", "c"]

#: A random program: episodes over a small state set (so loops, revisits and
#: penalty states gaining new rules are common), each ended by a reward, a
#: penalty, or discarded unfinished (``None``).
programs = st.lists(
    st.tuples(
        st.lists(st.tuples(st.integers(0, 6), st.sampled_from(ACTS)), min_size=1, max_size=15),
        st.sampled_from(["reward", "penalty", "penalty", None]),
    ),
    min_size=1,
    max_size=30,
)


def _full(ag):
    """``prj`` over what the agent has stored (PARP-2), in the agent's ``(row, ai)`` rules."""
    irrational = {r for r in ag.transitions if ag.cls[r] == IRRATIONAL}
    return xol.prj({r: set(succ) for r, succ in ag.transitions.items()}, ag.penalized, irrational)


def _drive(agents, program):
    for episode, outcome in program:
        for ag in agents:
            for s, a in episode:
                ag.take(s, a)
            if outcome is None:
                ag.reset_episode()
            else:
                ag.end_episode(outcome)
        yield


@pytest.mark.spec("PARP-2", "PARP-6")
@settings(max_examples=300, deadline=None)
@given(programs)
def test_incremental_judgment_equals_prj_after_every_episode(program):
    inc = xol.PARP(ACTS, seed=0)
    full = xol.PARP(ACTS, seed=0)
    full._full_recompute = True
    for _ in _drive([inc, full], program):
        expected = _full(inc)
        assert inc.penalty_rules == set(expected.rules) and inc.penalty_states == set(expected.states)
        assert (inc.penalty_rules, inc.penalty_states) == (full.penalty_rules, full.penalty_states)
        # live[s]: the known rules at s that are neither irrational nor penalty rules
        for s in {r[0] for r in inc.transitions}:
            n_live = sum(
                1 for r in inc.transitions if r[0] == s and inc.cls[r] != IRRATIONAL and r not in inc.penalty_rules
            )
            assert inc.live[s] == n_live


@pytest.mark.spec("PARP-3", "PARP-4")
@settings(max_examples=200, deadline=None)
@given(programs, st.sampled_from([xol.PARPConfig(), xol.PARPConfig(selection="rpm", confidence=0.5)]))
def test_fast_policy_equals_spec_form_bit_for_bit(program, config):
    ag = xol.PARP(ACTS, config, seed=0)
    for _ in _drive([ag], program):
        for s in range(8):
            assert ag.policy(s) == ag.policy_spec(s)


@pytest.mark.spec("PARP-4")
@settings(max_examples=200, deadline=None)
@given(programs)
def test_a_rule_is_a_penalty_rule_iff_its_level_is_positive(program):
    # k counts penalties and moves into current penalty states, so k > 0 exactly
    # for the penalty rules (PEN-1), and the Wilson lower bound is 0 iff k = 0.
    ag = xol.PARP(ACTS, seed=0)
    for _ in _drive([ag], program):
        for r in ag.transitions:
            assert (ag.penalty_level(*r) > 0) == (r in ag.penalty_rules)


@pytest.mark.spec("PARP-2", "PARP-6")
@pytest.mark.parametrize("n_observations", [None, 12])
def test_incremental_judgment_equals_full_recomputation_on_a_generated_world(n_observations):
    import numpy as np

    from xol.sim.worlds import generate_world, run_trial

    world = generate_world(
        n_states=30, n_actions=3, branching=3, n_penalty=3, n_traps=2, n_observations=n_observations, seed=5
    )
    inc, full = xol.PARP(3, seed=1), xol.PARP(3, seed=1)
    full._full_recompute = True
    rngs = [np.random.default_rng(2), np.random.default_rng(2)]
    for _ in range(300):
        for ag, rng in zip((inc, full), rngs):
            run_trial(world, ag, rng, 60)
        # the same judgment, hence the same policy and the same draws
        assert (inc.penalty_rules, inc.penalty_states) == (full.penalty_rules, full.penalty_states)
    assert inc.revisited > 0 and full.recomputations > 0
