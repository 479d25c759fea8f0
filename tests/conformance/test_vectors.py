"""The vector files: schemas, freshness, ids, clauses, encoding order, margins."""

from __future__ import annotations

import json

import pytest

import xol
from xol import clauses
from xol.conformance.encoding import canonical_key
from xol.conformance.learner_families import MARGIN
from xol.conformance.operations import sample_walk
from xol.conformance.vectors import SCHEMA_DIR, VECTOR_DIR, is_optional, validator
from xol.conformance.vectors_cli import main as vectors_main
from xol.conformance.vectors_cli import stale_files

from .helpers import SUITE  # noqa: E402


def _vectors():
    return [v for _, v in SUITE.vectors]


@pytest.mark.spec("VEC-2", "VEC-14")
def test_every_schema_is_a_valid_2020_12_schema():
    from jsonschema import Draft202012Validator

    ids = []
    for path in sorted(SCHEMA_DIR.glob("*.json")):
        schema = json.loads(path.read_text(encoding="utf-8"))
        Draft202012Validator.check_schema(schema)
        ids.append(schema["$id"])
        validator(schema["$id"])  # every $ref resolves
    assert "urn:xol:conformance:protocol" in ids


@pytest.mark.spec("VEC-1", "VEC-2", "CONF-9")
def test_every_shipped_vector_file_is_well_formed():
    assert SUITE.problems == []
    assert len(SUITE.vectors) > 400


@pytest.mark.spec("VEC-11")
def test_generated_files_match_the_reference():
    stale = stale_files()
    assert not stale, "regenerate with `xol vectors generate`:\n" + "\n".join(stale.values())


@pytest.mark.spec("VEC-11")
def test_vectors_check_command_passes(capsys):
    assert vectors_main(["check"]) == 0
    assert "up to date" in capsys.readouterr().out


@pytest.mark.spec("VEC-16")
def test_ids_do_not_give_away_the_outcome():
    import re

    words = re.compile(r"reject|error|valid|pass|fail", re.I)
    told = [v["id"] for v in _vectors() if words.search(v["id"])]
    assert not told, f"ids that name the expected outcome: {told}"
    assert sum("error" in v["expected"] for v in _vectors()) >= 20  # the rejections are there, named by input


@pytest.mark.spec("VEC-3")
def test_ids_are_unique_and_name_their_family():
    ids = [v["id"] for v in _vectors()]
    assert len(ids) == len(set(ids))
    assert all(v["id"].split("/")[0] == v["family"] for v in _vectors())


@pytest.mark.spec("VEC-4")
def test_every_cited_clause_exists():
    index = clauses.load()
    unknown = {(v["id"], c) for v in _vectors() for c in v["clauses"] if c not in index}
    assert not unknown


@pytest.mark.spec("VEC-10")
def test_generated_sets_are_in_canonical_order():
    for file, v in SUITE.vectors:
        if not file.endswith("generated.json") or "output" not in v["expected"]:
            continue
        out = v["expected"]["output"]
        for key in v["compare"].get("sets", []) + v["compare"].get("maps", []):
            keys = [canonical_key(x if key in v["compare"].get("sets", []) else x[0]) for x in out[key]]
            assert keys == sorted(keys), (v["id"], key)


@pytest.mark.spec("VEC-12", "VEC-13")
def test_learner_vectors_keep_u_away_from_boundaries():
    runs = [v for v in _vectors() if v["operation"] == "run" and "output" in v["expected"]]
    assert {v["family"] for v in runs} >= {"learner_improved_parp", "learner_paps", "learner_parp", "beyond"}
    for v in runs:
        steps = [e for e in v["input"]["trace"] if "observation" in e]
        assert len(steps) == len(v["expected"]["output"]["steps"]), v["id"]
        for event, want in zip(steps, v["expected"]["output"]["steps"]):
            assert len(want["distribution"]) == len(v["input"]["actions"])
            total = 0.0
            for p in want["distribution"]:
                if p > 0:
                    total += p
                    assert abs(event["u"] - total) > MARGIN, v["id"]


