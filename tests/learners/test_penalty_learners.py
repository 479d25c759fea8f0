"""PARP, PAPS and Improved PARP on small hand-built worlds whose right behaviour follows from the spec."""

import math

import numpy as np
import pytest

import xol
from tests.learners.models import wilson_lower_textbook
from tests.learners.strategies_learners import run
from xol.parp import wilson_lower, wilson_upper

Z95 = 1.959963984540054


def episodes(agent, *eps):
    """Feed ``(rules, outcome)`` pairs through ``take``/``end_episode``."""
    return run(agent, [(list(rules), outcome) for rules, outcome in eps])


# --- PARP --------------------------------------------------------------------


@pytest.mark.spec("PARP-1")
def test_parp_stores_every_transition_with_counts():
    ag = episodes(
        xol.PARP(["a", "b"], seed=0),
        ([("x", "a"), ("y", "a"), ("x", "a"), ("z", "b")], "reward"),
        ([("x", "a"), ("y", "b")], "penalty"),
    )
    r = lambda s, a: ag.rule(s, a)  # noqa: E731
    row = lambda s: ag.rule(s, "a")[0]  # noqa: E731
    assert ag.transitions[r("x", "a")] == {row("y"): 2, row("z"): 1}
    assert ag.transitions[r("y", "a")] == {row("x"): 1}
    assert ag.transitions[r("z", "b")] == {} and ag.transitions[r("y", "b")] == {}
    assert ag.n_consequences[r("x", "a")] == 3 and ag.n_penalized[r("y", "b")] == 1
    assert ag.penalized == {r("y", "b")}


@pytest.mark.spec("PARP-2", "PRJE-2")
def test_full_prj_finds_at_once_what_prj_episode_needs_another_episode_for():
    # x.a led to y in a rewarded episode; later y's only rule is penalised on
    # its own.  Full PRJ marks x.a at once (T[x.a] = {y}, y a penalty state);
    # PRJ[episode] sees x.a only in an episode that goes x.a, y.a -> penalty.
    first = ([("x", "a"), ("y", "a")], "reward")
    second = ([("y", "a")], "penalty")
    third = ([("x", "a"), ("y", "a")], "penalty")
    parp = episodes(xol.PARP(["a"], seed=0), first, second)
    assert parp.judgment() == (frozenset({("x", "a"), ("y", "a")}), frozenset({"x", "y"}))
    ip = episodes(xol.ImprovedPARP(["a"], xol.ImprovedPARPConfig(gamma=0.0), seed=0), first, second)
    assert ip.penalty_level("x", "a") == 0.0 and ip.penalty_level("y", "a") == 0.5
    episodes(ip, third)
    assert ip.penalty_level("x", "a") == 0.5  # judged now: Np 1 of N 2


@pytest.mark.spec("PARP-2", "PARP-6", "KNOW-3")
def test_parp_revisits_upstream_when_a_penalty_state_gains_a_live_rule():
    # known="selected": y knows y.a only until y.b is selected (under the default,
    # KNOW-1, y.b is known from the start and y is never a penalty state here)
    ag = episodes(
        xol.PARP(["a", "b"], xol.PARPConfig(known="selected"), seed=0),
        ([("x", "a"), ("y", "a")], "reward"),
        ([("y", "a")], "penalty"),
    )
    assert ag.judgment()[1] == {"x", "y"}
    episodes(ag, ([("y", "b"), ("w", "a")], "reward"))  # y now knows a live rule
    rules, states = ag.judgment()
    assert states == frozenset() and rules == {("y", "a")}
    # only the upstream region {y, x} was judged again, not the whole store
    assert ag.recomputations == 0 and ag.revisited == 2


@pytest.mark.spec("PARP-3", "SEL-2")
def test_parp_candidates_rational_non_penalty_roulette():
    ag = episodes(
        xol.PARP(["a", "b", "c"], seed=0),
        ([("x", "a")], "reward"),
        ([("x", "b")], "reward"),
        ([("x", "b")], "reward"),
        ([("x", "a")], "penalty"),
    )
    assert ag.policy("x") == {"a": 0.0, "b": 1.0, "c": 0.0}
    rpm = episodes(
        xol.PARP(["a", "b", "c"], xol.PARPConfig(selection="rpm"), seed=0),
        ([("x", "a")], "reward"),
        ([("x", "b")], "reward"),
        ([("x", "b")], "reward"),
    )
    assert rpm.policy("x") == {"a": 0.5, "b": 0.5, "c": 0.0}


