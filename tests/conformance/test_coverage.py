"""Every in-scope MUST clause has a vector; every spec file has a scope decision (CONF-11)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from xol import clauses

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
