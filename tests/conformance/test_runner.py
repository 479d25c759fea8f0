"""The runner: selection, reports, exit codes, timeouts, faults and bad input (CONF-*)."""

from __future__ import annotations

import json
import sys
import xml.etree.ElementTree as ET

import pytest

from xol.conformance import report
from xol.conformance.runner import MAX_CONSECUTIVE_FAULTS, main, run_suite
from xol.conformance.vectors import VECTOR_DIR, Suite, dump, validator

from .faulty import make
from .helpers import ROOT, SUITE, by_id, faulty_process, in_process

ADAPTER = f"{sys.executable} -m xol.conformance.adapter"


@pytest.mark.spec("CONF-1", "CONF-2", "CONF-3")
def test_impl_command_with_selected_families_and_both_reports(tmp_path, capsys):
    junit, js = tmp_path / "r.xml", tmp_path / "r.json"
    code = main(["--impl", ADAPTER, "--family", "prj,detours", "--junit", str(junit), "--json", str(js)])
    out = capsys.readouterr().out
    assert code == 0
    assert "prj " in out and "detours " in out and "classify" not in out
    doc = json.loads(js.read_text())
    assert not list(validator("urn:xol:conformance:report").iter_errors(doc))
    assert set(doc["families"]) == {"detours", "prj"} and doc["exit_code"] == 0
    assert doc["implementation"]["name"] == "xol-reference"
    suites = ET.parse(junit).getroot().findall("testsuite")
    assert [s.get("name") for s in suites] == ["detours", "prj"]
    assert all(s.get("failures") == "0" and s.get("errors") == "0" for s in suites)


@pytest.mark.spec("CONF-1")
def test_python_factory_in_process(capsys):
    assert main(["--python", "xol.conformance.adapter:factory", "--family", "selection"]) == 0
    assert "selection" in capsys.readouterr().out


@pytest.mark.spec("CONF-4", "CONF-8")
def test_a_wrong_answer_fails_with_its_json_path_and_exit_1():
    run = run_suite(in_process(make("wrong-answer", "prj/docstring-trap")), families=["prj"], suite=SUITE)
    r = by_id(run)["prj/docstring-trap"]
    assert (r.status, r.path, r.file) == ("fail", "$.result.rules", "prj/edge-cases.json")
    assert "missing" in r.message
    assert report.exit_code(run) == 1
    assert "FAIL prj/edge-cases.json prj/docstring-trap $.result.rules" in report.format_table(run)


@pytest.mark.spec("CONF-4", "VEC-7")
def test_an_optional_variant_answered_wrongly_fails_the_run():
    # the implementation answers the RPM-mode vector, so it offers the variant: a wrong result fails (VEC-7)
    run = run_suite(in_process(make("wrong-answer", "selection/rpm-mode")), families=["selection"], suite=SUITE)
    r = by_id(run)["selection/rpm-mode"]
    assert r.status == "fail" and not r.required and r.path != "$.error"
    assert report.exit_code(run) == 1
    code, why = report.verdict(run)
    assert "1 optional variant(s) answered wrongly, VEC-7" in why


@pytest.mark.spec("CONF-4", "VEC-7")
def test_an_optional_variant_refused_or_skipped_is_reported_but_does_not_fail_the_run():
    class NoRPM:
        """The reference, but it refuses every vector of RPM's mode with a plain error, as an implementation
        without the variant may (VEC-7)."""

        def __init__(self):
            from xol.conformance.adapter import ReferenceAdapter

            self.inner = ReferenceAdapter()

        def handle(self, m):
            if m.get("cmd") == "run" and m["vector"]["id"] == "selection/rpm-mode":
                return {"seq": m.get("seq", 0), "error": {"message": "no RPM mode here"}}
            return self.inner.handle(m)

    run = run_suite(in_process(NoRPM), families=["selection"], suite=SUITE)
    r = by_id(run)["selection/rpm-mode"]
    assert r.status == "fail" and not r.required and r.path == "$.error"
    assert report.exit_code(run) == 0 and report.exit_code(run, strict=True) == 1
    assert "FAIL (optional)" in report.format_table(run)


@pytest.mark.spec("CONF-4")
def test_skips_pass_unless_strict_and_nothing_passed_fails():
    class Skipper:
        def handle(self, m):
            if m["cmd"] == "start":
                return {"version": 2, "implementation": {"name": "s", "language": "none"}}
            return {"seq": m.get("seq", 0), "skipped": {"reason": "nothing here"}}

    run = run_suite(in_process(Skipper), families=["detours"], suite=SUITE)
    assert all(r.status == "skip" for r in run.results)
    assert report.exit_code(run) == 1  # nothing passed
    mixed = run_suite(in_process(make("none")), families=["detours"], suite=SUITE)
    mixed.results += run.results
    assert report.exit_code(mixed) == 0 and report.exit_code(mixed, strict=True) == 1


@pytest.mark.spec("CONF-5", "CONF-6")
def test_a_hang_times_out_is_killed_and_the_run_goes_on():
    # 8 s, not less: the timeout also bounds the restarted adapter's start, which a loaded machine slows
    run = run_suite(faulty_process("hang", "prj/empty"), families=["prj"], suite=SUITE, timeout=8.0)
    r = by_id(run)["prj/empty"]
    assert r.status == "error" and "timeout" in r.message
    others = [x for x in run.results if x.vector_id != "prj/empty"]
    assert others and all(x.status == "pass" for x in others)


