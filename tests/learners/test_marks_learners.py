"""The learners' ``mark`` option: §2.1's state mark by default, the literal Fig. 2's on request (PRJ-6, I-3).

The examples are the stochastic one of interpretation I-3: the rule ``sa``
has led to a state ``t`` whose only rule was penalised, and to a state ``u``
that is safe.  Under §2.1 ``s`` is a penalty state (its only rule can reach
``t``); under Fig. 2 it is not (``sa`` can also reach the unmarked ``u``).
Expected values are worked out by hand from the clauses.  The learners
take ``known="selected"`` (KNOW-3), under which a state knows only the rules
selected there, so that one action per state is enough to build the
example; ``tests/learners/test_known.py`` has the marks under the default.
"""

import pytest

import xol
from xol.agent import stated_fields
from xol.fast_paths import spec_paths


def _feed(agent, episodes):
    for episode, outcome in episodes:
        for s, a in episode:
            agent.take(s, a)
        agent.end_episode(outcome)
    return agent


#: x·s·u rewarded, then s·t penalised: sa has led to u and to t.
PARP_HISTORY = [
    ([("x", "a"), ("s", "a"), ("u", "a")], "reward"),
    ([("s", "a"), ("t", "a")], "penalty"),
]


@pytest.mark.spec("PARP-2", "PRJ-6", "PRJ-7", "PARP-3", "PARP-4", "KNOW-3")
def test_parp_under_the_two_marks():
    s21 = _feed(xol.PARP(["a", "b"], xol.PARPConfig(known="selected"), seed=0), PARP_HISTORY)
    fig2 = _feed(xol.PARP(["a", "b"], xol.PARPConfig(mark="fig2-closed", known="selected"), seed=0), PARP_HISTORY)
    xa, sa, ta = ("x", "a"), ("s", "a"), ("t", "a")
    # §2.1: t knows only the penalised ta; sa can reach t, so s is a penalty state; xa leads to s, so x is one too.
    assert s21.judgment() == (frozenset({xa, sa, ta}), frozenset({"x", "s", "t"}))
    # Fig. 2: ta is closed, t is marked; ua was rewarded, so u is not, and sa, which can reach u, is not closed:
    # s is not marked, nor x.  sa can reach t: still a penalty rule.
    assert fig2.judgment() == (frozenset({sa, ta}), frozenset({"t"}))
    assert fig2.rewarded_rules() == {fig2.rule("u", "a")}
    # At x: xa is rational (x·s·u has no detour).  §2.1: a penalty rule, so no candidate; its level is
    # 1/1 (its one consequence entered the penalty state s), xb is untried at 0: xb.  Fig. 2: xa is the candidate.
    assert s21.policy("x") == {"a": 0.0, "b": 1.0}
    assert fig2.policy("x") == {"a": 1.0, "b": 0.0}
    # At s, sa is a penalty rule under both: sb (untried, level 0) is taken.
    assert s21.policy("s") == fig2.policy("s") == {"a": 0.0, "b": 1.0}
    for ag in (s21, fig2):
        for obs in "xstu":
            assert ag.policy(obs) == ag.policy_spec(obs)


@pytest.mark.spec("PARP-2", "PRJ-7")
def test_parp_fig2_unmarks_a_state_once_its_rule_is_seen_to_reach_a_safe_one():
    s21 = xol.PARP(["a", "b"], xol.PARPConfig(known="selected"), seed=0)
    fig2 = xol.PARP(["a", "b"], xol.PARPConfig(mark="fig2-closed", known="selected"), seed=0)
    for ag in (s21, fig2):
        _feed(ag, [([("s", "a"), ("t", "a")], "penalty")])
    # sa has led only to t, whose only rule was penalised: both marks make s a penalty state.
    assert s21.judgment()[1] == fig2.judgment()[1] == {"s", "t"}
    for ag in (s21, fig2):
        _feed(ag, [([("s", "a"), ("u", "a")], "reward")])
    # Now sa has also led to u, whose rule was rewarded.  §2.1: sa can still reach t, s stays a penalty
    # state.  Fig. 2: sa can reach the unmarked u, so s loses its mark; sa stays a penalty rule.
    assert s21.judgment() == (frozenset({("s", "a"), ("t", "a")}), frozenset({"s", "t"}))
    assert fig2.judgment() == (frozenset({("s", "a"), ("t", "a")}), frozenset({"t"}))


