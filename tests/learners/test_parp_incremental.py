"""PARP's incremental judgment against full PRJ, and its fast policy against its spec form (PARP-2..PARP-4, PARP-6).

Under Fig. 2's second clause alone, ``mark="fig2-closed"`` (PRJ-6, PRJ-7), PARP judges with
``prj_closed`` after every episode: against its spec form.
"""

import math
from collections import defaultdict

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol
from tests.learners.models import wilson_lower_textbook
from xol.parp import LEVEL_READINGS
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


#: The two readings of the known rules (KNOW-1, KNOW-3).
readings = st.sampled_from(["actions", "selected"])


def _drive(agents, program, selected=None):
    """Feed ``program`` to ``agents``; after each episode yield the rules seen to end one in a reward.

    ``selected``, if given, collects the rules of the ended episodes.
    """
    rewarded = set()
    for episode, outcome in program:
        for ag in agents:
            for s, a in episode:
                ag.take(s, a)
            if outcome is None:
                ag.reset_episode()
            else:
                ag.end_episode(outcome)
        if outcome == "reward":
            rewarded.add(agents[0].rule(*episode[-1]))
        if outcome is not None and selected is not None:
            selected.update(agents[0].rule(*r) for r in episode)
        yield rewarded


@pytest.mark.spec("PARP-2", "PARP-6", "PARP-1", "KNOW-1", "KNOW-3")
@settings(max_examples=300, deadline=None)
@given(programs, readings)
def test_incremental_judgment_equals_prj_after_every_episode(program, known):
    inc = xol.PARP(ACTS, xol.PARPConfig(known=known), seed=0)
    full = xol.PARP(ACTS, xol.PARPConfig(known=known), seed=0)
    full._full_recompute = True
    selected: set = set()
    for _ in _drive([inc, full], program, selected):
        # the known rules (PRJ-3): every action at the ended episodes' states, or their rules only
        states = {r[0] for r in selected}
        assert set(inc.transitions) == (
            {(s, a) for s in states for a in range(len(ACTS))} if known == "actions" else selected
        )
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
@given(
    programs,
    st.sampled_from(
        [xol.PARPConfig(), xol.PARPConfig(selection="rpm", confidence=0.5), xol.PARPConfig(known="selected")]
    ),
)
def test_fast_policy_equals_spec_form_bit_for_bit(program, config):
    ag = xol.PARP(ACTS, config, seed=0)
    for _ in _drive([ag], program):
        for s in range(8):
            assert ag.policy(s) == ag.policy_spec(s)


#: The two readings of the penalty level (PARP-4a): k/n (PARP-4) and the Wilson lower bound (PARP-4b).
levels = st.sampled_from(LEVEL_READINGS)


@pytest.mark.spec("PARP-4", "PARP-4a", "PARP-4b")
@settings(max_examples=200, deadline=None)
@given(programs, readings, levels)
def test_a_rule_is_a_penalty_rule_iff_its_level_is_positive(program, known, level):
    # k counts penalties and moves into current penalty states, so k > 0 exactly
    # for the penalty rules (PEN-1), and k/n and the Wilson lower bound are 0 iff k = 0.
    ag = xol.PARP(ACTS, xol.PARPConfig(known=known, level=level), seed=0)
    for _ in _drive([ag], program):
        for r in ag.transitions:
            assert (ag.penalty_level(*r) > 0) == (r in ag.penalty_rules)