def _parp_steps(vector: dict, **config) -> list[dict]:
    """The steps the reference PARP takes on ``vector``'s trace, its config updated by ``config``."""
    x = vector["input"]
    agent = xol.PARP(x["actions"], xol.PARPConfig(**{**x["config"], **config}))
    steps = []
    for event in x["trace"]:
        if "observation" in event:
            dist = agent.policy(event["observation"])
            action = sample_walk(dist, event["u"])
            agent.take(event["observation"], action)
            steps.append({"distribution": list(dist.values()), "action": action})
        else:
            agent.end_episode(event["outcome"], kind=event["kind"])
    return steps


@pytest.mark.spec("VEC-12", "PARP-4b", "VEC-15")
def test_parp_runs_state_their_level_but_the_one_of_the_default():
    """Every PARP run states its ``level`` (format 1.3), but one hand-worked vector, where the two readings part.

    So no run hangs on PARP's default, and the default itself is tested: at
    step 10 every rule at x is a penalty rule, x0 with k = 3 of n = 4, x1
    with k = n = 1; the Wilson lower bound, the default (0.3006 against
    0.2065), takes x1 for sure, ``k/n`` (0.75 against 1.0) x0.
    """
    runs = [v for v in _vectors() if v["family"] == "learner_parp" and "output" in v["expected"]]
    absent = [v for v in runs if "level" not in v["input"]["config"]]
    assert [v["id"] for v in absent] == ["learner_parp/level-absent-every-rule-penalised"]
    (default,) = absent
    assert default["generator"]["name"] == "hand" and default["format_version"] == "1.3"
    want = default["expected"]["output"]["steps"]
    assert want[9] == {"distribution": [0.0, 1.0], "action": 1} and want[10]["action"] == 0
    assert _parp_steps(default, level="point")[9]["distribution"] == [1.0, 0.0]
    by = {v["id"]: v for v in runs}
    for level in ("point", "wilson-lower"):
        twin = by[f"learner_parp/level-{level}-every-rule-penalised"]
        assert twin["input"]["trace"] == default["input"]["trace"] and twin["input"]["config"]["level"] == level
    assert by["learner_parp/level-wilson-lower-every-rule-penalised"]["expected"]["output"]["steps"] == want
    assert by["learner_parp/level-point-every-rule-penalised"]["expected"]["output"]["steps"] != want


@pytest.mark.spec("VEC-15")
def test_hand_written_edge_cases_exist_for_every_core_family():
    hand = {v["family"] for f, v in SUITE.vectors if v["generator"]["name"] == "hand"}
    assert "beyond" in hand, "the optional family too"
    assert hand >= {
        "detours",
        "rational_rules",
        "classify",
        "prj",
        "prj_episode",
        "penalty_level",
        "selection",
        "ps_credits",
    }
    assert all(f.endswith("edge-cases.json") for f, v in SUITE.vectors if v["generator"]["name"] == "hand")


@pytest.mark.spec("VEC-6")
def test_rejection_vectors_name_a_must_clause():
    index = clauses.load()
    rejections = [v for v in _vectors() if "error" in v["expected"]]
    assert len(rejections) >= 10
    for v in rejections:
        assert index[v["expected"]["error"]["clause"]]["level"] == "MUST", v["id"]


@pytest.mark.spec("VEC-7")
def test_variants_are_optional_and_the_rest_required():
    optional = {v["id"] for v in _vectors() if is_optional(v)}
    assert "selection/rpm-mode" in optional and "penalty_level/counts-once" in optional
    assert "prj/docstring-trap" not in optional
    # PARP-4b is a MUST since "wilson-lower" became the default (L-3, format 1.3): its vectors are required.
    assert clauses.load()["PARP-4b"]["level"] == "MUST"
    assert {
        "learner_parp/level-wilson-lower-every-rule-penalised",
        "learner_parp/level-wilson-lower-mdp-6x2",
    }.isdisjoint(optional)


def test_vector_dir_is_the_shipped_package_data():
    assert (VECTOR_DIR / "prj" / "generated.json").exists()


@pytest.mark.spec("VEC-11")
def test_generate_writes_the_shipped_files_and_list_counts_them(tmp_path, capsys):
    assert vectors_main(["generate", "--dir", str(tmp_path)]) == 0
    for path in tmp_path.rglob("*.json"):
        assert path.read_bytes() == (VECTOR_DIR / path.relative_to(tmp_path)).read_bytes(), path.name
    assert vectors_main(["list"]) == 0
    out = capsys.readouterr().out
    assert "learner_improved_parp" in out and "prj" in out
