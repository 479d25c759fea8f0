"""Regressions of issue 14: wrong answers and foreign exceptions from the core (ERR-1..ERR-4)."""

from __future__ import annotations

import inspect
import pickle
import resource
import time
from fractions import Fraction

import numpy as np
import pytest

import xol
from xol import errors
from xol.detours import detour_free_path_spec
from xol.prj_episode import prj_episode_spec


@pytest.mark.spec("ERR-2")
@pytest.mark.parametrize(
    "cls", [c for _, c in inspect.getmembers(errors, inspect.isclass) if issubclass(c, errors.SpecError)]
)
def test_every_error_class_pickles(cls):
    err = cls("X-1", "bad thing", {"nested": [1, 2]})
    copy = pickle.loads(pickle.dumps(err))
    assert type(copy) is cls
    assert str(copy) == str(err) == "[X-1] bad thing; got {'nested': [1, 2]}"
    assert (copy.clause, copy.value) == ("X-1", {"nested": [1, 2]})
    bare = cls("X-2", "no value", has_value=False)
    assert str(pickle.loads(pickle.dumps(bare))) == "[X-2] no value"


@pytest.mark.spec("ERR-2")
def test_unpicklable_value_travels_as_its_repr():
    err = xol.SpecError("X-1", "bad", lambda: 1)
    copy = pickle.loads(pickle.dumps(err))
    assert str(copy) == str(err) and isinstance(copy.value, str) and "lambda" in copy.value


@pytest.mark.spec("ERR-3")
def test_deeply_nested_value_gives_a_bounded_message():
    deep: list = []
    for _ in range(100_000):
        deep = [deep]
    with pytest.raises(xol.SpecError) as info:
        xol.check_episode(deep)
    assert len(str(info.value)) < 300 and "..." in str(info.value)


@pytest.mark.spec("PL-3", "ERR-4")
def test_gamma_cut_is_exact():
    assert xol.is_penalty_rule(Fraction(1, 3), Fraction(1, 3)) is False  # strict cut, exact
    assert xol.is_penalty_rule(Fraction(1, 3), 1 / 3) is True  # float 1/3 is below 1/3
    assert xol.is_penalty_rule(1 / 3, Fraction(1, 3)) is False
    assert xol.is_penalty_rule(np.float32(0.5), 0.5) is False


@pytest.mark.spec("ERR-4")
def test_huge_numbers_raise_spec_errors():
    assert errors.check_real(10**400, "X-1", "x") == 10**400
    for call in (
        lambda: xol.check_gamma(10**400),
        lambda: xol.ps_credits(3, 10**400, 0.5),
        lambda: xol.roulette({"a": 10**400}),
        lambda: xol.rational_ratio(10**400),
    ):
        with pytest.raises(xol.SpecError):
            call()


@pytest.mark.spec("SEL-3", "ERR-4")
def test_roulette_near_float_max():
    # The exact sum 2e308 overflows; the ratio is still 1/2 each.
    assert xol.roulette({"a": 1e308, "b": 1e308}) == {"a": 0.5, "b": 0.5}
    p = xol.roulette({"a": 1.5e308, "b": 0.5e308})
    assert p == {"a": 0.75, "b": 0.25}
    pol = xol.penalty_avoiding_policy(["a", "b"], {"a", "b"}, set(), {"a": 1e308, "b": 1e308}, {})
    assert pol == {"a": 0.5, "b": 0.5}
    with pytest.raises(xol.SpecError):
        xol.sample({"a": 1e308, "b": 1e308}, np.random.default_rng(0))


@pytest.mark.spec("ERR-4", "EPI-1", "PS-3", "PS-5", "RAT-6")
@pytest.mark.parametrize(
    "call",
    [
        lambda: xol.classify(None),
        lambda: xol.classify(3),
        lambda: xol.split_episodes(None),
        lambda: xol.split_episodes(7),
        lambda: xol.satisfies_rationality(None, 1),
        lambda: xol.satisfies_rationality(5, 1),
        lambda: xol.rule_class(("x", "a"), None),
        lambda: xol.rule_class(None, xol.Classification()),
        lambda: xol.reinforce(None, [("x", "a")], 1.0, 0.5),
        lambda: xol.reinforce({("x", "a"): "w"}, [("x", "a")], 1.0, 0.5),
        lambda: xol.Classification().add(None),
        lambda: xol.Classification(rational=None),
        lambda: xol.episode_transitions(None),
        lambda: xol.episode_transitions([]),
        lambda: xol.episode_transitions([("x",)]),
        lambda: xol.classify_outcomes(None),
    ],
)
def test_none_and_ints_raise_spec_errors(call):
    with pytest.raises(xol.SpecError):
        call()