@pytest.mark.spec("PARP-3", "PARP-4", "PARP-4a", "PARP-4b", "SEL-5")
@settings(max_examples=300, deadline=None)
@given(
    programs,
    levels,
    readings,
    st.sampled_from(["ps", "rpm"]),
    st.sampled_from([0.5, 0.8, 0.95, 0.999]),
    st.sampled_from(["s2.1", "fig2-closed"]),
)
def test_fast_policy_equals_spec_form_under_either_level(program, level, known, selection, confidence, mark):
    """Under both levels the fast policy is the spec form's, bit for bit, and the configured level decides.

    Where every rule at a state is a penalty rule the policy is uniform over the rules of least level, the
    level recomputed here from ``(k, n)`` by the textbook formulas: ``k/n``, or the Wilson lower bound at
    the configured confidence.
    """
    config = xol.PARPConfig(level=level, known=known, selection=selection, confidence=confidence, mark=mark)
    ag = xol.PARP(ACTS, config, seed=0)
    for _ in _drive([ag], program):
        for s in range(8):
            policy = ag.policy(s)
            assert policy == ag.policy_spec(s)
            row = ag.index.row(s, create=False)
            if row is None or any((row, ai) not in ag.penalty_rules for ai in range(len(ACTS))):
                continue
            model = [
                k / n if level == "point" else wilson_lower_textbook(k, n, confidence)
                for k, n in (ag.penalty_counts(row, ai) for ai in range(len(ACTS)))
            ]
            for ai, v in enumerate(model):
                assert math.isclose(ag.penalty_level(row, ai), v, rel_tol=1e-12, abs_tol=1e-15)
            least = [ai for ai, v in enumerate(model) if math.isclose(v, min(model), rel_tol=1e-12)]
            assert policy == {a: (1 / len(least) if ai in least else 0.0) for ai, a in enumerate(ACTS)}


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


# --- the Fig. 2 mark (PRJ-6, PRJ-7) ----------------------------------------------------


@pytest.mark.spec("PARP-2", "PRJ-6", "PRJ-7", "KNOW-2")
@settings(max_examples=300, deadline=None)
@given(programs, readings)
def test_fig2_judgment_equals_the_spec_form_after_every_episode(program, known):
    from xol import spec_forms

    ag = xol.PARP(ACTS, xol.PARPConfig(mark="fig2-closed", known=known), seed=0)
    selected: set = set()
    for rewarded in _drive([ag], program, selected):
        assert ag.rewarded_rules() == rewarded
        irrational = {r for r in ag.transitions if ag.cls[r] == IRRATIONAL}
        # KNOW-2: a known rule never selected can transit to an unmarked state, as a rewarded one can
        untried = set(ag.transitions) - selected
        expected = spec_forms.prj_closed(
            {r: set(succ) for r, succ in ag.transitions.items()}, ag.penalized, irrational, rewarded | untried
        )
        assert ag.penalty_rules == set(expected.rules) and ag.penalty_states == set(expected.states)
        for s in {r[0] for r in ag.transitions}:
            n_live = sum(
                1 for r in ag.transitions if r[0] == s and ag.cls[r] != IRRATIONAL and r not in ag.penalty_rules
            )
            assert ag.live[s] == n_live
        # Fig. 2 keeps PEN-1's rule mark, so k > 0 exactly for the penalty rules still (PARP-4)
        for r in ag.transitions:
            assert (ag.penalty_level(*r) > 0) == (r in ag.penalty_rules)
        for s in range(8):
            assert ag.policy(s) == ag.policy_spec(s)


class _SpecFig2PARP(xol.PARP):
    """PARP under ``mark="fig2-closed"`` in spec form: the judgment by ``spec_forms.prj_closed`` on a
    ``rewarded`` set of its own, the policy by ``policy_spec``."""

    def __init__(self, *args, **kwargs):
        self.won = set()
        self.tried = set()  # the rules of ended episodes
        super().__init__(*args, **kwargs)

    def end_episode(self, outcome, kind=None):
        last = self._trace[-1] if self._trace else None
        self.tried.update(self._trace)
        super().end_episode(outcome, kind)
        if outcome == "reward":
            self.won.add(last)
            self._recompute()  # the judgment again, now with the reward recorded

    def _recompute(self):
        from xol import spec_forms

        irrational = self.irrational_rules()
        T = {r: set(succ) for r, succ in self.transitions.items()}
        untried = set(T) - self.tried  # KNOW-2: known, never selected, can transit to an unmarked state
        judged = spec_forms.prj_closed(T, self.penalized, irrational, self.won | untried)
        self.penalty_rules, self.penalty_states = set(judged.rules), set(judged.states)
        self.live = defaultdict(int)
        for r in self.transitions:
            self.live[r[0]] += 0
            if r not in irrational and r not in self.penalty_rules:
                self.live[r[0]] += 1

    def _distribution(self, row):
        return self.policy_spec(self.index.observation(row))


