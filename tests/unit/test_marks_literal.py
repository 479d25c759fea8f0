"""Fig. 2 as written, the mark ``"fig2-literal"`` (PRJ-6, PRJ-8, PRJE-8, interpretation I-3), against the other two.

Each expected judgment is derived in the comments from the clause text:

* ``"s2.1"`` (PEN-2, PRJE-3): a state is marked iff every rule known there is
  a penalty rule or irrational;
* ``"fig2-closed"`` (PRJ-7, PRJE-7): iff every rule known there is
  irrational or closed (never rewarded, every successor marked);
* ``"fig2-literal"`` (PRJ-8, PRJE-8): iff no rule known there is rational
  and not a penalty rule;

and under all three a rule is a penalty rule iff it was penalised or can
transit to a marked state (PEN-1).
"""

import pytest

import xol
from xol import spec_forms
from xol.marks import prj_episode_under, prj_under

xa, xb, sa, ta, ua, wa, wb = ("x", "a"), ("x", "b"), ("s", "a"), ("t", "a"), ("u", "a"), ("w", "a"), ("w", "b")

#: x can go to s (xa) or w (xb); s's one rule can lead to the trap t or to u, whose rule ua was rewarded;
#: w's one rule wa was tried and led nowhere recorded.  Rational: ua and xb.
T = {xa: {"s"}, xb: {"w"}, sa: {"t", "u"}, ta: set(), ua: set(), wa: set()}
PENALIZED, REWARDED, RATIONAL = {ta}, {ua}, {ua, xb}


@pytest.mark.spec("PRJ-6", "PRJ-7", "PRJ-8", "PEN-1", "PEN-2")
def test_three_marks_three_judgments_of_one_transition_system():
    # s2.1: t knows only the penalty rule ta -> marked; sa can reach t -> penalty;
    # s knows only sa -> marked; xa reaches s -> penalty; x keeps xb (not a
    # penalty rule: w is unmarked, wa is not a penalty rule) -> unmarked; u, w unmarked.
    s21 = xol.prj(T, PENALIZED)
    assert s21.states == {"t", "s"} and s21.rules == {ta, sa, xa}
    # closed: ta is closed (no successor, not rewarded) -> t marked; wa likewise ->
    # w marked; ua rewarded -> u unmarked; sa can reach the unmarked u -> not closed,
    # s unmarked; xa reaches the unmarked s -> not closed, x unmarked.  Penalty
    # rules: ta, and those that can reach t or w: sa, xb.
    closed = xol.prj_closed(T, PENALIZED, rewarded=REWARDED)
    assert closed.states == {"t", "w"} and closed.rules == {ta, sa, xb}
    # literal: t (ta), s (sa) and w (wa) have no rational rule -> marked; u keeps the
    # rational ua.  xa reaches s, xb reaches w, sa reaches t -> penalty rules; then x's
    # only rational rule xb is a penalty rule -> x marked too.
    literal = xol.prj_literal(T, PENALIZED, rational=RATIONAL)
    assert literal.states == {"t", "s", "w", "x"} and literal.rules == {ta, sa, xa, xb}
    assert spec_forms.prj_literal(T, PENALIZED, rational=RATIONAL) == literal
    assert prj_under("fig2-literal", T, PENALIZED, rational=RATIONAL, rewarded=REWARDED) == literal
    assert prj_under("fig2-closed", T, PENALIZED, rational=RATIONAL, rewarded=REWARDED) == closed
    assert prj_under("s2.1", T, PENALIZED, rational=RATIONAL, rewarded=REWARDED) == s21


#: A penalty-ended episode w·x·s·u·s·t: s's rule sa led to u once and to t once, and u's rule ua back to s.
#: Known besides the episode's own: xb (unclassified) and wb (rational).
EPISODE = [wa, xa, sa, ua, sa, ta]
KNOWN = [*EPISODE, xb, wb]


@pytest.mark.spec("PRJ-6", "PRJE-1", "PRJE-2", "PRJE-3", "PRJE-7", "PRJE-8")
def test_three_marks_three_judgments_of_one_episode():
    # s2.1: ta judged (PRJE-1) and t knows only ta -> t marked; sa precedes t ->
    # judged, s marked (sa only); xa and ua precede s -> judged, u marked; x keeps
    # the unjudged xb -> unmarked, so wa is not judged.
    assert xol.prj_episode(EPISODE, KNOWN) == {ta, sa, xa, ua}
    # closed: ta's only successor is its penalty -> closed, t marked; sa's
    # successors u and t, ua's successor s: s and u wait on each other, so the
    # least fixpoint marks neither; x keeps xb.  Judged: ta, and sa (precedes t).
    assert xol.prj_episode_closed(EPISODE, KNOWN) == {ta, sa}
    # literal: t, s, u have no rational rule -> marked (judging sa, xa, ua); x's
    # rules are xa (judged) and xb (unclassified): no unmarked rational rule -> x
    # marked, so wa is judged too; w keeps the rational wb.
    want = {ta, sa, ua, xa, wa}
    assert xol.prj_episode_literal(EPISODE, KNOWN, rational=[wb]) == want
    assert spec_forms.prj_episode_literal(EPISODE, KNOWN, rational=[wb]) == want
    assert prj_episode_under("fig2-literal", EPISODE, KNOWN, rational=[wb]) == want
    # With xb rational, x stays safe and wa is not judged.
    assert xol.prj_episode_literal(EPISODE, KNOWN, rational=[wb, xb]) == {ta, sa, ua, xa}


@pytest.mark.spec("PRJ-8", "PRJE-8", "PEN-3")
def test_a_state_with_no_known_rule_is_never_marked_and_a_rational_rule_is_known():
    # z is only a successor: no rule known there (PEN-3), so ya is not a penalty rule.
    j = xol.prj_literal({("y", "a"): {"z"}}, set(), rational={("y", "a")})
    assert j.states == set() and j.rules == set()
    # A rational rule absent from transitions is still known at its state (PRJ-3, PRJ-8).
    j = xol.prj_literal({("y", "a"): set()}, {("y", "a")}, rational={("y", "b")})
    assert j.states == set()


@pytest.mark.spec("PRJ-8", "PRJE-8")
def test_a_rule_both_rational_and_irrational_is_rejected():
    with pytest.raises(xol.SpecError, match=r"\[PRJ-8\]"):
        xol.prj_literal(T, PENALIZED, irrational={xb}, rational={xb})
    with pytest.raises(xol.SpecError, match=r"\[PRJE-8\]"):
        xol.prj_episode_literal(EPISODE, KNOWN, irrational=[xb], rational=[xb])
    with pytest.raises(xol.SpecError, match=r"\[PRJ-8\]"):
        xol.prj_literal(T, PENALIZED, rational="xb")
