"""A tiny sweep end to end (REP-6, REP-8, REP-15, REP-17).

Summary CSV, figures with captions, report with departures and verdicts.
"""

import csv

import pytest

from xol.sim.reproduce import departures, preset, run_experiment
from xol.sim.reproduce.analysis import CLAIMS
from xol.sim.reproduce.figures import caption

from .conftest import TINY


@pytest.fixture(scope="module")
def outdir(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    run_experiment(TINY, out, executor="serial", progress=False)
    return out


@pytest.mark.spec("REP-6")
def test_summary_csv_has_every_arm_and_block(outdir):
    rows = list(csv.DictReader((outdir / "summary.csv").open()))
    assert {(r["method"], r["gamma"]) for r in rows} == {("improved_parp", "0.8"), ("random", "")}
    assert {int(r["block"]) for r in rows} == {1, 2}
    for r in rows:
        assert r["n_seeds"] == "2"
        total = sum(float(r[f"{k}_mean"]) for k in ("success", "timeout", "miss", "short_pass"))
        assert total == pytest.approx(100.0)


@pytest.mark.spec("REP-8", "REP-17")
def test_departures_are_in_the_report_header_and_the_captions(outdir):
    report = (outdir / "report.md").read_text()
    header = report.split("## The paper's claims")[0]
    deps = departures(TINY)
    assert any("decision every 40 physics steps" in d for d in deps)
    for d in deps:
        assert d in header
    cap = caption_of(outdir)
    for d in deps:
        assert d in cap
    assert "standard error" in cap
    figures = sorted(p.name for p in (outdir / "figures").glob("*.png"))
    assert "fig7_improved_parp_success.png" in figures and "fig9_improved_parp_miss.png" in figures


def caption_of(outdir):
    from xol.sim.reproduce import collect
    from xol.sim.reproduce.store import finished_jobs

    return caption(collect(TINY, finished_jobs(outdir, TINY)))


@pytest.mark.spec("REP-15")
def test_report_states_every_claim_with_a_verdict(outdir):
    report = (outdir / "report.md").read_text()
    for cid, (text, _, criterion) in CLAIMS.items():
        assert f"{cid}. {text}" in report
        assert criterion in report
    assert "## PARP and memory" in report and "decisions/s per core" in report


@pytest.mark.spec("REP-8")
def test_full_is_the_papers_setting():
    full = preset("full")
    assert full.gammas == (0.5, 0.6, 0.7, 0.8, 0.9, 1.0) and len(full.seeds) == 100
    assert full.job.soccer == () and full.job.block == 100
    assert departures(full) == [departures(full)[0]]  # only the trial count, an interpretation
    quick = departures(preset("quick"))
    assert any("decision every 10 physics steps (30 ms)" in d for d in quick)
