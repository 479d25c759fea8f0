"""The fast paths of Improved PARP and PAPS equal their spec forms, bit for bit (L-8, AG-3, IPARP-8).

Two agents with the same seed, one built inside :func:`xol.fast_paths.spec_paths`
(``act_spec``, ``policy_spec``, ``_learn_spec`` on the numpy tables), are driven
by the same random program of ``act``, ``take``, ``end_episode`` and
``reset_episode``; after every step their actions, tables, episodes and
generator states must be identical.  The helpers of :mod:`xol.fast_paths`
are checked against the core functions they stand in for.
"""

import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol
from tests import strategies as S
from tests.learners.strategies_learners import state_of
from xol import spec_forms
from xol.fast_paths import COUNT_LIMIT, prj_episode_rows, prj_episode_rows_fig2, rational_positions, spec_paths, walk_of

ACTS = ["a", "b", "c"]
FEW = ["x", "y", "z", 0]

op = st.one_of(
    st.tuples(st.just("act"), st.sampled_from(FEW)),
    st.tuples(st.just("act"), st.sampled_from(FEW)),
    st.tuples(st.just("take"), st.sampled_from(FEW), st.sampled_from(ACTS)),
    st.tuples(st.just("end"), st.sampled_from(["reward", "penalty", "penalty"])),
    st.tuples(st.just("reset")),
    st.tuples(st.just("pickle")),
)
programs = st.lists(op, min_size=20, max_size=150)

CONFIGS = {
    xol.ImprovedPARP: [
        xol.ImprovedPARPConfig(gamma=g, selection=m, counting=c, known=k)
        for g in (0.0, 1 / 3, 0.5, 0.8, 1.0)
        for m in ("ps", "rpm")
        for c in ("selections", "once")
        for k in ("actions", "selected")  # KNOW-1, KNOW-3
    ],
    xol.PAPS: [None, xol.PAPSConfig(penalty=3.0, ratio=0.5), xol.PAPSConfig(known="selected")],
}
#: The same learners under the two Fig. 2 marks (PRJ-6, PRJE-7, PRJE-8).
FIG2_CONFIGS = {
    mark: {
        xol.ImprovedPARP: [
            xol.ImprovedPARPConfig(gamma=g, selection=m, counting=c, mark=mark, known=k)
            for g in (0.0, 1 / 3, 0.8, 1.0)
            for m in ("ps", "rpm")
            for c in ("selections", "once")
            for k in ("actions", "selected")
        ],
        xol.PAPS: [
            xol.PAPSConfig(mark=mark),
            xol.PAPSConfig(penalty=3.0, ratio=0.5, mark=mark),
            xol.PAPSConfig(mark=mark, known="selected"),
        ],
    }
    for mark in ("fig2-closed", "fig2-literal")
}


def _pair(cls, config, seed, observations=None):
    fast = cls(ACTS, config, seed=seed, observations=observations)
    with spec_paths():
        spec = cls(ACTS, config, seed=seed, observations=observations)
    assert not fast._plain and spec._plain and spec._spec_paths
    return fast, spec


def _drive(fast, spec, program, states=FEW, *, policy_spec=True):
    """Run ``program`` on both agents; after every step their state and policies must be the same."""
    for o in program:
        if o[0] == "act":
            assert fast.act(o[1]) == spec.act(o[1])
        elif o[0] == "take":
            fast.take(o[1], o[2])
            spec.take(o[1], o[2])
        elif o[0] == "end":
            if not fast.episode:
                continue
            fast.end_episode(o[1])
            spec.end_episode(o[1])
        elif o[0] == "pickle":  # the derived data is not pickled, and is rebuilt
            fast = pickle.loads(pickle.dumps(fast))
        else:
            fast.reset_episode()
            spec.reset_episode()
        assert state_of(fast) == state_of(spec)
        for s in states:
            assert fast.policy(s) == spec.policy(s)
            if policy_spec:
                assert fast.policy(s) == spec.policy_spec(s)
    return fast, spec