@pytest.mark.spec("PARP-4", "KNOW-3")
def test_parp_least_penalty_estimate_when_no_candidate():
    # x.a: one selection, a penalty: level 1/1.  x.b: penalised once, then
    # nine times to a safe y: level 1/10.  Both are penalty rules, so there is
    # no candidate and b, the lesser level, is taken.
    eps = [([("x", "a")], "penalty"), ([("x", "b")], "penalty")]
    eps += [([("x", "b"), ("y", "a")], "reward")] * 9
    # known="selected", so that one penalty of y.a makes y, which knows no other rule, a penalty state;
    # level="point", the levels k/n (PARP-4): under the default Wilson lower bound b is the lesser too
    ag = episodes(xol.PARP(["a", "b"], xol.PARPConfig(known="selected", level="point"), seed=0), *eps)
    row_x = ag.rule("x", "a")[0]
    assert ag.penalty_counts(row_x, 1) == (1, 10) and ag.penalty_level(row_x, 1) == 0.1
    assert ag.policy("x") == {"a": 0.0, "b": 1.0}
    # y is made a penalty state: x.b's nine moves to y now count too, k = n = 10:
    # both levels are 1 and the tie is drawn uniformly.
    episodes(ag, ([("y", "a")], "penalty"))
    assert ag.penalty_level(row_x, 1) == 1.0
    assert ag.policy("x") == {"a": 0.5, "b": 0.5}
    # An untried rule has level 0, below a penalty rule's: it is tried (L-3),
    # where the old reading (untried at 1) kept re-selecting the tried one.
    w = episodes(xol.PARP(["a", "b", "c"], seed=0), ([("w", "a")], "penalty"))
    assert w.policy("w") == {"a": 0.0, "b": 0.5, "c": 0.5}
    # A known rule that is no penalty rule has level 0 too: w.b led to a safe v.
    episodes(w, ([("w", "b"), ("v", "a")], "penalty"), ([("w", "b"), ("v", "b")], "reward"))
    assert w.judgment()[0] == {("w", "a"), ("v", "a")} and w.penalty_level(*w.rule("w", "b")) == 0.0


#: Every rule at x made a penalty rule, no reward (so no candidate anywhere): x.a with one move to the
#: safe y and three moves to z, which becomes a penalty state (k = 3, n = 4); x.b penalised once (k = n = 1).
#: The conformance vectors learner_parp/level-*-every-rule-penalised are this run.
EVERY_RULE_PENALISED = (
    ([("x", "a"), ("y", "a")], "penalty"),
    ([("x", "a"), ("z", "a"), ("x", "a"), ("z", "a")], "penalty"),
    ([("x", "a"), ("z", "b")], "penalty"),
    ([("x", "b")], "penalty"),
)


@pytest.mark.spec("PARP-4", "PARP-4a", "PARP-4b", "PEN-1", "PEN-2", "SEL-5")
def test_parp_level_point_and_wilson_lower_differ_where_every_rule_is_a_penalty_rule():
    point = episodes(xol.PARP(["a", "b"], xol.PARPConfig(level="point"), seed=0), *EVERY_RULE_PENALISED)
    lower = episodes(xol.PARP(["a", "b"], seed=0), *EVERY_RULE_PENALISED)
    for ag in (point, lower):
        assert ag.judgment() == ({("x", "a"), ("x", "b"), ("y", "a"), ("z", "a"), ("z", "b")}, {"x", "z"})
        assert ag.penalty_counts(*ag.rule("x", "a")) == (3, 4) and ag.penalty_counts(*ag.rule("x", "b")) == (1, 1)
    # point: 3/4 below 1/1, so x.a
    assert point.penalty_level(*point.rule("x", "a")) == 0.75
    assert point.policy("x") == point.policy_spec("x") == {"a": 1.0, "b": 0.0}
    # wilson-lower (the default, PARP-4b): 1/(1 + z²) = 0.2065 for k = n = 1, below 0.3006 for k = 3, n = 4,
    # so x.b, the least tried
    a, b = lower.penalty_level(*lower.rule("x", "a")), lower.penalty_level(*lower.rule("x", "b"))
    assert math.isclose(b, 1 / (1 + Z95**2), rel_tol=1e-12) and math.isclose(b, 0.20655, abs_tol=1e-5)
    assert math.isclose(a, wilson_lower_textbook(3, 4, 0.95), rel_tol=1e-12) and math.isclose(a, 0.30064, abs_tol=1e-5)
    assert lower.config.level == "wilson-lower"
    assert lower.policy("x") == lower.policy_spec("x") == {"a": 0.0, "b": 1.0}
    # x.b penalised again: k = n = 2, 1/(1 + z²/2) = 0.3424, now above x.a's 0.3006
    episodes(lower, ([("x", "b")], "penalty"))
    assert math.isclose(lower.penalty_level(*lower.rule("x", "b")), 1 / (1 + Z95**2 / 2), rel_tol=1e-12)
    assert lower.policy("x") == lower.policy_spec("x") == {"a": 1.0, "b": 0.0}
    # under wilson-lower too an untried rule is at 0 and a rule that is no penalty rule at 0 (k = 0)
    w = episodes(xol.PARP(["a", "b", "c"], xol.PARPConfig(level="wilson-lower"), seed=0), ([("w", "a")], "penalty"))
    assert w.policy("w") == w.policy_spec("w") == {"a": 0.0, "b": 0.5, "c": 0.5}
    assert w.penalty_level(*w.rule("w", "b")) == 0.0