@pytest.mark.spec("RAT-6")
def test_overlapping_classification_is_refused():
    with pytest.raises(xol.SpecError, match="RAT-6"):
        xol.Classification(rational=frozenset({("x", "a")}), irrational=frozenset({("x", "a")}))
    forged = xol.Classification()
    object.__setattr__(forged, "rational", frozenset({("x", "a")}))
    object.__setattr__(forged, "irrational", frozenset({("x", "a")}))
    with pytest.raises(xol.SpecError, match="RAT-6"):
        xol.rule_class(("x", "a"), forged)


class EqRaises:
    def __hash__(self):
        return 1

    def __eq__(self, other):
        raise RuntimeError("no")


class EqArray:
    def __hash__(self):
        return 1

    def __eq__(self, other):
        return np.array([True, False])


@pytest.mark.spec("RULE-3")
@pytest.mark.parametrize("bad", [EqRaises(), EqArray()])
def test_states_whose_eq_misbehaves_are_refused(bad):
    with pytest.raises(xol.SpecError, match="RULE-3"):
        xol.detours([(bad, "a"), ("y", "a")])
    with pytest.raises(xol.SpecError, match="RULE-3"):
        xol.prj({(bad, "a"): set()}, {(bad, "a")})


@pytest.mark.spec("RULE-3")
def test_numpy_scalars_beside_tuples():
    # np.int64(1) == (1, 2) broadcasts to an array; as Python values they simply differ.
    ep = [(np.int64(1), 0), ((1, 2), 0), (np.int64(1), 1), ((1, 2), 1)]
    plain = [(1, 0), ((1, 2), 0), (1, 1), ((1, 2), 1)]
    assert xol.detour_free_path(ep) == detour_free_path_spec(ep) == [2, 3]
    assert xol.detours(ep) == [(0, 2)]
    assert xol.classify([ep]) == xol.classify([plain])
    assert prj_episode_spec(ep, set(ep)) == xol.prj_episode(ep, set(ep)) == xol.prj_episode(plain, set(plain))


@pytest.mark.spec("AG-9a")
@pytest.mark.parametrize(
    "make",
    [
        lambda: xol.ImprovedPARPConfig(reward=1e308),
        lambda: xol.PAPSConfig(penalty=1e200),
        lambda: xol.QLearningConfig(initial_q=1e308),
        lambda: xol.QLearningConfig(step_reward=-1e101),
        lambda: xol.ProfitSharingConfig(initial_weight=1e300),
        lambda: xol.PARPConfig(reward=10**400),
    ],
)
def test_magnitudes_beyond_the_limit_are_refused(make):
    with pytest.raises(xol.ConfigError, match="AG-9a"):
        make()


@pytest.mark.spec("AG-9a")
def test_learners_at_the_limit_stay_finite():
    ag = xol.ImprovedPARP(["a", "b"], xol.ImprovedPARPConfig(reward=errors.MAX_MAGNITUDE), seed=0)
    for _ in range(50):
        ag.take("x", ag.act("x"))
        ag.end_episode("reward")
    assert all(np.isfinite(list(ag.policy("x").values())))
    ql = xol.QLearning(["a", "b"], xol.QLearningConfig(initial_q=1e100, reward=1e100, penalty=-1e100), seed=0)
    for i in range(50):
        ql.take("x", ql.act("x"))
        ql.end_episode("reward" if i % 2 else "penalty")
    assert abs(sum(ql.policy("x").values()) - 1) < 1e-12


@pytest.mark.spec("PRJE-6")
def test_prj_episode_on_a_long_episode_is_linear():
    # 2 * 10^5 distinct states: a chain judged end to end.  The old form kept
    # a set per rule; a 10x longer episode took 21x the time and 753 MB.
    n = 200_000
    ep = [(i, 0) for i in range(n)]
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t = time.process_time()
    assert len(xol.prj_episode(ep, known_rules=set(ep))) == n
    assert time.process_time() - t < 20  # seconds of CPU; linear code needs well under 2
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 200_000  # KiB


@pytest.mark.spec("PS-1a")
@pytest.mark.parametrize("length", [10**7 + 1, 2**63, 10**400])
def test_credits_of_an_impossible_length_are_refused_before_allocating(length):
    with pytest.raises(xol.SpecError, match="PS-1a"):
        xol.ps_credits(length, 1.0, 0.5)


@pytest.mark.spec("PL-3", "PS-3", "ERR-4")
def test_numpy_integers_compare_exactly_with_tiny_floats():
    # Found by the fuzz suite: Fraction(np.int64(1), 1) keeps a numpy numerator,
    # whose arithmetic with 2**1074 (the denominator of 5e-324) overflowed.
    assert xol.is_penalty_rule(5e-324, np.int64(1)) is False
    assert xol.satisfies_rationality([np.int64(1), 5e-324], 1) is False  # L * f_1 = 1 is not < f_0 = 5e-324
    assert xol.satisfies_rationality([5e-324, np.int64(1)], 1) is True
