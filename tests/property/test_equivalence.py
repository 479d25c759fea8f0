"""Every reference function equals its literal spec form on generated inputs."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

import xol
from tests import strategies as S
from xol import spec_forms


@pytest.mark.spec("DET-1", "DET-2", "DET-3")
@given(S.episodes)
def test_path(ep):
    assert xol.detour_free_path(ep) == spec_forms.detour_free_path(ep)


@pytest.mark.spec("DET-1", "DET-2", "DET-3", "DET-4")
@given(S.loopy_episodes)
def test_path_and_detours_on_loopy_episodes(ep):
    assert xol.detour_free_path(ep) == spec_forms.detour_free_path(ep)
    assert xol.detours(ep) == spec_forms.detours(ep)


@pytest.mark.spec("DET-4")
@given(S.episodes)
def test_detours(ep):
    assert xol.detours(ep) == spec_forms.detours(ep)


@pytest.mark.spec("RAT-1")
@given(S.episodes)
def test_rational_rules(ep):
    assert xol.rational_rules(ep) == spec_forms.rational_rules(ep)


@pytest.mark.spec("RAT-2", "RAT-3", "RAT-4")
@given(st.lists(S.loopy_episodes, max_size=5))
def test_classify(eps):
    assert xol.classify(eps) == spec_forms.classify(eps)


@pytest.mark.spec("PRJ-2", "PRJ-3", "PEN-1", "PEN-2", "PEN-3")
@given(S.prj_inputs())
def test_prj(args):
    assert xol.prj(*args) == spec_forms.prj(*args)


@pytest.mark.spec("PRJE-1", "PRJE-2", "PRJE-3", "PRJE-4")
@given(S.prj_episode_inputs())
def test_prj_episode(args):
    assert xol.prj_episode(*args) == spec_forms.prj_episode(*args)


@pytest.mark.spec("PL-1")
@given(S.counts, S.counts)
def test_penalty_level(a, b):
    np_, n = min(a, b), max(a, b)
    assert xol.penalty_level(np_, n) == spec_forms.penalty_level(np_, n)


def _outcome(f, *args):
    try:
        return ("ok", f(*args))
    except xol.SpecError as e:
        return ("error", e.clause)


@pytest.mark.spec("PL-2")
@given(
    st.one_of(st.integers(-3, 8), st.floats(-1, 8), st.booleans()),
    st.one_of(st.integers(-3, 8), st.floats(-1, 8), st.booleans()),
)
def test_penalty_level_on_any_input(np_, n):
    # both forms accept the same inputs and reject the rest under PL-2
    assert _outcome(xol.penalty_level, np_, n) == _outcome(spec_forms.penalty_level, np_, n)


@pytest.mark.spec("PS-1")
@given(st.integers(1, 60), S.rewards, S.ratios)
def test_ps_credits(length, reward, ratio):
    got, want = xol.ps_credits(length, reward, ratio), spec_forms.ps_credits(length, reward, ratio)
    assert len(got) == len(want) == length
    # closed form vs recurrence: equal up to rounding of the powers
    for g, w in zip(got, want):
        assert math.isclose(g, w, rel_tol=1e-12, abs_tol=1e-300)


@pytest.mark.spec("PS-3")
@given(st.lists(st.floats(0, 10), max_size=12), st.integers(0, 6))
def test_satisfies_rationality(credits, L):
    assert xol.satisfies_rationality(credits, L) == spec_forms.satisfies_rationality(credits, L)


@pytest.mark.spec("SEL-2", "SEL-3", "SEL-4", "SEL-5")
@given(
    rational=st.sets(st.sampled_from("abcd")),
    penalty=st.sets(st.sampled_from("abcd")),
    weights=st.dictionaries(st.sampled_from("abcd"), st.floats(0, 100)),
    levels=st.dictionaries(st.sampled_from("abcd"), st.sampled_from([0.0, 0.25, 0.5, 1.0])),
    mode=st.sampled_from(["ps", "rpm"]),
)
def test_selection(rational, penalty, weights, levels, mode):
    acts = list("abcd")
    got = xol.penalty_avoiding_policy(acts, rational, penalty, weights, levels, mode=mode)
    want = spec_forms.penalty_avoiding_policy(acts, rational, penalty, weights, levels, mode=mode)
    assert list(got) == acts
    for a in acts:
        assert math.isclose(got[a], want[a], rel_tol=1e-12, abs_tol=1e-15)
    assert math.isclose(sum(got.values()), 1.0, rel_tol=1e-12)


@st.composite
def _prj_closed_inputs(draw):
    T, penalized, irrational = draw(S.prj_inputs())
    rewarded = draw(S.subset_of(list(T) + draw(st.lists(S.rules, max_size=2))))
    return T, penalized, irrational, rewarded


@pytest.mark.spec("PRJ-7", "PEN-1")
@given(_prj_closed_inputs())
def test_prj_closed(args):
    assert xol.prj_closed(*args) == spec_forms.prj_closed(*args)


@pytest.mark.spec("PRJE-7")
@given(S.prj_episode_inputs())
def test_prj_episode_closed(args):
    assert xol.prj_episode_closed(*args) == spec_forms.prj_episode_closed(*args)
