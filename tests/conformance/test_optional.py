"""Optional families: marked in their files, declared in the handshake, skipped aloud (VEC-19, PROTO-12, CONF-17).

The one optional family is ``beyond`` (spec/beyond.md: penalty kinds and
set_gamma).  An adapter that does not declare it is never sent its vectors,
sees them skipped and counted, and keeps the verdicts it had without them;
one that declares it is judged on it like any family (CONF-18).
"""

from __future__ import annotations

import json

import pytest

from xol.conformance import report
from xol.conformance.adapter import ReferenceAdapter
from xol.conformance.runner import Limits, run_suite, unsupported_reason
from xol.conformance.vectors import VECTOR_DIR, dump, load_suite, validator

from .helpers import SUITE, by_id, in_process
from .mutants import BEYOND_MUTANTS, MUTANTS

BEYOND = [v for _, v in SUITE.vectors if v["family"] == "beyond"]
REQUIRED = [f for f in SUITE.families() if f not in SUITE.optional]


class Recorder(ReferenceAdapter):
    """The reference adapter, keeping every message, its handshake reply changed by ``edit``."""

    def __init__(self, edit=None, **kwargs):
        super().__init__(name="recorder", **kwargs)
        self.log: list[dict] = []
        self.edit = edit

    def handle(self, message):
        self.log.append(message)
        reply = super().handle(message)
        if message["cmd"] == "start" and self.edit is not None:
            self.edit(reply)
        return reply


def _version_2_0(reply):
    """A version 2.0 adapter's handshake: no minor, no optional families."""
    reply.pop("minor", None)
    reply["implementation"].pop("optional_families", None)


def _rows(table: str) -> dict[str, list[str]]:
    """``{family: the cells of its row}`` of a printed table."""
    return {cells[0]: cells for cells in map(str.split, table.splitlines()) if cells and cells[0] in REQUIRED}


def test_the_suite_has_one_optional_family_with_vectors_of_every_kind():
    assert SUITE.optional == {"beyond": {"spec": "spec/beyond.md"}}
    assert len(BEYOND) >= 40
    assert any("error" in v["expected"] for v in BEYOND), "configurations KIND-2 refuses"
    assert any(v["expected"].get("output", {}).get("rejected") for v in BEYOND), "requests rejected mid-run"
    assert any(any("set_gamma" in e for e in v["input"]["trace"]) for v in BEYOND if "output" in v["expected"])
    assert {v["generator"]["name"] for v in BEYOND} == {"hand", "xol.conformance.generate"}


@pytest.mark.spec("CONF-17", "PROTO-12", "CONF-3")
@pytest.mark.parametrize("how", ["declares none", "version 2.0"])
def test_an_adapter_without_the_family_gets_it_skipped_aloud_and_passes_the_required_ones(how, tmp_path):
    if how == "declares none":
        rec = Recorder(optional_families=())
    else:
        rec = Recorder(edit=_version_2_0)
    run = run_suite(in_process(lambda: rec), suite=SUITE)
    skipped = [r for r in run.results if r.family == "beyond"]
    assert len(skipped) == len(BEYOND)
    assert all(r.status == "skip" and r.unsupported and not r.required for r in skipped)
    assert {r.message for r in skipped} == {unsupported_reason("beyond")}
    # Never sent: no create, set_gamma or run of the family reached the adapter.
    assert not [m for m in rec.log if str(m.get("agent", m.get("vector", {}).get("id", ""))).startswith("beyond/")]
    assert not [m for m in rec.log if m["cmd"] == "set_gamma"]
    # The required families pass as before, strict or not.
    assert all(r.status == "pass" for r in run.results if r.family != "beyond")
    assert report.exit_code(run) == 0 and report.exit_code(run, strict=True) == 0
    table = report.format_table(run, strict=True)
    assert f"{len(BEYOND)} optional vectors skipped: family beyond not supported" in table
    assert "SKIP (optional)" in table and "PARTIAL" not in table
    assert "exit 0: PASS (--strict)" in table
    path = tmp_path / "r.json"
    report.write_json(run, path, strict=True)
    doc = json.loads(path.read_text())
    assert not list(validator("urn:xol:conformance:report").iter_errors(doc))
    assert doc["unsupported"] == {"beyond": len(BEYOND)} and doc["exit_code"] == 0
    assert sum(r["unsupported"] for r in doc["results"]) == len(BEYOND)