@pytest.mark.spec("PARP-2", "PRJ-7", "AG-3", "AG-7", "KNOW-2")
@pytest.mark.parametrize("n_observations", [None, 12])
def test_fig2_parp_equals_its_spec_form_bit_for_bit_on_a_generated_world(n_observations):
    import numpy as np

    from tests.learners.strategies_learners import state_of
    from xol.sim.worlds import generate_world, run_trial

    world = generate_world(
        n_states=30, n_actions=3, branching=3, n_penalty=3, n_traps=2, n_observations=n_observations, seed=5
    )
    cfg = xol.PARPConfig(mark="fig2-closed")
    fast, spec = xol.PARP(3, cfg, seed=1), _SpecFig2PARP(3, cfg, seed=1)
    rngs = [np.random.default_rng(2), np.random.default_rng(2)]
    differs = 0
    for _ in range(300):
        results = [run_trial(world, ag, rng, 60) for ag, rng in zip((fast, spec), rngs)]
        assert results[0] == results[1]
        assert (fast.penalty_rules, fast.penalty_states) == (spec.penalty_rules, spec.penalty_states)
        assert state_of(fast) == state_of(spec)  # tables, episode and generator state
        differs += set(_full(fast).states) != fast.penalty_states
    assert differs > 0  # the two marks do differ on this world


# --- Fig. 2 as written, kept current (PRJ-8, PARP-6) ------------------------------------------


@pytest.mark.spec("PARP-2", "PARP-6", "PRJ-8")
def test_literal_mark_is_lifted_by_a_rule_turning_rational_and_only_upstream_is_judged_again():
    # xa·ya ends in a penalty: no rule is rational, so x and y are both marked (PRJ-8) and xa
    # leads to the marked y.  A reward for xb makes x safe again; a reward for yb then makes y
    # safe, and frees xa.  Each time only the region upstream of the change is judged again.
    ag = xol.PARP(["a", "b"], xol.PARPConfig(mark="fig2-literal", known="selected"), seed=0)
    for episode, outcome, rules, states, revisited in [
        ([("x", "a"), ("y", "a")], "penalty", {("x", "a"), ("y", "a")}, {"x", "y"}, 0),
        ([("x", "b")], "reward", {("x", "a"), ("y", "a")}, {"y"}, 1),
        ([("y", "b")], "reward", {("y", "a")}, set(), 2),
    ]:
        for s, a in episode:
            ag.take(s, a)
        ag.end_episode(outcome)
        assert ag.judgment() == (rules, states)
        assert (ag.revisited, ag.recomputations) == (revisited, 0)


@pytest.mark.spec("PARP-2", "PARP-6", "PRJ-8", "AG-6")
@pytest.mark.parametrize("n_observations", [None, 12])
def test_literal_incremental_judgment_equals_full_recomputation_on_a_generated_world(n_observations):
    import numpy as np

    from tests.learners.strategies_learners import state_of
    from xol.sim.worlds import generate_world, run_trial

    world = generate_world(
        n_states=30, n_actions=3, branching=3, n_penalty=3, n_traps=2, n_observations=n_observations, seed=5
    )
    cfg = xol.PARPConfig(mark="fig2-literal")
    inc, full = xol.PARP(3, cfg, seed=1), xol.PARP(3, cfg, seed=1)
    full._full_recompute = True
    rngs = [np.random.default_rng(2), np.random.default_rng(2)]
    for _ in range(300):
        results = [run_trial(world, ag, rng, 60) for ag, rng in zip((inc, full), rngs)]
        # the same judgment, hence the same policy and the same draws
        assert results[0] == results[1]
        assert (inc.penalty_rules, inc.penalty_states) == (full.penalty_rules, full.penalty_states)
        assert state_of(inc) == state_of(full) and inc.memory() == full.memory()
    assert inc.revisited > 0 and inc.recomputations == 0 and full.recomputations == 300
