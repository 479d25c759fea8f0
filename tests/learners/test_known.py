"""Which rules a learner knows at a state (KNOW-1 .. KNOW-3, interpretation L-9).

Expected values are worked out by hand from the clauses.  The running example
is one penalty-ended episode ``s·a, t·a`` with actions ``a`` and ``b``: ``ta``
received the penalty; ``sa`` led to ``t``.
"""

import io

import pytest

import xol
from xol import persist
from xol.known import KNOWN_READINGS, check_known, known_rules_at

LEARNERS = [xol.PARP, xol.PAPS, xol.ImprovedPARP]
EPISODE = [("s", "a"), ("t", "a")]


def _penalised(cls, **config):
    ag = cls(["a", "b"], cls.Config(gamma=0.0, **config) if cls is xol.ImprovedPARP else cls.Config(**config), seed=0)
    for s, a in EPISODE:
        ag.take(s, a)
    ag.end_episode("penalty")
    return ag


def _judged(ag, rule):
    """Whether ``rule`` is a penalty rule of ``ag`` now (PARP: judged; PAPS: marked; Improved PARP: PL > 0)."""
    if isinstance(ag, xol.PARP):
        return rule in ag.judgment()[0]
    if isinstance(ag, xol.PAPS):
        return bool(ag.marked[ag.rule(*rule)])
    return ag.penalty_level(*rule) > 0.0


@pytest.mark.spec("KNOW-1", "PEN-4", "PARP-1", "PAPS-1", "IPARP-2")
@pytest.mark.parametrize("mark", ["s2.1", "fig2-closed"])
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
def test_by_default_an_untried_action_keeps_its_state_safe(cls, mark):
    # t has the untried tb besides the penalised ta: tb is known (KNOW-1), neither a penalty rule nor
    # irrational, so t is no penalty state and sa, which led only to t, is not judged.
    ag = _penalised(cls, mark=mark)
    assert _judged(ag, ("t", "a")) and not _judged(ag, ("s", "a"))
    assert ag.policy("s") == {"a": 0.5, "b": 0.5}  # nothing at s is avoided
    assert ag.policy("t") == {"a": 0.0, "b": 1.0}  # ta is


@pytest.mark.spec("KNOW-3", "PEN-2", "PRJE-3")
@pytest.mark.parametrize("mark", ["s2.1", "fig2-closed"])
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
def test_under_selected_a_state_knowing_one_penalised_rule_is_a_penalty_state(cls, mark):
    # known="selected": t knows ta only, which is penalised, so t is a penalty state (under Fig. 2 too: ta is
    # closed, its consequence a penalty) and sa, which led to t, is judged.  s knows sa only: a penalty state too.
    ag = _penalised(cls, mark=mark, known="selected")
    assert _judged(ag, ("t", "a")) and _judged(ag, ("s", "a"))
    assert ag.policy("s") == {"a": 0.0, "b": 1.0}  # the untried sb is taken


@pytest.mark.spec("KNOW-1")
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
def test_once_every_action_at_a_state_is_penalised_it_is_a_penalty_state(cls):
    # Under the default the spread waits until t has no safe action left: tb penalised too, then an
    # episode s·a, t·b judges sa through the penalty state t.
    ag = _penalised(cls)
    for episode in ([("t", "b")], [("s", "a"), ("t", "b")]):
        for s, a in episode:
            ag.take(s, a)
        ag.end_episode("penalty")
    assert _judged(ag, ("s", "a")) and not _judged(ag, ("s", "b"))


@pytest.mark.spec("KNOW-2", "PRJ-7", "PARP-2")
def test_under_fig2_parp_passes_untried_rules_as_not_closed():
    # sa led to t, whose ta was penalised.  Under Fig. 2, t is marked only if every rule known there is
    # closed; the untried tb is not (it can reach an unmarked state for all PARP knows), so t is unmarked
    # and sa is no penalty rule.
    ag = _penalised(xol.PARP, mark="fig2-closed")
    assert ag.untried_rules() == {ag.rule("s", "b"), ag.rule("t", "b")}
    assert ag.judgment() == (frozenset({("t", "a")}), frozenset())


@pytest.mark.spec("KNOW-3")
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
@pytest.mark.parametrize("bad", ["all", "Actions", "", None, 1, ("actions",)])
def test_another_reading_is_refused_citing_know_3(cls, bad):
    with pytest.raises(xol.ConfigError) as e:
        cls.Config(known=bad)
    assert e.value.clause == "KNOW-3"


@pytest.mark.spec("KNOW-1", "KNOW-3")
def test_the_readings_and_their_helpers():
    assert KNOWN_READINGS == ("actions", "selected")
    assert all(c.Config().known == "actions" for c in LEARNERS)  # the default (L-9)
    assert check_known("actions") == "actions"
    import numpy as np

    sel = np.array([[False, True]])
    assert known_rules_at([4], sel, "selected") == {(4, 1)}
    assert known_rules_at([4], sel, "actions") == {(4, 0), (4, 1)}


@pytest.mark.spec("AG-12", "KNOW-3")
@pytest.mark.parametrize("cls", [xol.PAPS, xol.ImprovedPARP], ids=lambda c: c.__name__)
def test_the_reading_survives_save_and_load(cls):
    ag = _penalised(cls, known="selected")
    buf = io.BytesIO()
    persist.save(ag, buf)
    buf.seek(0)
    back = persist.load(buf)
    assert back.config.known == "selected" and back.policy("s") == ag.policy("s")