@pytest.mark.spec(
    "AG-3",
    "AG-4",
    "AG-7",
    "IPARP-1",
    "IPARP-2",
    "IPARP-3",
    "IPARP-4",
    "PAPS-1",
    "PAPS-2",
    "PAPS-3",
    "PAPS-4",
    "PSL-2",
    "SEL-7",
)
@pytest.mark.parametrize("cls", [xol.ImprovedPARP, xol.PAPS], ids=lambda c: c.__name__)
@settings(max_examples=80)
@given(data=st.data(), program=programs, seed=st.integers(0, 2**16))
def test_fast_and_spec_paths_agree_after_every_step(cls, data, program, seed):
    fast, spec = _pair(cls, data.draw(st.sampled_from(CONFIGS[cls])), seed)
    _drive(fast, spec, program)


@pytest.mark.spec("PRJ-6", "PRJE-7", "PRJE-8", "IPARP-2", "PAPS-1", "AG-3", "AG-7", "SEL-7")
@pytest.mark.parametrize("mark", ["fig2-closed", "fig2-literal"])
@pytest.mark.parametrize("cls", [xol.ImprovedPARP, xol.PAPS], ids=lambda c: c.__name__)
@settings(max_examples=80)
@given(data=st.data(), program=programs, seed=st.integers(0, 2**16))
def test_fast_and_spec_paths_agree_under_the_fig2_marks(cls, mark, data, program, seed):
    # Actions, tables, episode and generator state after every step, as above.
    fast, spec = _pair(cls, data.draw(st.sampled_from(FIG2_CONFIGS[mark][cls])), seed)
    assert fast.config.mark == spec.config.mark == mark
    _drive(fast, spec, program)


@pytest.mark.spec("AG-3", "AG-8", "IPARP-4", "PAPS-3")
@pytest.mark.parametrize("cls", [xol.ImprovedPARP, xol.PAPS], ids=lambda c: c.__name__)
@settings(max_examples=30)
@given(
    program=st.lists(
        st.one_of(
            st.tuples(st.just("act"), st.integers(0, 3)),
            st.tuples(st.just("take"), st.integers(0, 3), st.sampled_from(ACTS)),
            st.tuples(st.just("end"), st.sampled_from(["reward", "penalty"])),
        ),
        min_size=20,
        max_size=150,
    ),
    seed=st.integers(0, 2**16),
)
def test_fast_path_on_a_declared_count_space(cls, program, seed):
    # Rows are the observations themselves: the path that skips the index lookup.
    fast, spec = _pair(cls, None, seed, observations=4)
    _drive(fast, spec, program, states=[0, 1, 2, 3])


@pytest.mark.spec("AG-3", "IPARP-4", "PAPS-3")
@pytest.mark.parametrize("cls", [xol.ImprovedPARP, xol.PAPS], ids=lambda c: c.__name__)
def test_tables_written_in_place_are_seen_after_tables_changed(cls):
    fast, spec = _pair(cls, None, 3)
    program = [("act", "x"), ("act", "y"), ("end", "reward"), ("act", "x"), ("act", "y"), ("end", "penalty")]
    fast, spec = _drive(fast, spec, program)
    for ag in (fast, spec):
        table = ag.cls if cls is xol.ImprovedPARP else ag.marked
        table[ag.rule("x", "a")] = 2 if cls is xol.ImprovedPARP else True
        ag.weights[ag.rule("x", "a")] = 5.0
        ag.tables_changed()
    _drive(fast, spec, [("act", "x")] * 30 + [("end", "penalty")] + [("act", "x")] * 10)


@pytest.mark.spec("AG-3", "IPARP-4")
def test_a_table_replaced_by_assignment_is_seen():
    fast, spec = _pair(xol.ImprovedPARP, None, 4)
    fast, spec = _drive(fast, spec, [("act", "x"), ("end", "reward")])
    for ag in (fast, spec):
        cls = ag.cls.copy()
        cls[ag.rule("x", "b")] = 2  # xb rational too
        ag.cls = cls
        w = ag.weights.copy()
        w[ag.rule("x", "b")] = 3.0
        ag.weights = w
    assert fast.policy("x")["b"] > 0
    _drive(fast, spec, [("act", "x")] * 30)


@pytest.mark.spec("IPARP-4", "PAPS-3")
@pytest.mark.parametrize("cls", [xol.ImprovedPARP, xol.PAPS], ids=lambda c: c.__name__)
def test_a_subclass_that_overrides_a_hook_takes_the_plain_path(cls):
    class Counted(cls):
        calls = 0

        def _record(self, row, ai):
            type(self).calls += 1
            super()._record(row, ai)

    ag = Counted(ACTS, seed=0)
    assert ag._plain
    ag.act("x")
    ag.take("x", "a")
    assert Counted.calls == 2


