"""Invariants of the Fig. 2 state mark against §2.1's (PRJ-6, PRJ-7, PRJE-7, interpretation I-3), and PARP's
incremental judgment under Fig. 2 as written against ``prj_literal`` (PARP-2, PARP-6, PRJ-8)."""

import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

import xol
from tests import strategies as S
from tests.learners.strategies_learners import state_of
from tests.learners.test_parp_incremental import ACTS as PARP_ACTS
from tests.learners.test_parp_incremental import levels as parp_levels
from tests.learners.test_parp_incremental import programs as parp_programs
from tests.learners.test_parp_incremental import readings as parp_readings
from tests.property.test_invariants import small_prj_inputs
from xol import spec_forms
from xol.prj_episode import episode_transitions
from xol.tables import IRRATIONAL


def _fig2_step(T, penalized, irrational, rewarded, states):
    """One application of PRJ-7's state mark to a set of marked states."""
    known = set(T) | set(penalized) | set(irrational) | set(rewarded)
    return frozenset(
        r[0]
        for r in known
        if all(q in irrational or (q not in rewarded and set(T.get(q, ())) <= states) for q in known if q[0] == r[0])
    )


#: PRJ's small inputs of ``test_invariants``, with a set of rewarded rules.
small = st.tuples(small_prj_inputs, st.frozensets(st.tuples(st.sampled_from("xyz"), st.sampled_from("ab")), max_size=2))


@pytest.mark.spec("PRJ-7")
@given(small)
def test_prj_closed_is_the_least_fixpoint_by_brute_force(args):
    # Every set of states is tried; PRJ-7's answer is a fixpoint of its state
    # mark and lies inside every other fixpoint.
    (T, pen, irr), won = args
    universe = sorted({s for s, _ in set(T) | pen | irr | won} | {s for succ in T.values() for s in succ})
    fixpoints = []
    for mask in range(1 << len(universe)):
        states = frozenset(s for i, s in enumerate(universe) if mask >> i & 1)
        if _fig2_step(T, pen, irr, won, states) == states:
            fixpoints.append(states)
    j = xol.prj_closed(T, pen, irr, won)
    assert j.states in fixpoints and all(j.states <= F for F in fixpoints)
    assert j.rules == pen | {r for r, succ in T.items() if succ & j.states}  # PEN-1


@st.composite
def one_consequence_each(draw):
    """Inputs where every known rule has exactly one consequence: a state, a penalty or a reward."""
    T, pen, won = {}, set(), set()
    for r in draw(st.sets(S.rules, max_size=12)):
        c = draw(st.one_of(S.states, st.sampled_from(["<penalty>", "<reward>"])))
        if c == "<penalty>":
            T[r] = set()
            pen.add(r)
        elif c == "<reward>":
            T[r] = set()
            won.add(r)
        else:
            T[r] = {c}
    return T, pen, draw(S.subset_of(list(T))), won


@pytest.mark.spec("PRJ-6", "PRJ-7", "PRJ-2")
@given(one_consequence_each())
def test_the_marks_agree_where_each_rule_has_one_consequence(args):
    # Deterministic outcomes: a rule is closed iff it is a penalty rule, so the two marks coincide (I-3).
    T, pen, irr, won = args
    assert xol.prj_closed(T, pen, irr, won) == xol.prj(T, pen, irr)


@pytest.mark.spec("PRJ-6", "PRJ-7", "PRJ-2")
@given(S.prj_inputs(), st.data())
def test_fig2_marks_no_more_than_section_2_1(args, data):
    # Where every known rule has some consequence (a recorded state, a penalty or
    # a reward), a closed rule is a penalty rule, so Fig. 2 marks a subset.
    T, pen, irr = args
    won = data.draw(S.subset_of(list(T)))
    lone = {r for r in set(T) | pen | irr if not T.get(r)} - pen - irr - won
    won = won | lone
    fig2, s21 = xol.prj_closed(T, pen, irr, won), xol.prj(T, pen, irr)
    assert fig2.states <= s21.states and fig2.rules <= s21.rules


