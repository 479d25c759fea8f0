"""Every refusal the conformance suite asks for names a clause, and a MUST clause (issue 30)."""

from __future__ import annotations

import pytest

from xol import clauses
from xol.conformance.adapter import ReferenceAdapter

from .helpers import SUITE


def _create(adapter: ReferenceAdapter, learner: str, config: dict) -> dict:
    return adapter.handle(
        {"cmd": "create", "seq": 1, "agent": "a", "learner": learner, "config": config, "actions": [0, 1]}
    )


@pytest.mark.spec("VEC-21", "AG-9b", "KIND-2")
def test_a_field_the_learner_does_not_have_is_refused_citing_ag_9b():
    adapter = ReferenceAdapter()
    for learner, field, value in (("RPM", "mark", "s2.1"), ("PARP", "kinds", None), ("PAPS", "gamma", 0.8)):
        reply = _create(adapter, learner, {field: value})
        assert reply["error"]["clause"] == "AG-9b", (learner, field, reply)
        assert repr(field) in reply["error"]["message"]
    assert _create(adapter, "ImprovedPARP", {"kinds": None}) == {"seq": 1, "result": {}}


@pytest.mark.spec("VEC-21", "KNOW-3", "PRJ-6", "PL-7")
def test_a_value_of_no_known_name_is_refused_citing_its_must_clause():
    adapter = ReferenceAdapter()
    for learner, field, value, clause in (
        ("PARP", "known", "all", "KNOW-3"),
        ("PAPS", "mark", "s2", "PRJ-6"),
        ("ImprovedPARP", "counting", "twice", "PL-7"),
    ):
        reply = _create(adapter, learner, {field: value})
        assert reply["error"]["clause"] == clause, (learner, field, reply)
        assert clauses.load()[clause]["level"] == "MUST"


@pytest.mark.spec("VEC-6", "VEC-21", "CONF-11")
def test_every_rejection_vector_names_a_must_clause():
    """A rejection whose clause is a MAY clause could be refused by no one: each names a MUST clause."""
    index = clauses.load()
    bad = [
        (v["id"], v["expected"]["error"]["clause"])
        for _, v in SUITE.vectors
        if "error" in v["expected"] and index[v["expected"]["error"]["clause"]]["level"] != "MUST"
    ]
    assert not bad
    refused = {v["id"] for _, v in SUITE.vectors if v["operation"] == "run" and "error" in v["expected"]}
    families = {i.split("/")[0] for i in refused}
    assert {"learner_parp", "learner_paps", "learner_improved_parp", "learner_rpm", "beyond"} <= families