@pytest.mark.spec("IPARP-8")
@pytest.mark.parametrize("spec", [False, True], ids=["fast", "spec"])
def test_a_count_at_the_int32_bound_refuses_one_more_selection(spec):
    if spec:
        with spec_paths():
            ag = xol.ImprovedPARP(["a"], seed=0)
    else:
        ag = xol.ImprovedPARP(["a"], seed=0)
    assert ag.n.dtype == np.int32 and ag.n_penalty.dtype == np.int32
    ag.take("x", "a")
    ag.n[ag.rule("x", "a")] = COUNT_LIMIT  # 2**31 - 1: the largest count an int32 holds
    ag.tables_changed()
    before = state_of(ag)
    for step in (lambda: ag.act("x"), lambda: ag.take("x", "a")):
        with pytest.raises(xol.SpecError, match="IPARP-8"):
            step()
        after = state_of(ag)
        assert after[0] == before[0] and after[1] == before[1]  # tables and episode unchanged
    ag.end_episode("penalty")  # the episode so far still ends normally
    assert int(ag.n_penalty[ag.rule("x", "a")]) == 1


# --- the helpers against the core -------------------------------------------------


def _rows_of(episode):
    index = {}
    rows = [index.setdefault(s, len(index)) for s, _ in episode]
    acts = {}
    return [(r, acts.setdefault(a, len(acts))) for r, (_, a) in zip(rows, episode)], index, acts


@pytest.mark.spec("DET-1", "DET-2", "DET-3", "RAT-1")
@given(S.loopy_episodes)
def test_rational_positions_is_the_detour_free_path(ep):
    trace, _, _ = _rows_of(ep)
    assert rational_positions(trace) == xol.detour_free_path(ep) == spec_forms.detour_free_path(ep)


@pytest.mark.spec("PRJE-1", "PRJE-2", "PRJE-3", "PRJE-4", "PRJE-7")
@pytest.mark.parametrize(
    "rows, core, spec",
    [
        (prj_episode_rows, xol.prj_episode, spec_forms.prj_episode),
        (prj_episode_rows_fig2, xol.prj_episode_closed, spec_forms.prj_episode_closed),
    ],
    ids=["s2.1", "fig2-closed"],
)
@given(S.prj_episode_inputs())
def test_prj_episode_rows_is_prj_episode(rows, core, spec, inputs):
    episode, known, penalty, irrational = inputs
    # Rows and action indices for every state and action in play.
    states = sorted({s for s, _ in known | penalty | irrational}, key=repr)
    actions = sorted({a for _, a in known | penalty | irrational}, key=repr)
    row = {s: i for i, s in enumerate(states)}
    ai = {a: i for i, a in enumerate(actions)}
    enc = lambda r: (row[r[0]], ai[r[1]])  # noqa: E731
    trace = [enc(r) for r in episode]
    ep_rules = set(episode)
    ep_states = {s for s, _ in episode}
    at_states = {r for r in known | penalty | irrational if r[0] in ep_states} | ep_rules
    live = {row[s]: 0 for s in ep_states}
    for r in at_states:
        if r not in irrational and r not in penalty:
            live[row[r[0]]] += 1
    got = rows(trace, live, {enc(r) for r in ep_rules & penalty}, {enc(r) for r in ep_rules & irrational})
    expected = core(episode, known, penalty, irrational)
    assert got == {enc(r) for r in expected}
    assert expected == spec(episode, known, penalty, irrational)


@pytest.mark.spec("SEL-7", "AG-3")
@given(
    st.lists(st.sampled_from([0.0, 0.0, 0.1, 0.2, 1 / 3, 0.5, 1.0, 1e-300]), min_size=1, max_size=7).filter(
        lambda w: sum(w) > 0
    ),
    st.floats(0.0, 1.0, exclude_max=True),
)
def test_the_walk_draws_what_sample_draws(weights, u):
    total = sum(weights)
    dist = {i: w / total for i, w in enumerate(weights)}

    class Fixed(np.random.Generator):  # one draw, u
        def __init__(self):
            super().__init__(np.random.PCG64(0))

        def random(self, *args, **kwargs):
            return u

    for cumulative, ai in walk_of(list(dist.values())):  # noqa: B007 - ai, the step selected, is read after the loop
        if u < cumulative:
            break
    assert ai == xol.sample(dist, Fixed())