@pytest.mark.spec("PRJ-7")
@given(S.prj_inputs(), st.data())
def test_fig2_more_irrational_or_penalised_never_fewer_marks(args, data):
    T, pen, irr = args
    won = data.draw(S.subset_of(list(T)))
    base = xol.prj_closed(T, pen, irr, won)
    more_irr = xol.prj_closed(T, pen, irr | data.draw(S.subset_of(list(T))), won)
    assert base.states <= more_irr.states and base.rules <= more_irr.rules
    assert base.rules <= xol.prj_closed(T, pen | data.draw(S.subset_of(list(T))), irr, won).rules


@pytest.mark.spec("PRJE-7", "PRJE-4")
@given(S.prj_episode_inputs())
def test_prj_episode_closed_judges_a_subset_of_section_2_1(args):
    ep, known, pen, irr = args
    out = xol.prj_episode_closed(ep, known, pen, irr)
    assert ep[-1] in out and out <= set(ep)
    assert out <= xol.prj_episode(ep, known, pen, irr)


@pytest.mark.spec("PRJE-7", "PRJ-7")
@given(S.episodes, st.data())
def test_prj_episode_closed_equals_prj_closed_when_known_rules_are_the_episodes(ep, data):
    irr = data.draw(S.subset_of(ep))
    own = xol.prj_closed(episode_transitions(ep), {ep[-1]}, irr)
    assert xol.prj_episode_closed(ep, set(ep), frozenset(), irr) == own.rules


def _one_successor_each(ep) -> bool:
    """Each rule of ``ep`` is followed by one state only, and the last rule occurs once."""
    nxt: dict = {}
    return ep.count(ep[-1]) == 1 and all(nxt.setdefault(r, ep[i + 1][0]) == ep[i + 1][0] for i, r in enumerate(ep[:-1]))


@pytest.mark.spec("PRJE-7", "PRJ-6")
@given(st.lists(S.rules, min_size=1, max_size=8).filter(_one_successor_each), st.data())
def test_the_episode_marks_agree_where_each_rule_leads_to_one_state(ep, data):
    # A rule of the episode is then closed iff it is judged, so the two marks coincide.
    extra = data.draw(st.lists(S.rules, max_size=6))
    known = frozenset(ep) | frozenset(extra)
    pen, irr = data.draw(S.subset_of(known)), data.draw(S.subset_of(known))
    assert xol.prj_episode_closed(ep, known, pen, irr) == xol.prj_episode(ep, known, pen, irr)


# --- Fig. 2 as written (PRJ-8, PRJE-8) ------------------------------------------------


@st.composite
def _literal_inputs(draw):
    """PRJ's inputs with a set of rational rules, disjoint from the irrational ones (RAT-3)."""
    T, pen, irr = draw(S.prj_inputs())
    rat = draw(S.subset_of([r for r in list(T) + draw(st.lists(S.rules, max_size=2)) if r not in irr]))
    return T, pen, irr, rat


@pytest.mark.spec("PRJ-8", "PEN-1")
@given(_literal_inputs())
def test_prj_literal_equals_its_spec_form(args):
    assert xol.prj_literal(*args) == spec_forms.prj_literal(*args)


@pytest.mark.spec("PRJ-8", "PRJ-6")
@given(_literal_inputs())
def test_fig2_literal_never_marks_fewer_than_section_2_1(args):
    # Every rational rule is known, and a state all of whose rules are penalty
    # rules or irrational has no unmarked rational rule: §2.1's fixpoint is a
    # pre-fixpoint of PRJ-8's marks, so it lies inside their least fixpoint.
    T, pen, irr, rat = args
    T2 = {**{r: set() for r in rat}, **T}
    lit, s21 = xol.prj_literal(T, pen, irr, rat), xol.prj(T2, pen, irr)
    assert s21.states <= lit.states and s21.rules <= lit.rules


@pytest.mark.spec("PRJ-8", "PRJ-5")
@given(_literal_inputs(), st.data())
def test_fig2_literal_fewer_rational_rules_never_fewer_marks(args, data):
    T, pen, irr, rat = args
    fewer = data.draw(S.subset_of(sorted(rat, key=repr)))
    base = xol.prj_literal(T, pen, irr, rat)
    less = xol.prj_literal({**{r: set() for r in rat}, **T}, pen, irr, fewer)
    assert base.states <= less.states and base.rules <= less.rules


@st.composite
def _episode_literal_inputs(draw):
    ep, known, pen, irr = draw(S.prj_episode_inputs())
    rat = draw(S.subset_of([r for r in sorted(set(known) | set(ep), key=repr) if r not in irr]))
    return ep, known, pen, irr, rat


