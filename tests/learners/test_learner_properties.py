"""Invariants of the learners on generated histories, each beside a small model built from the core."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol
from tests import strategies as S
from tests.learners.strategies_learners import LEARNERS, feed, gammas, history, run, state_of, wide_history
from xol import spec_forms
from xol.tables import IRRATIONAL, RATIONAL


def _obs_rules(agent, mask):
    rows, ais = np.nonzero(mask)
    return {(agent.index.observation(r), agent.actions[a]) for r, a in zip(rows.tolist(), ais.tolist())}


@pytest.mark.spec("PARP-2", "PRJ-2", "PARP-1", "KNOW-1", "KNOW-3")
@given(history, st.sampled_from(["actions", "selected"]))
def test_parp_judgment_equals_full_prj_after_every_episode(hist, known):
    ag = xol.PARP(S.ACTIONS, xol.PARPConfig(known=known), seed=0)
    stored: dict = {}
    penalized = set()
    for episode, outcome in feed(ag, hist):
        # KNOW-1: every action at the episode's states is known, stored with no transition if never selected
        at_states = [(s, a) for s, _ in episode for a in S.ACTIONS] if known == "actions" else []
        for r in [*episode, *at_states]:
            stored.setdefault(r, set())
        for r, nxt in zip(episode, episode[1:]):
            stored[r].add(nxt[0])
        if outcome == "penalty":
            penalized.add(episode[-1])
        expected = spec_forms.prj(stored, penalized, _obs_rules(ag, ag.cls == IRRATIONAL))
        assert ag.judgment() == (expected.rules, expected.states)


@pytest.mark.spec("RPM-3", "RAT-2", "RAT-3", "PARP-5")
@given(wide_history)
def test_classes_equal_classify_of_reward_episodes(hist):
    for cls in (xol.RPM, xol.PARP, xol.PAPS, xol.ImprovedPARP):
        ag = run(cls(S.ACTIONS, seed=0), hist)
        expected = xol.classify([e for e, o in hist if o == "reward"])
        assert _obs_rules(ag, ag.cls == RATIONAL) == expected.rational
        assert _obs_rules(ag, ag.cls == IRRATIONAL) == expected.irrational


@pytest.mark.spec("IPARP-2", "IPARP-3", "PL-2", "PL-6", "PSL-2", "KNOW-1", "KNOW-3")
@given(history, gammas, st.sampled_from(["selections", "once"]), st.sampled_from(["actions", "selected"]))
def test_improved_parp_equals_a_model_of_dicts(hist, gamma, counting, known):
    cfg = xol.ImprovedPARPConfig(gamma=gamma, counting=counting, known=known)
    ag = xol.ImprovedPARP(S.ACTIONS, cfg, seed=0)
    n, npen, weights, rewarded = {}, {}, {}, []
    for episode, outcome in feed(ag, hist):
        for r in episode:
            n[r] = n.get(r, 0) + 1
        if outcome == "reward":
            rewarded.append(episode)
            weights = xol.reinforce(weights, episode, 1.0, ag.ratio)
        else:
            classes = xol.classify(rewarded)
            penalty = {r for r in n if xol.penalty_level(npen.get(r, 0), n[r]) > gamma}
            known_rules = set(n) | ({(s, a) for s, _ in episode for a in S.ACTIONS} if known == "actions" else set())
            judged = spec_forms.prj_episode(episode, known_rules, penalty, classes.irrational)
            for r, k in xol.np_increments(episode, judged, counting).items():
                npen[r] = npen.get(r, 0) + k
        for r in n:
            assert int(ag.n[ag.rule(*r)]) == n[r] and int(ag.n_penalty[ag.rule(*r)]) == npen.get(r, 0)
            assert 0.0 <= ag.penalty_level(*r) <= 1.0
            assert math.isclose(ag.weights[ag.rule(*r)], weights.get(r, 0.0), rel_tol=1e-12)


@pytest.mark.spec("IPARP-4", "SEL-2", "SEL-3", "SEL-5")
@given(history, gammas, st.sampled_from(["ps", "rpm"]))
def test_improved_parp_fast_policy_is_the_core_policy(hist, gamma, mode):
    ag = run(xol.ImprovedPARP(S.ACTIONS, xol.ImprovedPARPConfig(gamma=gamma, selection=mode), seed=0), hist)
    for s in S.STATES:
        p = ag.policy(s)
        assert p == ag.policy_spec(s)
        if ag.index.row(s, create=False) is None:
            continue
        row = ag.rule(s, S.ACTIONS[0])[0]
        levels = {a: ag.penalty_level(s, a) for a in S.ACTIONS}
        rational = {a for a in S.ACTIONS if ag.cls[row, ag.rule(s, a)[1]] == RATIONAL}
        penalty = {a for a in S.ACTIONS if levels[a] > gamma}
        weights = {a: float(ag.weights[ag.rule(s, a)]) for a in S.ACTIONS}
        assert p == pytest.approx(
            spec_forms.penalty_avoiding_policy(S.ACTIONS, rational, penalty, weights, levels, mode=mode)
        )


@pytest.mark.spec("SEL-2", "PARP-3", "IPARP-4")
@given(history, gammas)
def test_no_penalty_rule_chosen_while_a_rational_non_penalty_rule_exists(hist, gamma):
    ip = run(xol.ImprovedPARP(S.ACTIONS, xol.ImprovedPARPConfig(gamma=gamma), seed=0), hist)
    parp = run(xol.PARP(S.ACTIONS, seed=0), hist)
    penalty_rules = parp.judgment()[0]
    for s in S.STATES:
        if ip.index.row(s, create=False) is None:
            continue
        cand = [a for a in S.ACTIONS if ip.cls[ip.rule(s, a)] == RATIONAL and not ip.penalty_level(s, a) > gamma]
        if cand:
            assert all(p == 0 or a in cand for a, p in ip.policy(s).items())
        cand = [a for a in S.ACTIONS if parp.cls[parp.rule(s, a)] == RATIONAL and (s, a) not in penalty_rules]
        if cand:
            assert all(p == 0 or a in cand for a, p in parp.policy(s).items())


@pytest.mark.spec("AG-2", "AG-3", "SEL-6", "SEL-7")
@settings(max_examples=25)
@given(history, st.integers(0, 2**32 - 1))
def test_policy_sums_to_one_and_act_only_returns_positive_probability(hist, seed):
    for cls in LEARNERS:
        ag = run(cls(S.ACTIONS, seed=seed), hist)
        for s in S.STATES:
            p = ag.policy(s)
            assert list(p) == S.ACTIONS and math.isclose(sum(p.values()), 1.0) and min(p.values()) >= 0
            assert p[ag.act(s)] > 0


@pytest.mark.spec("AG-3", "SEL-7")
@settings(max_examples=25)
@given(history, st.integers(0, 2**32 - 1))
def test_act_is_sample_of_policy_then_take(hist, seed):
    for cls in LEARNERS:
        fast, spec = (run(cls(S.ACTIONS, seed=seed), hist) for _ in range(2))
        for s in S.STATES:
            assert fast.act(s) == spec.act_spec(s)
        assert fast.episode == spec.episode and fast.memory() == spec.memory()
        assert state_of(fast) == state_of(spec)  # contents, and the generators at the same point


@pytest.mark.spec("IPARP-5", "PAPS-5")
@settings(max_examples=20)
@given(st.lists(st.tuples(st.integers(0, 9), st.integers(0, 2)), min_size=1, max_size=200), st.integers(0, 3))
def test_o_mn_memory_is_independent_of_what_was_seen(rules, every):
    for cls in (xol.ImprovedPARP, xol.PAPS):
        ag = cls(3, seed=0, observations=10)
        blank = ag.memory()
        for i, (s, a) in enumerate(rules):
            ag.take(s, a)
            if i % (every + 2) == 0:
                ag.end_episode("penalty" if i % 3 else "reward")
        assert ag.memory() == blank