@pytest.mark.spec("CONF-17")
def test_the_required_families_verdicts_are_those_without_the_optional_files():
    without = run_suite(in_process(lambda: ReferenceAdapter(optional_families=())), suite=SUITE.select(REQUIRED))
    both = run_suite(in_process(lambda: ReferenceAdapter(optional_families=())), suite=SUITE)
    assert _rows(report.format_table(without)) == _rows(report.format_table(both))
    assert report.verdict(without) == report.verdict(both)
    # ... and so when a required family fails: the optional family neither adds to nor hides the failure.
    from .faulty import make

    broken = [
        run_suite(in_process(make("wrong-answer", "prj/docstring-trap")), suite=s)
        for s in (SUITE.select(REQUIRED), SUITE)
    ]
    assert [report.exit_code(r) for r in broken] == [1, 1]
    assert _rows(report.format_table(broken[0])) == _rows(report.format_table(broken[1]))


@pytest.mark.spec("PROTO-12", "PROTO-2")
def test_the_handshake_carries_minor_1_and_the_reference_declares_the_family():
    rec = Recorder()
    run = run_suite(in_process(lambda: rec), families=["beyond"], suite=SUITE)
    assert rec.log[0] == {"cmd": "start", "version": 2, "minor": 1}
    reply = ReferenceAdapter().handle(rec.log[0])
    assert reply["minor"] == 1 and reply["implementation"]["optional_families"] == ["beyond"]
    assert run.implementation["optional_families"] == ["beyond"]
    assert len(run.results) == len(BEYOND) and all(r.status == "pass" and r.required != _may(r) for r in run.results)
    assert {m["cmd"] for m in rec.log} >= {"create", "policy", "take", "end_episode", "set_gamma"}


def _may(result) -> bool:
    from xol.conformance.vectors import is_optional

    return is_optional(next(v for v in BEYOND if v["id"] == result.vector_id))


@pytest.mark.spec("PROTO-12")
def test_declaring_optional_families_without_minor_1_is_a_failed_handshake():
    def no_minor(reply):
        reply.pop("minor")

    run = run_suite(in_process(lambda: Recorder(edit=no_minor)), families=["detours"], suite=SUITE)
    assert run.results and all(r.status == "error" and "handshake" in r.message for r in run.results)
    assert "minor" in run.results[0].message


@pytest.mark.spec("PROTO-12", "CONF-16")
def test_protocol_1_never_sends_an_optional_family():
    rec = Recorder()
    run = run_suite(in_process(lambda: rec), families=["beyond", "detours"], suite=SUITE, limits=Limits(protocol=1))
    assert rec.log[0] == {"cmd": "start", "version": 1}
    assert all(r.status == "skip" and r.unsupported for r in run.results if r.family == "beyond")
    assert all(r.status == "pass" for r in run.results if r.family == "detours")


@pytest.mark.spec("PROTO-12", "PROTO-7")
def test_an_optional_family_runs_when_declared_whatever_families_lists():
    def only_detours(reply):
        reply["implementation"]["families"] = ["detours"]

    run = run_suite(in_process(lambda: Recorder(edit=only_detours)), families=["beyond", "prj"], suite=SUITE)
    assert all(r.status == "pass" for r in run.results if r.family == "beyond")
    assert all(r.status == "skip" and not r.unsupported for r in run.results if r.family == "prj")


@pytest.mark.spec("CONF-18", "CONF-12")
@pytest.mark.parametrize("name", BEYOND_MUTANTS)
def test_a_declared_optional_family_is_judged_like_a_required_one(name):
    """Each mutant of the family fails its vectors as required ones, and the run."""
    mutant = next(m for m in MUTANTS if m.name == name)
    run = run_suite(in_process(mutant.factory), families=["beyond"], suite=SUITE)
    caught = [r for r in run.results if r.status == "fail"]
    assert caught and any(r.required for r in caught), name
    assert report.exit_code(run) == 1
    hand = {v["id"] for v in BEYOND if v["generator"]["name"] == "hand"}
    assert hand & {r.vector_id for r in caught}, f"{name} is caught by no hand-worked vector (VEC-15)"


