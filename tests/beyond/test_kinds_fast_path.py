"""Improved PARP's fast path with penalty kinds equals its spec form, bit for bit (spec/beyond.md KIND-8).

A fast agent and one built inside :func:`xol.fast_paths.spec_paths` (``act_spec``,
``_policy_kinds_row`` over :func:`xol.kinds.kinds_policy`, ``_learn_kinds``), with the
same configuration and seed, are driven by the same random program of ``act``,
``take``, penalties of each kind, rewards, ``set_gamma`` (numbers and per-kind
mappings), ``reset_episode`` and pickling (the one-kind programs of
``tests/property/test_fast_paths.py``, with the penalty kinds and ``set_gamma``
added); after every step their actions, tables, episodes, generator states and
policies must be identical.  A second test writes a
row's tables directly and compares the policy and the sampling walk there, where
the lexicographic fallback (KIND-5) and its ties are common.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol
from tests.learners.strategies_learners import state_of
from tests.property.test_fast_paths import _drive as drive_one_kind
from tests.property.test_fast_paths import _pair as pair_one_kind
from xol.fast_paths import spec_paths, walk_of

ACTS = ["a", "b", "c"]
FEW = ["x", "y", "z", 0]
KINDS = ("p", "q", "r")
CUTS = [0.0, 1 / 3, 0.5, 0.8, 1.0]


@st.composite
def gammas(draw, n):
    """A cut for ``n`` kinds: one number, or a mapping kind -> number (KIND-2)."""
    if draw(st.booleans()):
        return draw(st.sampled_from(CUTS))
    return {k: draw(st.sampled_from(CUTS)) for k in KINDS[:n]}


@st.composite
def configs(draw):
    n = draw(st.integers(1, 3))
    return xol.ImprovedPARPConfig(
        kinds=KINDS[:n],
        gamma=draw(gammas(n)),
        selection=draw(st.sampled_from(["ps", "rpm"])),
        counting=draw(st.sampled_from(["selections", "once"])),
        known=draw(st.sampled_from(["actions", "selected"])),  # KNOW-1, KNOW-3
    )


def ops(states):
    return st.lists(
        st.one_of(
            st.tuples(st.just("act"), st.sampled_from(states)),
            st.tuples(st.just("act"), st.sampled_from(states)),
            st.tuples(st.just("act"), st.sampled_from(states)),
            st.tuples(st.just("take"), st.sampled_from(states), st.sampled_from(ACTS)),
            st.tuples(st.just("end"), st.just("reward")),
            st.tuples(st.just("penalty"), st.integers(0, 2)),  # the kind's index, modulo the kinds configured
            st.tuples(st.just("penalty"), st.integers(0, 2)),
            st.tuples(st.just("gamma"), gammas(3)),
            st.tuples(st.just("reset")),
            st.tuples(st.just("pickle")),
        ),
        min_size=20,
        max_size=150,
    )


def _pair(config, seed, observations=None):
    return pair_one_kind(xol.ImprovedPARP, config, seed, observations)


def _drive(fast, spec, program, states):
    """The one-kind programs' driver, with penalties of a kind and ``set_gamma`` added."""
    kinds = fast.kinds
    for o in program:
        if o[0] == "penalty":
            if not fast.episode:
                continue
            fast.end_episode("penalty", kinds[o[1] % len(kinds)])
            spec.end_episode("penalty", kinds[o[1] % len(kinds)])
        elif o[0] == "gamma":  # a mapping is cut down to the kinds configured (GAM-1)
            g = o[1] if not isinstance(o[1], dict) else {k: o[1][k] for k in kinds}
            fast.set_gamma(g)
            spec.set_gamma(g)
        else:  # act, take, a reward, reset_episode, pickling the fast agent; compared after the step
            fast, spec = drive_one_kind(fast, spec, [o], states)
            continue
        assert state_of(fast) == state_of(spec)
        for s in states:
            assert fast.policy(s) == spec.policy(s) == spec.policy_spec(s) == fast.policy_spec(s)
        assert fast.gamma == spec.gamma and fast.gammas == spec.gammas
    for s in states:  # the one-kind driver compares policy_spec of the spec agent only
        assert fast.policy_spec(s) == spec.policy(s)
    return fast, spec


@pytest.mark.spec("KIND-3", "KIND-4", "KIND-5", "KIND-8", "GAM-2", "GAM-3")
@settings(max_examples=120, deadline=None)
@given(config=configs(), program=ops(FEW), seed=st.integers(0, 2**16))
def test_fast_and_spec_paths_with_kinds_agree_after_every_step(config, program, seed):
    _drive(*_pair(config, seed), program, FEW)