@pytest.mark.spec("PRJE-8")
@given(_episode_literal_inputs())
def test_prj_episode_literal_equals_its_spec_form(args):
    assert xol.prj_episode_literal(*args) == spec_forms.prj_episode_literal(*args)


@pytest.mark.spec("PRJE-8", "PRJ-6")
@given(_episode_literal_inputs())
def test_prj_episode_literal_judges_a_superset_of_section_2_1(args):
    ep, known, pen, irr, rat = args
    assert xol.prj_episode(ep, set(known) | set(rat), pen, irr) <= xol.prj_episode_literal(ep, known, pen, irr, rat)


@pytest.mark.spec("PRJE-8", "PRJ-8")
@given(S.episodes, st.data())
def test_prj_episode_literal_equals_prj_literal_when_known_rules_are_the_episodes(ep, data):
    rat = data.draw(S.subset_of(sorted(set(ep[:-1]), key=repr)))
    own = xol.prj_literal(episode_transitions(ep), {ep[-1]}, rational=rat)
    assert xol.prj_episode_literal(ep, set(ep), rational=rat) == own.rules & set(ep)


# --- PARP keeps Fig. 2 as written current (PARP-2, PARP-6, PRJ-8) ----------------------------

#: Observations are rows of a declared space from BIG up, and every step's observation is a new
#: int object, as the soccer env gives them: the marks held must be the objects the full run holds.
BIG = 1000


@pytest.mark.spec("PARP-2", "PARP-6", "PRJ-8", "KNOW-1", "KNOW-3", "PARP-4a", "AG-6")
@settings(max_examples=300, deadline=None)
@given(parp_programs, parp_readings, parp_levels)
def test_parp_literal_incremental_judgment_equals_prj_literal_after_every_episode(program, known, level):
    """PARP under ``mark="fig2-literal"`` against ``prj_literal``'s spec form over its stored tables.

    After every ended episode: the judgment kept incrementally is PRJ-8's least fixpoint over the
    stored transitions, penalised, irrational and rational rules, and equals that of an agent that
    recomputes it in full (``_full_recompute``, the spec path), with the same tables, ``live``
    counts, memory (bytes included) and policies.  A reward that makes a rule rational at a
    penalty state is the case that unmarks (reported as a hypothesis event); the hand example and
    the generated world of ``tests/learners/test_parp_incremental.py`` make sure it occurs.
    """
    config = xol.PARPConfig(mark="fig2-literal", known=known, level=level)
    inc, full = (xol.PARP(PARP_ACTS, config, seed=0, observations=BIG + 8) for _ in range(2))
    full._full_recompute = True
    for episode, outcome in program:
        for ag in (inc, full):
            for s, a in episode:
                ag.take(BIG + s, a)  # a new int object at every step
            if outcome is None:
                ag.reset_episode()
            else:
                ag.end_episode(outcome)
        rational = inc.rational_rules()
        expected = spec_forms.prj_literal(
            {r: set(succ) for r, succ in inc.transitions.items()}, inc.penalized, inc.irrational_rules(), rational
        )
        assert inc.penalty_rules == set(expected.rules) and inc.penalty_states == set(expected.states)
        assert (inc.penalty_rules, inc.penalty_states) == (full.penalty_rules, full.penalty_states)
        # PRJ-8 itself: a known state is marked iff no rational rule there is unmarked
        for s in {r[0] for r in inc.transitions}:
            safe = any(r[0] == s and r not in inc.penalty_rules for r in rational)
            assert (s in inc.penalty_states) != safe
            # live keeps its meaning: the known rules at s neither irrational nor penalty rules
            n_live = sum(
                1 for r in inc.transitions if r[0] == s and inc.cls[r] != IRRATIONAL and r not in inc.penalty_rules
            )
            assert inc.live[s] == n_live
        assert state_of(inc) == state_of(full)
        assert inc.memory() == full.memory()  # the sets allocated alike, holding the objects the full run holds
        for s in range(8):
            assert inc.policy(BIG + s) == full.policy(BIG + s) == inc.policy_spec(BIG + s)
    assert inc.recomputations == 0
    event(f"states judged again: {'some' if inc.revisited else 'none'}")