class WrongPolicyOf(ReferenceAdapter):
    """The reference adapter, reporting every distribution of one agent as all on the last action."""

    def __init__(self, agent):
        super().__init__(name="wrong-policy")
        self.target = agent

    def handle(self, message):
        reply = super().handle(message)
        if message["cmd"] == "policy" and message["agent"] == self.target:
            return {**reply, "result": {"distribution": [0.0] * (len(reply["result"]["distribution"]) - 1) + [1.0]}}
        return reply


@pytest.mark.spec("CONF-18", "VEC-7")
@pytest.mark.parametrize("clause", ["SEL-4a", "KIND-5"])
def test_a_may_variant_of_the_optional_family_stays_optional(clause):
    """A vector citing a MAY clause (here SEL-4a, RPM mode) is optional, one citing none required; either,
    answered with a wrong result, fails the run: an implementation that answers a variant offers it (VEC-7)."""
    target = next(v["id"] for v in BEYOND if clause in v["clauses"] and v["generator"]["name"] != "hand")
    run = run_suite(in_process(lambda: WrongPolicyOf(target)), families=["beyond"], suite=SUITE)
    r = by_id(run)[target]
    assert r.status == "fail" and r.required == (clause != "SEL-4a")
    assert report.exit_code(run) == 1


@pytest.mark.spec("VEC-19", "CONF-9", "VEC-14")
def test_files_of_one_family_must_agree_on_the_optional_mark(tmp_path):
    hand = json.loads((VECTOR_DIR / "beyond" / "edge-cases.json").read_text())
    unmarked = {k: v for k, v in hand.items() if k != "optional"}
    unmarked["vectors"] = [{**hand["vectors"][0], "id": "beyond/other-copy"}]
    (tmp_path / "beyond").mkdir()
    (tmp_path / "beyond" / "a.json").write_text(dump(hand))
    (tmp_path / "beyond" / "b.json").write_text(dump(unmarked))
    suite = load_suite(tmp_path)
    assert suite.optional == {"beyond": {"spec": "spec/beyond.md"}}
    assert [(p.file, p.path) for p in suite.problems] == [("beyond/b.json", "$.optional")]
    assert "VEC-19" in suite.problems[0].message
    assert {v["id"] for _, v in suite.vectors} == {v["id"] for v in hand["vectors"]}
    # A family without the mark in any file is required, as in format 1.0.
    (tmp_path / "beyond" / "a.json").unlink()
    suite = load_suite(tmp_path)
    assert suite.optional == {} and not suite.problems


@pytest.mark.spec("VEC-20", "VEC-12")
def test_rejected_events_are_end_or_set_gamma_events_and_the_rest_succeed():
    for v in BEYOND:
        if "error" in v["expected"]:
            assert v["input"]["trace"] == [] and v["expected"]["error"]["clause"] == "KIND-2", v["id"]
            continue
        trace = v["input"]["trace"]
        for r in v["expected"]["output"]["rejected"]:
            event = trace[r["event"]]
            assert "observation" not in event, v["id"]
            # a set_gamma to a learner without gamma is refused citing PROTO-13 (beyond/set-gamma-rpm)
            no_gamma = v["input"]["learner"] != "ImprovedPARP"
            assert r["clause"] == ("KIND-3" if "set_gamma" not in event else "PROTO-13" if no_gamma else "GAM-1"), v[
                "id"
            ]
    rejected = {r["event"] for v in BEYOND for r in v["expected"].get("output", {}).get("rejected", [])}
    assert rejected


class AcceptsEverything(ReferenceAdapter):
    """The reference adapter, answering {} to every end_episode and set_gamma it would reject."""

    def handle(self, message):
        reply = super().handle(message)
        if message["cmd"] in ("end_episode", "set_gamma") and "error" in reply:
            return {"seq": reply["seq"], "result": {}}
        return reply


class RejectsSetGamma(ReferenceAdapter):
    """The reference adapter, refusing every set_gamma citing GAM-1."""

    def handle(self, message):
        if message["cmd"] == "set_gamma":
            return {"seq": message["seq"], "error": {"message": "no", "clause": "GAM-1"}}
        return super().handle(message)