@pytest.mark.spec("KIND-8", "AG-8")
@settings(max_examples=40, deadline=None)
@given(config=configs(), program=ops([0, 1, 2, 3]), seed=st.integers(0, 2**16))
def test_fast_path_with_kinds_on_a_declared_count_space(config, program, seed):
    # Rows are the observations themselves: the path of act that skips the index lookup.
    _drive(*_pair(config, seed, observations=4), program, [0, 1, 2, 3])


# --- one row's tables, written directly ----------------------------------------------


@st.composite
def rows(draw, m=4):
    """One row of tables for ``m`` actions and 2 or 3 kinds: small counts, so that levels tie often."""
    n_kinds = draw(st.integers(2, 3))
    n = draw(st.lists(st.sampled_from([0, 1, 2, 4]), min_size=m, max_size=m))
    np_k = [[draw(st.integers(0, k)) for k in n] for _ in range(n_kinds)]
    cls = draw(st.lists(st.sampled_from([0, 1, 2, 2]), min_size=m, max_size=m))
    weights = draw(st.lists(st.sampled_from([0.0, 0.0, 0.25, 1.0, 3.0]), min_size=m, max_size=m))
    return n, np_k, cls, weights


@pytest.mark.spec("KIND-4", "KIND-5", "KIND-8")
@settings(max_examples=300, deadline=None)
@given(rows(), st.data())
def test_the_policy_and_walk_at_a_row_equal_the_spec_form(row, data):
    n, np_k, cls, weights = row
    m, n_kinds = len(n), len(np_k)
    kinds = KINDS[:n_kinds]
    config = xol.ImprovedPARPConfig(
        kinds=kinds,
        gamma={k: data.draw(st.sampled_from(CUTS)) for k in kinds},
        selection=data.draw(st.sampled_from(["ps", "rpm"])),
    )
    fast = xol.ImprovedPARP(m, config, seed=0, observations=1)
    with spec_paths():
        spec = xol.ImprovedPARP(m, config, seed=0, observations=1)
    for ag in (fast, spec):
        ag.n[0] = n
        ag.cls[0] = cls
        ag.weights[0] = weights
        for j in range(n_kinds):
            getattr(ag, f"n_penalty_{j}")[0] = np_k[j]
        ag.tables_changed()
    expected = spec.policy(0)
    assert expected == spec.policy_spec(0) == spec._policy_kinds_row(0)
    assert fast.policy(0) == expected
    fast._rebuild()
    assert fast._walk(0) == walk_of(list(expected.values()))
    # The same draws select the same actions (the walk kept, or not, between them).
    assert [fast.act(0) for _ in range(12)] == [spec.act(0) for _ in range(12)]
    assert np.array_equal(fast.n, spec.n)


# --- the lexicographic fallback, reasoned from KIND-5 ------------------------------------


def _one_step(ag, action, outcome, kind=None, times=1):
    for _ in range(times):
        ag.take("x", action)
        ag.end_episode(outcome, kind)


@pytest.mark.spec("KIND-5", "KIND-8")
@pytest.mark.parametrize("spec", [False, True], ids=["fast", "spec"])
def test_the_fallback_breaks_a_tie_of_the_important_kind_by_the_next(spec):
    # gamma 0: a rule with any penalty of any kind is a penalty rule, so at x there is no candidate.
    # One-step episodes: the judged rule is the episode's only rule, its Np_k grows by one.
    #   a: penalty q once, then 1 reward  -> N 2,  (PL_p, PL_q) = (0, 1/2)
    #   b: penalty q once, then 3 rewards -> N 4,  (0, 1/4)
    #   c: penalty p once, then 9 rewards -> N 10, (1/10, 0)
    # Least vector: b, whose first level ties a's (0) and whose second is less.  The levels summed
    # (or one merged kind, 1/10 against 1/4) would take c instead.
    config = xol.ImprovedPARPConfig(kinds=("p", "q"), gamma=0.0)
    if spec:
        with spec_paths():
            ag = xol.ImprovedPARP(ACTS, config, seed=0)
    else:
        ag = xol.ImprovedPARP(ACTS, config, seed=0)
    _one_step(ag, "a", "penalty", "q")
    _one_step(ag, "a", "reward")
    _one_step(ag, "b", "penalty", "q")
    _one_step(ag, "b", "reward", times=3)
    _one_step(ag, "c", "penalty", "p")
    _one_step(ag, "c", "reward", times=9)
    assert ag.policy("x") == {"a": 0.0, "b": 1.0, "c": 0.0}
    assert [ag.act("x") for _ in range(5)] == ["b"] * 5
    ag.reset_episode()
    # b selected 5 more times, its N is 9 and its vector (0, 1/9); a second rule of vector (0, 1/9):
    # a, with 7 more rewards (N 9, Np_q 1).  Now a and b tie in every kind: 1/2 each.
    _one_step(ag, "a", "reward", times=7)
    assert ag.policy("x") == {"a": 0.5, "b": 0.5, "c": 0.0}


