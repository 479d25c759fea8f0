"""§2.1's state mark and Fig. 2's second clause alone (PRJ-6, PRJ-7, PRJE-7, interpretation I-3).

Fig. 2 as written (PRJ-8, PRJE-8) has its own module, ``test_marks_literal.py``.

Expected values are worked out by hand from the clauses; the spec's worked
examples are among them.
"""

import pytest

import xol
from xol import spec_forms
from xol.marks import PRJ_MARKS, check_mark, prj_episode_under, record_name

xa, sa, ta, ua = ("x", "a"), ("s", "a"), ("t", "a"), ("u", "a")
#: spec/core.md §6: sa has led to the trap t and to u, whose rule ua was rewarded.
T = {xa: {"s"}, sa: {"t", "u"}, ta: set(), ua: set()}


@pytest.mark.spec("PRJ-6")
def test_the_marks_are_named_and_any_other_name_is_rejected():
    assert PRJ_MARKS == ("s2.1", "fig2-literal", "fig2-closed")
    for m in PRJ_MARKS:
        assert check_mark(m) == m
    for bad in ("Fig2", "s21", "", None, 2, ("fig2",), "fig2-Literal", "literal"):
        with pytest.raises(xol.SpecError, match=r"\[PRJ-6\]"):
            check_mark(bad)
        with pytest.raises(xol.SpecError, match=r"\[PRJ-6\]"):
            prj_episode_under(bad, [xa], [xa])


@pytest.mark.spec("PRJ-9", "REP-3a")
def test_the_old_name_fig2_is_read_as_fig2_closed_with_a_warning_and_kept_in_digests():
    with pytest.warns(FutureWarning, match="fig2-closed"):
        assert check_mark("fig2") == "fig2-closed"
    # results made before the rename keep their digests: the record spells the mark as it did
    assert record_name("fig2-closed") == "fig2"
    assert record_name("fig2-literal") == "fig2-literal" and record_name("s2.1") == "s2.1"


@pytest.mark.spec("PRJ-6", "PRJ-7", "PEN-1", "PEN-2")
def test_the_worked_example_of_the_two_marks():
    # §2.1: t knows only the penalty rule ta; sa can reach t, so s is a penalty
    # state, and then x.  Fig. 2: ta is closed (no successor, never rewarded), so
    # t is marked; ua was rewarded, so u is not; sa can reach the unmarked u, so
    # s is not marked, nor x.  sa can still reach t: a penalty rule (PEN-1).
    j = xol.prj(T, {ta})
    assert j.rules == {ta, sa, xa} and j.states == {"t", "s", "x"}
    for f in (xol.prj_closed, spec_forms.prj_closed):
        j = f(T, {ta}, rewarded={ua})
        assert j.rules == {ta, sa} and j.states == {"t"}


@pytest.mark.spec("PRJ-7")
def test_a_reward_is_an_unmarked_successor_and_a_penalty_a_marked_one():
    # ua leads to no recorded state: never rewarded, it is closed and u is marked
    # (its consequence was a penalty, had it been penalised); rewarded, it is open.
    assert xol.prj_closed({ua: set()}, penalized=set()).states == {"u"}
    assert xol.prj_closed({ua: set()}, penalized=set(), rewarded={ua}).states == frozenset()
    # A rewarded rule is known (PRJ-7) even when transitions leaves it out: it keeps u unmarked.
    j = xol.prj_closed({ua: set()}, penalized={ua}, rewarded={("u", "b")})
    assert j.rules == {ua} and j.states == frozenset()


@pytest.mark.spec("PRJ-7", "PEN-3")
def test_a_penalised_rule_that_can_reach_an_unmarked_state_keeps_its_state_unmarked():
    # za was penalised once and once led to w, whose rule wa was rewarded.  §2.1:
    # z knows only the penalty rule za, a penalty state.  Fig. 2: za can transit
    # to the unmarked w, so z is not marked; za is a penalty rule all the same.
    za, wa = ("z", "a"), ("w", "a")
    T2 = {za: {"w"}, wa: set()}
    assert xol.prj(T2, {za}).states == {"z"}
    j = xol.prj_closed(T2, {za}, rewarded={wa})
    assert j.rules == {za} and j.states == frozenset()
    # w knows a rule, so PEN-3 does not apply; a state nobody knows a rule at is never marked.
    assert "v" not in xol.prj_closed({("y", "a"): {"v"}}, set()).states


@pytest.mark.spec("PRJ-7")
def test_irrational_rules_count_as_under_section_2_1():
    # s also knows the irrational sb, which leads to the unmarked u: it does not
    # count, so with sa closed s is marked.  Here sa leads only to t.
    T3 = {sa: {"t"}, ta: set(), ("s", "b"): {"u"}, ua: set()}
    j = xol.prj_closed(T3, {ta}, irrational={("s", "b")}, rewarded={ua})
    assert j.states == {"t", "s"} and j.rules == {ta, sa}
    # Without the irrational flag sb is open: s stays unmarked.
    assert xol.prj_closed(T3, {ta}, rewarded={ua}).states == {"t"}