@pytest.mark.spec("PARP-4a", "PARP-4b", "REP-3b")
def test_parp_level_is_stated_at_every_value_since_its_default_changed():
    # Neutral (left out) while "point" was the default; since the default changed, "point" is no longer the
    # behaviour of the code without the field, so every value is stated (digests, vectors).
    from xol.agent import stated_fields

    assert stated_fields(xol.PARPConfig())["level"] == "wilson-lower"
    assert stated_fields(xol.PARPConfig(level="point"))["level"] == "point"


@pytest.mark.spec("PARP-7")
def test_parp_penalty_interval_is_the_wilson_interval_at_the_confidence():
    # k = n = 1: (1/(1+z²), 1); k = 1, n = 10 at z = 1.96: (0.01788, 0.4042) from
    # (p + z²/2n ∓ z sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n), p = .1.
    assert math.isclose(wilson_lower(1, 1, Z95), 1 / (1 + Z95**2)) and wilson_upper(1, 1, Z95) == 1.0
    assert math.isclose(wilson_lower(1, 10, Z95), 0.017877, abs_tol=1e-5)
    assert math.isclose(wilson_upper(1, 10, Z95), 0.40415, abs_tol=1e-4)
    assert wilson_lower(0, 7, Z95) == 0.0 and (wilson_lower(0, 0, Z95), wilson_upper(0, 0, Z95)) == (0.0, 1.0)
    eps = [([("x", "b")], "penalty")] + [([("x", "b"), ("y", "a")], "reward")] * 9
    ag = episodes(xol.PARP(["a", "b"], seed=0), *eps)
    lo, hi = ag.penalty_interval(*ag.rule("x", "b"))
    assert math.isclose(lo, 0.017877, abs_tol=1e-5) and math.isclose(hi, 0.40415, abs_tol=1e-4)
    assert ag.penalty_interval(*ag.rule("x", "a")) == (0.0, 1.0)  # untried: nothing known
    lax = episodes(xol.PARP(["a", "b"], xol.PARPConfig(confidence=0.5), seed=0), *eps)
    lax_lo, lax_hi = lax.penalty_interval(*lax.rule("x", "b"))
    assert lo < lax_lo < 0.1 < lax_hi < hi  # a lower confidence narrows the interval around k/n


@pytest.mark.spec("PARP-5")
def test_parp_weights_from_rewards_only():
    ag = episodes(xol.PARP(["a", "b"], seed=0), ([("x", "a"), ("y", "b")], "reward"))
    w = ag.weights.copy()
    episodes(ag, ([("x", "a"), ("y", "a")], "penalty"))
    assert (ag.weights[: w.shape[0]] == w).all()
    assert ag.weights[ag.rule("x", "a")] == 0.5 and ag.weights[ag.rule("y", "b")] == 1.0


# --- PAPS --------------------------------------------------------------------


@pytest.mark.spec("PAPS-1", "PRJE-3", "KNOW-3")
def test_paps_marks_what_prj_episode_judges_for_good():
    # known="selected": the core's worked example, where y and z know one rule each
    ep = [("w", "a"), ("x", "a"), ("y", "a"), ("z", "a")]
    ag = episodes(
        xol.PAPS(["a", "b"], xol.PAPSConfig(known="selected"), seed=0), ([("x", "b")], "reward"), (ep, "penalty")
    )
    marked = {(ag.index.observation(r), ag.actions[a]) for r, a in zip(*np.nonzero(ag.marked))}
    assert marked == {("x", "a"), ("y", "a"), ("z", "a")}  # core PRJE worked example
    episodes(ag, (ep, "reward"), (ep, "reward"))
    assert ag.marked[ag.rule("x", "a")] and not ag.marked[ag.rule("w", "a")]
    # with x.b marked too, x is a penalty state and w.a is judged
    episodes(ag, ([("x", "b")], "penalty"), (ep, "penalty"))
    assert ag.marked[ag.rule("w", "a")]