@pytest.mark.spec("KIND-8")
def test_a_subclass_with_kinds_that_overrides_a_hook_takes_the_plain_path():
    class Counted(xol.ImprovedPARP):
        calls = 0

        def _record(self, row, ai):
            type(self).calls += 1
            super()._record(row, ai)

    config = xol.ImprovedPARPConfig(kinds=("p", "q"), gamma=0.5)
    ag = Counted(ACTS, config, seed=1)
    fast = xol.ImprovedPARP(ACTS, config, seed=1)
    assert ag._plain and not fast._plain
    for t in range(60):
        assert ag.act(FEW[t % 3]) == fast.act(FEW[t % 3])
        if t % 4 == 3:
            for x in (ag, fast):
                if t % 8 == 3:
                    x.end_episode("penalty", "q" if t % 16 == 3 else "p")
                else:
                    x.end_episode("reward")
    assert Counted.calls == 60
    assert state_of(ag) == state_of(fast)


@pytest.mark.spec("KIND-4", "KIND-8", "IPARP-4")
@pytest.mark.parametrize("kinds", [True, False], ids=["kinds", "one kind"])
def test_an_outside_choice_that_lowers_a_level_below_its_cut_is_seen_by_the_next_act(kinds):
    # gamma (of kind q) = 1/3.  a: rewarded and penalised (of kind q) once each in one-step episodes,
    # N 2 and PL 1/2 > 1/3: a penalty rule; b rewarded once: the only candidate, and act takes it.
    # Then take(x, a): N 3, PL 1/3, no longer above the cut, so a is a candidate again and the
    # roulette is over a and b (weights 1 and 1): a kept walk over b alone would be wrong (KIND-8,
    # and L-8 for the one-kind learner).
    if kinds:
        config, kind = xol.ImprovedPARPConfig(kinds=("p", "q"), gamma={"p": 0.0, "q": 1 / 3}), "q"
    else:
        config, kind = xol.ImprovedPARPConfig(gamma=1 / 3), None
    fast = xol.ImprovedPARP(ACTS, config, seed=3)
    with spec_paths():
        spec = xol.ImprovedPARP(ACTS, config, seed=3)
    for ag in (fast, spec):
        _one_step(ag, "a", "reward")
        _one_step(ag, "a", "penalty", kind)
        _one_step(ag, "b", "reward")
        assert ag.policy("x") == {"a": 0.0, "b": 1.0, "c": 0.0}
        assert ag.act("x") == "b"
        ag.reset_episode()
        ag.take("x", "a")
        assert ag.penalty_level("x", "a", kind=kind) == 1 / 3
        assert ag.policy("x") == {"a": 0.5, "b": 0.5, "c": 0.0}
    acts = [fast.act("x") for _ in range(20)]
    assert acts == [spec.act("x") for _ in range(20)]
    assert "a" in acts and "b" in acts


@pytest.mark.spec("GAM-1", "GAM-2", "KIND-8")
def test_a_per_kind_cut_set_between_two_acts_rules_the_next_one():
    # a: rewarded, then penalised (kind q): N 2, PL_q 1/2 <= 0.8, the only candidate; act takes it
    # (N 3, PL_q 1/3).  set_gamma lowers gamma_q to 0.3: a is now a penalty rule, no candidate is
    # left, and the least vectors are b's and c's (0, 0), never selected: 1/2 each (KIND-5, GAM-2).
    config = xol.ImprovedPARPConfig(kinds=("p", "q"), gamma=0.8)
    fast = xol.ImprovedPARP(ACTS, config, seed=2)
    with spec_paths():
        spec = xol.ImprovedPARP(ACTS, config, seed=2)
    for ag in (fast, spec):
        _one_step(ag, "a", "reward")
        _one_step(ag, "a", "penalty", "q")
        assert ag.act("x") == "a"
        ag.set_gamma({"p": 0.8, "q": 0.3})
        assert ag.policy("x") == {"a": 0.0, "b": 0.5, "c": 0.5}
    acts = [fast.act("x") for _ in range(20)]
    assert acts == [spec.act("x") for _ in range(20)]
    assert set(acts) == {"b", "c"}