#: One penalty-ended episode s·u·s·t: sa is followed by u and, later, by t.
EPISODE = [("s", "a"), ("u", "a"), ("s", "a"), ("t", "a")]


def _both_marks(cls, config, spec):
    """Two learners fed ``EPISODE``: one with ``config``, one under ``mark="fig2-closed"`` (spec paths if ``spec``)."""
    configs = (config, config.replace(mark="fig2-closed"))
    if spec:
        with spec_paths():
            agents = [cls(["a", "b"], c, seed=0) for c in configs]
    else:
        agents = [cls(["a", "b"], c, seed=0) for c in configs]
    for ag in agents:
        _feed(ag, [(EPISODE, "penalty")])
        assert ag._plain == spec
    return agents


@pytest.mark.spec("IPARP-2", "PRJ-6", "PRJE-7", "PL-6", "IPARP-4")
@pytest.mark.parametrize("spec", [False, True], ids=["fast", "spec"])
def test_improved_parp_under_the_two_marks(spec):
    s21, fig2 = _both_marks(xol.ImprovedPARP, xol.ImprovedPARPConfig(gamma=0.0, known="selected"), spec)
    # §2.1 judges sa, ua and ta (core.md §7's worked example); Np grows by the selections in the episode.
    assert [int(s21.n_penalty[s21.rule(*r)]) for r in (("s", "a"), ("u", "a"), ("t", "a"))] == [2, 1, 1]
    # Fig. 2 judges sa and ta only: u waits for s and s for u.
    assert [int(fig2.n_penalty[fig2.rule(*r)]) for r in (("s", "a"), ("u", "a"), ("t", "a"))] == [2, 0, 1]
    assert [int(fig2.n[fig2.rule(*r)]) for r in (("s", "a"), ("u", "a"), ("t", "a"))] == [2, 1, 1]
    # At u: under §2.1 ua has PL 1 > 0 and no rule is rational, so the least PL, ub's 0, is taken;
    # under Fig. 2 ua's PL is 0 like ub's: a tie, drawn uniformly (SEL-5).
    assert s21.policy("u") == {"a": 0.0, "b": 1.0}
    assert fig2.policy("u") == {"a": 0.5, "b": 0.5}
    assert fig2.policy("u") == fig2.policy_spec("u")


@pytest.mark.spec("PAPS-1", "PRJ-6", "PRJE-7", "PAPS-3")
@pytest.mark.parametrize("spec", [False, True], ids=["fast", "spec"])
def test_paps_under_the_two_marks(spec):
    s21, fig2 = _both_marks(xol.PAPS, xol.PAPSConfig(known="selected"), spec)
    marked = lambda ag: {r for r in (("s", "a"), ("u", "a"), ("t", "a")) if ag.marked[ag.rule(*r)]}  # noqa: E731
    assert marked(s21) == {("s", "a"), ("u", "a"), ("t", "a")}
    assert marked(fig2) == {("s", "a"), ("t", "a")}
    # At u: under §2.1 only ub is unmarked (no PS[+] weight: uniform over it); under Fig. 2 both are.
    assert s21.policy("u") == {"a": 0.0, "b": 1.0}
    assert fig2.policy("u") == {"a": 0.5, "b": 0.5}


@pytest.mark.spec("REP-3a", "PRJ-6")
@pytest.mark.parametrize("config_cls", [xol.PARPConfig, xol.PAPSConfig, xol.ImprovedPARPConfig])
def test_mark_is_left_out_of_stated_fields_at_its_default(config_cls):
    assert "mark" not in stated_fields(config_cls())
    assert stated_fields(config_cls(mark="fig2-closed"))["mark"] == "fig2-closed"