@pytest.mark.spec("PAPS-2", "PAPS-3", "PAPS-4")
def test_paps_ps_plus_over_unmarked_else_least_ps_minus():
    ag = xol.PAPS(["a", "b", "c"], xol.PAPSConfig(penalty=3.0), seed=0)
    assert ag.ratio == 1 / 3
    episodes(ag, ([("x", "a")], "penalty"))
    assert ag.policy("x") == {"a": 0.0, "b": 0.5, "c": 0.5}  # untried rules are not marked
    episodes(ag, ([("x", "b")], "reward"))
    assert ag.policy("x") == {"a": 0.0, "b": 1.0, "c": 0.0}
    episodes(ag, ([("x", "b")], "penalty"), ([("x", "c"), ("y", "a")], "penalty"))
    # all three marked; PS[-]: x.a 3, x.b 3, x.c 3 * 1/3 = 1 (one step before the penalty)
    assert ag.weights_minus[ag.rule("x", "c")] == 1.0 and ag.weights_minus[ag.rule("x", "a")] == 3.0
    assert ag.policy("x") == {"a": 0.0, "b": 0.0, "c": 1.0}
    episodes(ag, ([("x", "c")], "penalty"))  # x.c: 4; the tie a, b is drawn uniformly
    assert ag.policy("x") == {"a": 0.5, "b": 0.5, "c": 0.0}


def _memory_after(cls, steps, **kw):
    ag = cls(4, seed=0, observations=50, **kw)
    rng = np.random.default_rng(0)
    s = 0
    for t in range(steps):
        ag.act(s)
        s = int(rng.integers(50))
        if t % 9 == 8:
            ag.end_episode("penalty" if rng.random() < 0.5 else "reward")
    return ag.memory()


@pytest.mark.spec("PAPS-5", "IPARP-5")
@pytest.mark.parametrize("cls", [xol.PAPS, xol.ImprovedPARP])
def test_o_mn_learners_do_not_grow_with_transitions(cls):
    assert _memory_after(cls, 90) == _memory_after(cls, 3000)


@pytest.mark.spec("PARP-1")
def test_parp_grows_with_transitions():
    assert _memory_after(xol.PARP, 3000)["bytes"] > 3 * _memory_after(xol.PARP, 90)["bytes"]


# --- Improved PARP ------------------------------------------------------------


@pytest.mark.spec("IPARP-1", "PL-5")
def test_improved_parp_counts_selections_at_once():
    ag = xol.ImprovedPARP(["a", "b"], xol.ImprovedPARPConfig(gamma=0.5), seed=0)
    episodes(ag, ([("x", "a")], "penalty"), ([("x", "b")], "penalty"))
    assert ag.policy("x") == {"a": 0.5, "b": 0.5}  # both PL 1
    ag.take("x", "a")  # N(x.a) = 2: PL 1/2, now the least
    assert ag.n[ag.rule("x", "a")] == 2 and ag.policy("x") == {"a": 1.0, "b": 0.0}


@pytest.mark.spec("IPARP-2", "PL-6", "PL-7", "PRJE-3", "KNOW-3")
def test_improved_parp_np_from_prj_episode_with_its_tables():
    # known="selected": y and z know one rule each, so the penalty spreads back to x.a
    ep = [("w", "a"), ("x", "a"), ("y", "a"), ("y", "a"), ("z", "a")]
    ag = episodes(
        xol.ImprovedPARP(["a", "b"], xol.ImprovedPARPConfig(gamma=0.5, known="selected"), seed=0),
        ([("x", "b")], "reward"),
        (ep, "penalty"),
    )
    assert [int(ag.n_penalty[ag.rule(s, "a")]) for s in "wxyz"] == [0, 1, 2, 1]  # y.a selected twice
    # x.b: PL 2/3 > gamma makes it a penalty rule, so x is a penalty state and w.a is judged
    episodes(ag, ([("x", "b")], "penalty"), ([("x", "b")], "penalty"), (ep, "penalty"))
    assert ag.penalty_level("x", "b") == 2 / 3 and int(ag.n_penalty[ag.rule("w", "a")]) == 1
    once = episodes(
        xol.ImprovedPARP(["a", "b"], xol.ImprovedPARPConfig(counting="once", known="selected"), seed=0),
        ([("x", "b")], "reward"),
        (ep, "penalty"),
    )
    assert int(once.n_penalty[once.rule("y", "a")]) == 1 and once.penalty_level("y", "a") == 0.5


