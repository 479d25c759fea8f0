"""Invariants of the core, stated in the spec, checked on generated inputs."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

import xol
from tests import strategies as S
from xol.prj import penalty_states
from xol.prj_episode import episode_transitions


@pytest.mark.spec("DET-3")
@given(S.episodes)
def test_path_states_distinct_and_positions_increase(ep):
    path = xol.detour_free_path(ep)
    states = [ep[p][0] for p in path]
    assert len(set(states)) == len(states)
    assert path == sorted(set(path)) and path[-1] == len(ep) - 1
    assert path[0] == max(i for i, r in enumerate(ep) if r[0] == ep[0][0])


@pytest.mark.spec("DET-4", "DET-5")
@given(S.episodes)
def test_detours_cover_exactly_the_off_path_positions(ep):
    path = set(xol.detour_free_path(ep))
    ds = xol.detours(ep)
    covered = [i for a, b in ds for i in range(a, b)]
    assert sorted(covered) == [i for i in range(len(ep)) if i not in path]
    assert len(covered) == len(set(covered))
    for (_, b), nxt in zip(ds, ds[1:]):
        assert b < nxt[0]  # maximal: separated by at least one path position
    for a, b in ds:
        assert a < b and b in path  # each detour is followed by a path position
        assert ep[a][0] == ep[b][0]  # starts at the state of that position


def _closure_step(T, penalized, irrational, P):
    """One application of PEN-1/PEN-2 to the rule set P."""
    known = set(T) | set(penalized) | set(irrational)
    states = penalty_states(known, frozenset(P), frozenset(irrational))
    return frozenset(penalized) | {r for r in known if T.get(r, set()) & states}


@pytest.mark.spec("PRJ-2")
@given(S.prj_inputs())
def test_prj_is_a_fixpoint(args):
    T, pen, irr = args
    j = xol.prj(T, pen, irr)
    assert _closure_step(T, pen, irr, j.rules) == j.rules
    known = set(T) | set(pen) | set(irr)
    assert j.states == penalty_states(known, j.rules, frozenset(irr))


small_prj_inputs = st.tuples(
    st.dictionaries(
        st.tuples(st.sampled_from("xyz"), st.sampled_from("ab")),
        st.frozensets(st.sampled_from("xyzw"), max_size=2),
        max_size=6,
    ),
    st.frozensets(st.tuples(st.sampled_from("xyz"), st.sampled_from("ab")), max_size=2),
    st.frozensets(st.tuples(st.sampled_from("xyz"), st.sampled_from("ab")), max_size=2),
)


@pytest.mark.spec("PRJ-2")
@given(small_prj_inputs)
def test_prj_is_the_least_fixpoint_by_brute_force(args):
    # Enumerate every set of known rules; among the closed ones (fixpoints of
    # PEN-1/PEN-2), PRJ's answer must be contained in all, and be one of them.
    T, pen, irr = args
    known = sorted(set(T) | pen | irr)
    fixpoints = []
    for mask in range(1 << len(known)):
        P = frozenset(r for i, r in enumerate(known) if mask >> i & 1)
        if _closure_step(T, pen, irr, P) == P:
            fixpoints.append(P)
    j = xol.prj(T, pen, irr)
    assert j.rules in fixpoints
    assert all(j.rules <= F for F in fixpoints)


@pytest.mark.spec("PRJ-2")
def test_least_not_greatest_on_a_cycle():
    # x <-> y with no penalty: {xa, ya} is closed too, but the least is empty
    T = {("x", "a"): {"y"}, ("y", "a"): {"x"}}
    assert _closure_step(T, set(), set(), frozenset(T)) == frozenset(T)
    assert xol.prj(T, set()).rules == frozenset()


@pytest.mark.spec("PRJ-5")
@given(S.prj_inputs(), st.data())
def test_prj_monotone_in_penalized(args, data):
    T, pen, irr = args
    more = pen | data.draw(S.subset_of(list(T)))
    small, big = xol.prj(T, pen, irr), xol.prj(T, more, irr)
    assert small.rules <= big.rules and small.states <= big.states


@pytest.mark.spec("PRJ-5")
@given(S.prj_inputs(), st.data())
def test_more_irrational_never_fewer_penalty_rules(args, data):
    T, pen, irr = args
    more = irr | data.draw(S.subset_of(list(T)))
    assert xol.prj(T, pen, irr).rules <= xol.prj(T, pen, more).rules


@pytest.mark.spec("PRJE-5")
def test_prj_episode_takes_no_transitions_beyond_the_episode():
    # PRJE-5 is structural: the only graph PRJ[episode] sees is the episode.
    import inspect

    assert list(inspect.signature(xol.prj_episode).parameters) == [
        "episode",
        "known_rules",
        "penalty_rules",
        "irrational",
    ]


@pytest.mark.spec("PRJE-2")
@given(S.prj_episode_inputs())
def test_prj_episode_subset_of_prj_on_the_episode_graph(args):
    ep, known, _, irr = args
    own = xol.prj(episode_transitions(ep), {ep[-1]}, irr & set(ep))
    assert xol.prj_episode(ep, known, frozenset(), irr & set(ep)) <= own.rules


@pytest.mark.spec("PRJE-3", "PRJE-4")
@given(S.episodes, st.data())
def test_prj_episode_equals_prj_when_known_rules_are_the_episodes(ep, data):
    irr = data.draw(S.subset_of(ep))
    own = xol.prj(episode_transitions(ep), {ep[-1]}, irr)
    assert xol.prj_episode(ep, set(ep), frozenset(), irr) == own.rules


@pytest.mark.spec("PRJE-4")
@given(S.prj_episode_inputs())
def test_prj_episode_returns_only_episode_rules_and_the_last(args):
    ep, known, pen, irr = args
    out = xol.prj_episode(ep, known, pen, irr)
    assert ep[-1] in out and out <= set(ep)


@pytest.mark.spec("PRJE-3")
@given(S.prj_episode_inputs(), st.data())
def test_prj_episode_monotone_in_prior_penalty_and_irrational(args, data):
    ep, known, pen, irr = args
    more_pen = pen | data.draw(S.subset_of(known))
    more_irr = irr | data.draw(S.subset_of(known))
    base = xol.prj_episode(ep, known, pen, irr)
    assert base <= xol.prj_episode(ep, known, more_pen, irr)
    assert base <= xol.prj_episode(ep, known, pen, more_irr)


@pytest.mark.spec("PL-1", "PL-2", "PL-6")
@given(st.lists(st.tuples(S.loopy_episodes, st.data()), max_size=6))
def test_bookkeeping_keeps_pl_in_unit_interval(runs):
    from collections import Counter

    N, Np = Counter(), Counter()
    for ep, data in runs:
        N.update(ep)
        Np.update(xol.np_increments(ep, data.draw(S.subset_of(ep))))
        for r in N:
            assert 0.0 <= xol.penalty_level(Np[r], N[r]) <= 1.0


@pytest.mark.spec("RAT-2", "RAT-3")
@given(st.lists(S.loopy_episodes, max_size=6))
def test_classification_is_monotone_and_disjoint(eps):
    prev = xol.Classification()
    for i in range(1, len(eps) + 1):
        c = xol.classify(eps[:i])
        assert prev.rational <= c.rational
        assert not (c.rational & c.irrational)
        assert c.rational | c.irrational == {r for e in eps[:i] for r in e}
        prev = c


@pytest.mark.spec("PS-4")
@given(st.integers(0, 12), st.integers(1, 60), st.fractions(min_value=1, max_value=1000))
def test_bound_holds_exactly(L, W, R):
    # PS-4 is about exact credits: R * (1/(L+1))**k in rationals
    from fractions import Fraction

    r = Fraction(1, L + 1)
    credits = [R * r ** (W - 1 - i) for i in range(W)]
    assert xol.satisfies_rationality(credits, L)


@pytest.mark.spec("PS-4")
@given(st.integers(0, 8), st.integers(1, 60), S.rewards)
def test_bound_just_below_one_over_l_plus_one(L, W, R):
    # slightly under the bound, the margin dwarfs float rounding
    ratio = (1.0 - 1e-9) / (L + 1)
    assert xol.satisfies_rationality(xol.ps_credits(W, R, ratio), L)


@pytest.mark.spec("PS-3", "PS-4")
@given(st.integers(1, 8), st.integers(3, 30))
def test_above_the_bound_fails_for_long_episodes(L, W):
    # ratio well above 1/(L+1): i = 1 fails once the tail sum is long enough
    ratio = min(1.0, 2.0 / (L + 1))
    if L * sum(ratio**k for k in range(1, W)) >= 1.0:
        assert not xol.satisfies_rationality(xol.ps_credits(W, 1.0, ratio), L)