@pytest.mark.spec("VEC-20", "PROTO-13", "KIND-3", "GAM-1")
def test_a_request_to_reject_must_be_rejected_and_no_other():
    run = by_id(run_suite(in_process(AcceptsEverything), families=["beyond"], suite=SUITE))
    unknown = run["beyond/unknown-and-missing-kind"]
    assert unknown.status == "fail" and "trace[1]" in unknown.message and "citing KIND-3" in unknown.message
    wrong = run["beyond/set-gamma-wrong-kinds"]
    assert wrong.status == "fail" and "trace[4]" in wrong.message and "set_gamma" in wrong.message
    assert run["beyond/two-kinds-lexicographic"].status == "pass"  # nothing to reject there
    refused = by_id(run_suite(in_process(RejectsSetGamma), families=["beyond"], suite=SUITE))
    assert refused["beyond/set-gamma-mid-run"].status == "fail"
    assert "replied with an error" in refused["beyond/set-gamma-mid-run"].message
    assert refused["beyond/unknown-and-missing-kind"].status == "pass"


@pytest.mark.spec("VEC-20", "KIND-2")
def test_a_refused_configuration_sends_create_alone():
    rec = Recorder()
    ids = [v["id"] for v in BEYOND if "error" in v["expected"]]
    run = run_suite(in_process(lambda: rec), families=["beyond"], suite=SUITE)
    assert all(by_id(run)[i].status == "pass" for i in ids)
    sent = [m for m in rec.log if m.get("agent") in ids]
    assert sorted(m["agent"] for m in sent) == sorted(ids) and {m["cmd"] for m in sent} == {"create"}
    accepting = by_id(run_suite(in_process(AcceptsKinds), families=["beyond"], suite=SUITE))
    assert accepting["beyond/kinds-integer-names"].status == "fail"
    assert "must be rejected with an error citing KIND-2" in accepting["beyond/kinds-integer-names"].message


class AcceptsKinds(ReferenceAdapter):
    """The reference adapter taking any kind names, integers included (VEC-18 broken)."""

    def handle(self, message):
        if message["cmd"] == "create" and isinstance(message["config"].get("kinds"), list):
            message = {
                **message,
                "config": {**message["config"], "kinds": [str(k) for k in message["config"]["kinds"]]},
            }
        return super().handle(message)


@pytest.mark.spec("PROTO-13", "GAM-1")
def test_the_reference_answers_set_gamma_and_names_gam_1():
    adapter = ReferenceAdapter()
    config = {"reward": 1.0, "ratio": None, "competing": None, "gamma": 0.5, "kinds": ["a", "b"]}
    create = {"cmd": "create", "seq": 1, "agent": "x", "learner": "ImprovedPARP", "config": config, "actions": [0, 1]}
    assert adapter.handle(create) == {"seq": 1, "result": {}}
    ok = adapter.handle({"cmd": "set_gamma", "seq": 2, "agent": "x", "gamma": {"a": 0.0, "b": 1.0}})
    assert ok == {"seq": 2, "result": {}}
    bad = adapter.handle({"cmd": "set_gamma", "seq": 3, "agent": "x", "gamma": {"a": 0.0}})
    assert bad["seq"] == 3 and bad["error"]["clause"] == "GAM-1"
    assert adapter.agents["x"].gamma == {"a": 0.0, "b": 1.0}, "the refused value changed nothing"
    rpm = {**create, "seq": 4, "agent": "y", "learner": "RPM", "config": {}}
    adapter.handle(rpm)
    none = adapter.handle({"cmd": "set_gamma", "seq": 5, "agent": "y", "gamma": 0.5})
    assert none["error"]["clause"] == "PROTO-13", "a learner without gamma refuses set_gamma citing PROTO-13"


@pytest.mark.spec("KIND-1")
def test_kinds_null_reproduces_the_papers_learner_vectors():
    paper = {v["id"]: v for _, v in SUITE.vectors if v["family"] == "learner_improved_parp"}
    runs = [v for v in BEYOND if v["id"].startswith("beyond/paper-") and "set-gamma" not in v["id"]]
    assert len(runs) == 3
    for v in runs:
        twin = paper["learner_improved_parp/default-" + v["id"].removeprefix("beyond/paper-")]
        assert v["input"]["config"] == {**twin["input"]["config"], "kinds": None}
        assert v["input"]["trace"] == twin["input"]["trace"]
        assert v["expected"]["output"]["steps"] == twin["expected"]["output"]["steps"]