@pytest.mark.spec("IPARP-3")
def test_improved_parp_reward_reinforces_and_classifies_only():
    ag = xol.ImprovedPARP(["a", "b"], seed=0)
    episodes(ag, ([("x", "a"), ("x", "b"), ("y", "a")], "reward"))
    n, npen = ag.n.copy(), ag.n_penalty.copy()
    assert ag.cls[ag.rule("x", "a")] == xol.tables.IRRATIONAL and ag.cls[ag.rule("x", "b")] == xol.tables.RATIONAL
    assert list(ag.weights[ag.rule("x", "a")[0]]) == [0.25, 0.5]
    assert (ag.n == n).all() and (ag.n_penalty == npen).all()
    assert ag.policy("x") == {"a": 0.0, "b": 1.0}


@pytest.mark.spec("IPARP-6")
def test_improved_parp_bytes_per_rule():
    ag = xol.ImprovedPARP(4, seed=0, observations=1000)
    m = ag.memory()
    assert m["rules"] == 4000 and m["bytes"] / m["rules"] <= 64


# --- The §2.2 argument: PAPS's PS[-] picks the penalty-prone rule ---------------

CHAIN = 6


def paper_world(agent, rng):
    """x.a: penalty with probability 0.1, else reward.  x.b: a chain of CHAIN
    states, whose last ends in a penalty with probability 0.9.  Every action of
    a chain state moves on.  Returns the trial's outcome."""
    a = agent.act("x")
    if a == "a":
        outcome = "penalty" if rng.random() < 0.1 else "reward"
    else:
        for i in range(CHAIN):
            agent.act(f"y{i}")
        outcome = "penalty" if rng.random() < 0.9 else "reward"
    agent.end_episode(outcome)
    return outcome


@pytest.mark.spec("PAPS-4", "IPARP-4", "SEL-5", "KNOW-3")
def test_paps_prefers_the_penalty_prone_rule_and_improved_parp_does_not_scripted():
    # One penalty in 10 for x.a, nine in 10 for x.b: PRJ[episode] judges the whole chain
    # (known="selected": each chain state knows one rule), so both x rules are penalty rules
    # for both.  (The long run below, where every chain action gets tried, holds by default.)
    chain = [(f"y{i}", "a") for i in range(CHAIN)]
    eps = [([("x", "a")], "penalty")] + [([("x", "a")], "reward")] * 9
    eps += [([("x", "b"), *chain], "penalty")] * 9 + [([("x", "b"), *chain], "reward")]
    paps = episodes(xol.PAPS(["a", "b"], xol.PAPSConfig(known="selected"), seed=0), *eps)
    # PS[-]: x.a 1 (one penalty, 1 step); x.b 9 * (1/2)**6 = 0.14: the least, and 9x as risky
    assert paps.weights_minus[paps.rule("x", "b")] == 9 / 64
    assert paps.policy("x") == {"a": 0.0, "b": 1.0}
    ip = episodes(xol.ImprovedPARP(["a", "b"], xol.ImprovedPARPConfig(gamma=0.05, known="selected"), seed=0), *eps)
    assert ip.penalty_level("x", "a") == 0.1 and ip.penalty_level("x", "b") == 0.9
    assert ip.policy("x") == {"a": 1.0, "b": 0.0}


@pytest.mark.spec("PAPS-4", "IPARP-4")
def test_paps_learns_the_penalty_prone_policy_improved_parp_avoids_it():
    # Long run, by the argument above: Improved PARP settles on x.a (penalty rate 0.1);
    # PAPS balances PS[-] so x.b, 64/9 = 7 times less reinforced per penalty, is chosen
    # about 7 times as often: penalty rate about (7 * .9 + .1) / 8 = 0.8.
    rates = {}
    for cls, cfg in [(xol.PAPS, None), (xol.ImprovedPARP, xol.ImprovedPARPConfig(gamma=0.05))]:
        ag, rng = cls(["a", "b"], cfg, seed=1), np.random.default_rng(2)
        outcomes = [paper_world(ag, rng) for _ in range(600)]
        rates[cls.name] = outcomes[-300:].count("penalty") / 300
    assert rates["PAPS"] > 0.6 and rates["Improved PARP"] < 0.25, rates
