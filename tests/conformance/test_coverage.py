"""Every in-scope MUST clause has a vector; every spec file has a scope decision (CONF-11)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from xol import clauses
from xol.conformance.vectors import is_optional

from .helpers import SUITE

SCOPE = json.loads((Path(__file__).resolve().parents[2] / "conformance" / "scope.json").read_text(encoding="utf-8"))


def _index():
    return clauses.load()


@pytest.mark.spec("CONF-11")
def test_every_spec_file_has_a_scope_decision_with_a_reason():
    files = {c["file"] for c in _index().values()}
    decided = set(SCOPE["in_scope"]) | set(SCOPE["out_of_scope"])
    assert not files - decided, f"add these spec files to conformance/scope.json: {sorted(files - decided)}"
    assert not set(SCOPE["in_scope"]) & set(SCOPE["out_of_scope"])
    assert all(reason.strip() for reason in SCOPE["out_of_scope"].values())


@pytest.mark.spec("CONF-11")
def test_every_in_scope_must_clause_has_a_vector_or_a_stated_exemption():
    cited = {c for _, v in SUITE.vectors for c in v["clauses"]}
    missing = sorted(
        cid
        for cid, c in _index().items()
        if c["level"] == "MUST" and c["file"] in SCOPE["in_scope"] and cid not in cited and cid not in SCOPE["exempt"]
    )
    assert not missing, f"MUST clauses with no vector and no exemption in conformance/scope.json: {missing}"


@pytest.mark.spec("CONF-11")
def test_exemptions_are_live_in_scope_must_clauses_with_reasons():
    index = _index()
    cited = {c for _, v in SUITE.vectors for c in v["clauses"]}
    for cid, reason in SCOPE["exempt"].items():
        assert cid in index, f"{cid} is exempt but not a clause"
        assert index[cid]["file"] in SCOPE["in_scope"] and index[cid]["level"] == "MUST", cid
        assert cid not in cited, f"{cid} is exempt but has vectors: drop the exemption"
        assert reason.strip(), cid


@pytest.mark.spec("CONF-11", "VEC-18")
def test_what_json_cannot_carry_is_listed_with_a_reason():
    """Non-finite gamma, reward and ratio must be rejected (PL-4, PS-2), but no JSON text holds NaN or infinity."""
    index = _index()
    not_carried = SCOPE["not_carried"]
    assert {"PL-4", "PS-2"} <= set(not_carried)
    for cid, reason in not_carried.items():
        assert cid in index and index[cid]["file"] in SCOPE["in_scope"], cid
        assert "JSON" in reason, cid
    with pytest.raises(ValueError):
        json.dumps({"gamma": float("nan")}, allow_nan=False)


@pytest.mark.spec("CONF-11", "VEC-19")
def test_an_optional_spec_file_is_covered_by_its_optional_family():
    """An in-scope file under 'optional' is covered by the vectors of the family named there, marked optional."""
    index = _index()
    optional = SCOPE["optional"]
    assert optional == {"spec/beyond.md": "beyond"}
    for spec_file, family in optional.items():
        assert spec_file in SCOPE["in_scope"], spec_file
        assert SUITE.optional.get(family) == {"spec": spec_file}, f"{family} is not marked optional for {spec_file}"
        cited = {c for _, v in SUITE.vectors if v["family"] == family for c in v["clauses"]}
        missing = sorted(
            cid
            for cid, c in index.items()
            if c["file"] == spec_file and c["level"] == "MUST" and cid not in cited and cid not in SCOPE["exempt"]
        )
        assert not missing, f"MUST clauses of {spec_file} with no vector of {family} and no exemption: {missing}"
    marked = set(SUITE.optional)
    assert marked == set(optional.values()), "every optional family belongs to an in-scope spec file"


@pytest.mark.spec("CONF-11", "VEC-7")
def test_every_in_scope_must_clause_has_a_required_vector():
    """A MUST clause cited only by vectors that also cite a MAY clause is never required of anyone (VEC-7).

    Each in-scope MUST clause that is not exempt must be cited by at least one
    vector that cites no MAY clause, so that a run without ``--strict`` fails
    on a misreading of it.
    """
    index = _index()
    required = {c for _, v in SUITE.vectors if not is_optional(v) for c in v["clauses"]}
    missing = sorted(
        cid
        for cid, c in index.items()
        if c["level"] == "MUST"
        and c["file"] in SCOPE["in_scope"]
        and cid not in SCOPE["exempt"]
        and cid not in required
    )
    assert not missing, f"MUST clauses cited by optional vectors only (split the MAY clause, add a vector): {missing}"


@pytest.mark.spec("CONF-11", "VEC-7")
def test_no_must_sits_inside_a_may_clause():
    """A MAY clause states a variant only: a requirement inside it would make every vector citing it optional.

    Split such a clause: the requirement (a refusal of other values, say) in a
    MUST clause of its own, the variant in the MAY clause (PL-7 and PL-7a,
    SEL-4 and SEL-4a, KNOW-3 and KNOW-3a).
    """
    inside = sorted(cid for cid, c in _index().items() if c["level"] == "MAY" and re.search(r"\bMUST\b", c["text"]))
    assert not inside, f"MAY clauses that hold a MUST: {inside}"


@pytest.mark.spec("CONF-11")
def test_a_may_clause_with_a_must_is_caught():
    """The check above can fail: a MAY clause with a MUST in it is found (the shape of the old KNOW-3)."""
    text = 'A learner MAY offer `known="selected"`.  Any other value MUST be rejected citing KNOW-3.'
    (clause,) = clauses.parse(f"(KNOW-9)=\n**KNOW-9** (MAY). {text}\n", "spec/x.md")
    assert clause["level"] == "MAY" and re.search(r"\bMUST\b", clause["text"])