@pytest.mark.spec("CONF-6")
@pytest.mark.parametrize("mode, word", [("crash", "crashed"), ("garbage", "garbage")])
def test_a_crash_or_garbage_fails_one_vector_and_the_run_goes_on(mode, word):
    run = run_suite(faulty_process(mode, "detours/nested-loops"), families=["detours"], suite=SUITE)
    r = by_id(run)["detours/nested-loops"]
    assert r.status == "error" and word in r.message
    assert sum(x.status == "pass" for x in run.results) == len(run.results) - 1


@pytest.mark.spec("CONF-6")
def test_an_exception_in_process_is_a_crash():
    run = run_suite(in_process(make("raise", "detours/single-rule")), families=["detours"], suite=SUITE)
    r = by_id(run)["detours/single-rule"]
    assert r.status == "error" and "RuntimeError" in r.message
    assert sum(x.status == "pass" for x in run.results) == len(run.results) - 1


@pytest.mark.spec("CONF-5", "CONF-6")
def test_an_implementation_that_always_hangs_is_given_up_and_the_run_ends():
    run = run_suite(in_process(make("hang")), families=["rational_rules"], suite=SUITE, timeout=0.2)
    statuses = [r.status for r in run.results]
    assert statuses == ["error"] * len(statuses)
    assert sum(r.message.startswith("the implementation hung (timeout)") for r in run.results) == MAX_CONSECUTIVE_FAULTS
    assert "not run" in run.results[-1].message


@pytest.mark.spec("CONF-7")
def test_a_malformed_reply_names_file_vector_and_json_path():
    run = run_suite(faulty_process("bad-reply", "prj/empty"), families=["prj"], suite=SUITE)
    r = by_id(run)["prj/empty"]
    assert (r.status, r.file, r.path) == ("error", "prj/edge-cases.json", "$.skipped.reason")
    assert sum(x.status == "pass" for x in run.results) == len(run.results) - 1


def _write(path, content):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(content if isinstance(content, str) else dump(content), encoding="utf-8")


@pytest.mark.spec("CONF-9", "VEC-2", "VEC-3", "VEC-14")
def test_malformed_vector_files_are_reported_and_the_rest_runs(tmp_path):
    good = json.loads((VECTOR_DIR / "detours" / "edge-cases.json").read_text())
    vectors = good["vectors"][:3]
    bad_vector = json.loads(json.dumps(vectors[1]))
    bad_vector["input"]["episode"][0] = ["x"]  # a 1-array rule
    bad_vector["expected"] = {"output": bad_vector["expected"]["output"]}
    _write(tmp_path / "detours" / "a.json", {**good, "vectors": [vectors[0], bad_vector, vectors[2]]})
    _write(tmp_path / "detours" / "b.json", {**good, "vectors": [vectors[0]]})  # repeated id
    _write(tmp_path / "prj" / "c.json", "{not json")
    _write(tmp_path / "prj" / "d.json", {**good, "family": "prj", "vectors": [vectors[2]]})  # wrong family
    _write(tmp_path / "prj" / "e.json", {**good, "format_version": "2.0"})
    _write(tmp_path / "prj" / "f.json", {**good, "format": "something-else"})
    run = run_suite(in_process(make("none")), vectors_dir=tmp_path)
    errors = {(r.file, r.vector_id, r.path) for r in run.results if r.status == "error"}
    assert ("detours/a.json", bad_vector["id"], "$.vectors[1].input.episode[0]") in errors
    assert ("detours/b.json", vectors[0]["id"], "$.vectors[0].id") in errors
    assert ("prj/c.json", None, "$") in errors
    assert ("prj/e.json", None, "$.format_version") in errors
    assert ("prj/f.json", None, "$.format") in errors
    assert any(f == "prj/d.json" and p.endswith(".family") for f, _, p in errors)
    passed = {r.vector_id for r in run.results if r.status == "pass"}
    assert passed == {vectors[0]["id"], vectors[2]["id"]}
    assert report.exit_code(run) == 1


def test_the_repository_root_is_importable_for_the_faulty_adapters():
    assert (ROOT / "tests" / "conformance" / "faulty.py").exists()


@pytest.mark.spec("CONF-6")
def test_an_implementation_that_closes_stdout_but_keeps_running_is_a_crash():
    from xol.conformance.protocol import SubprocessTransport

    script = (
        "import json, os, sys, time\n"
        "sys.stdin.readline()\n"
        "print(json.dumps({'version': 2, 'implementation': {'name': 'n', 'language': 'py'}}), flush=True)\n"
        "sys.stdin.readline(); os.close(1); time.sleep(600)\n"
    )
    one = Suite([fv for fv in SUITE.vectors if fv[1]["id"] == "rational_rules/single-rule"])
    run = run_suite(SubprocessTransport([sys.executable, "-c", script]), suite=one)
    assert [(r.vector_id, r.status) for r in run.results] == [("rational_rules/single-rule", "error")]
    assert "crashed" in run.results[0].message
