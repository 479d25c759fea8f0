"""The two implementations behind the protocol, the reference and the JavaScript one, pass every vector (CONF-10)."""

from __future__ import annotations

import shutil

import pytest

from xol.conformance import report
from xol.conformance.protocol import SubprocessTransport
from xol.conformance.runner import js_example, run_demo, run_suite

from .helpers import SUITE, reference_process

NODE = shutil.which("node")


@pytest.mark.spec("CONF-10", "VEC-15", "PROTO-1")
def test_the_reference_process_passes_every_vector():
    run = run_suite(reference_process(), suite=SUITE)
    bad = [f"{r.vector_id} {r.path}: {r.message}" for r in run.results if r.status != "pass"]
    assert not bad
    assert len(run.results) == len(SUITE.vectors)
    assert report.exit_code(run, strict=True) == 0


@pytest.mark.spec("CONF-10", "VEC-8")
@pytest.mark.skipif(NODE is None, reason="node is not installed")
def test_the_javascript_implementation_passes_every_vector_strictly():
    run = run_suite(SubprocessTransport([NODE, str(js_example())]), suite=SUITE)
    assert run.implementation["language"] == "javascript"
    bad = [f"{r.vector_id} {r.path}: {r.status} {r.message}" for r in run.results if r.status != "pass"]
    assert not bad, bad[:5]
    assert len(run.results) == len(SUITE.vectors)
    assert report.exit_code(run, strict=True) == 0


@pytest.mark.spec("CONF-3", "CONF-10")
def test_run_demo_prints_the_tables(capsys):
    assert run_demo(SUITE) == 0
    out = capsys.readouterr().out
    assert "reference adapter" in out and "all " in out
    # The total counts the optional family too, which both implementations offer (CONF-17, CONF-18).
    totals = [line.split() for line in out.splitlines() if line.startswith("all ")]
    assert totals and all(cells[1] == cells[5] == str(len(SUITE.vectors)) for cells in totals), totals
    assert any(line.split()[:2] == ["beyond", str(len(SUITE.select(["beyond"]).vectors))] for line in out.splitlines())
    if NODE:
        assert "JavaScript example" in out and "PARTIAL" not in out and len(totals) == 2