@pytest.mark.spec("PRJ-7")
def test_the_least_fixpoint_leaves_a_loop_unmarked():
    # ya leads only back to y: marking y is consistent, but nothing forces it.
    assert xol.prj_closed({("y", "a"): {"y"}}, set()).states == frozenset()
    assert spec_forms.prj_closed({("y", "a"): {"y"}}, set()).states == frozenset()


@pytest.mark.spec("PRJ-1", "PRJ-7")
def test_malformed_input_is_rejected():
    with pytest.raises(xol.SpecError, match=r"\[PRJ-1\]"):
        xol.prj_closed([(xa, {"y"})], set())
    with pytest.raises(xol.SpecError, match=r"\[PRJ-1\]"):
        xol.prj_closed({xa: iter(["y"])}, set())
    with pytest.raises(xol.SpecError, match=r"\[RULE-1\]"):
        xol.prj_closed({"xa": {"y"}}, set())
    with pytest.raises(xol.SpecError, match=r"\[RULE-2\]"):
        xol.prj_closed({xa: {float("nan")}}, set())
    with pytest.raises(xol.SpecError, match=r"\[PRJ-7\]"):
        xol.prj_closed({xa: {"y"}}, set(), rewarded="xa")


@pytest.mark.spec("PRJE-7", "PRJE-1", "PRJE-2", "PRJE-4")
def test_the_worked_example_of_the_two_episode_marks():
    # sa·ua·sa·ta, penalty.  §2.1: t knows only ta, so sa is judged, then s is a
    # penalty state, ua is judged and u follows.  Fig. 2: only t is marked (ta has
    # no successor but its penalty); s waits for u and u for s: neither.
    ep = [sa, ua, sa, ta]
    assert xol.prj_episode(ep, known_rules=ep) == {sa, ua, ta}
    for f in (xol.prj_episode_closed, spec_forms.prj_episode_closed):
        assert f(ep, known_rules=ep) == {sa, ta}


@pytest.mark.spec("PRJE-7")
def test_episode_mark_needs_every_successor_in_the_episode_marked():
    ep = [xa, ("y", "a"), xa, ("z", "a")]
    # xa is followed by y and by z; z's only rule ends the episode (closed),
    # y's only rule leads to x.  Fig. 2 marks z only (xa can go to y, ya to x),
    # and judges za and xa, which is followed by z once.  §2.1 marks x too (its
    # only rule is a penalty rule), hence y, and judges ya as well.
    assert xol.prj_episode_closed(ep, set(ep)) == {xa, ("z", "a")}
    assert xol.prj_episode(ep, set(ep)) == {xa, ("y", "a"), ("z", "a")}


@pytest.mark.spec("PRJE-7", "PRJE-3")
def test_the_agents_tables_count_at_the_episodes_states():
    # The episode wa·xa·ya·za of spec §7 under Fig. 2: za has no successor but
    # its penalty, so z is marked; ya leads only to z, so y is marked; xa leads
    # only to y and is closed, but x also knows xb, a rule outside the episode
    # that may lead anywhere: x stays unmarked and wa is not judged.
    ep = [("w", "a"), xa, ("y", "a"), ("z", "a")]
    assert xol.prj_episode_closed(ep, {("x", "b"), *ep}) == {xa, ("y", "a"), ("z", "a")}
    # xb irrational, or a penalty rule now (PL > gamma): it does not count, x is marked, wa judged.
    assert xol.prj_episode_closed(ep, {("x", "b"), *ep}, irrational={("x", "b")}) == set(ep)
    assert xol.prj_episode_closed(ep, {("x", "b"), *ep}, penalty_rules={("x", "b")}) == set(ep)
    # The last rule is also an earlier one that led on to x: now it has a successor that is not marked.
    ep2 = [xa, ("y", "a"), xa]
    assert xol.prj_episode_closed(ep2, set(ep2)) == {xa}
    assert xol.prj_episode(ep2, set(ep2)) == {xa, ("y", "a")}
    # ... unless it is a penalty rule already: then x is marked, and ya is judged.
    assert xol.prj_episode_closed(ep2, set(ep2), penalty_rules={xa}) == {xa, ("y", "a")}


@pytest.mark.spec("PRJE-7", "EPI-2")
def test_episode_input_is_checked_as_prj_episode_checks_it():
    with pytest.raises(xol.SpecError, match=r"\[EPI-2\]"):
        xol.prj_episode_closed([], set())
    with pytest.raises(xol.SpecError, match=r"\[EPI-1\]"):
        xol.prj_episode_closed({xa}, set())
    with pytest.raises(xol.SpecError, match=r"\[PRJE-3\]"):
        xol.prj_episode_closed([xa], known_rules="xa")
