"""The report shows each arm's late success seed by seed (REP-17a), computed from the job files."""

import shutil
from pathlib import Path

import pytest

from xol.sim.reproduce.cli import main as reproduce_main
from xol.sim.reproduce.store import stored_results

EXAMPLE = Path(__file__).resolve().parents[2] / "sim" / "reproduce" / "example"


@pytest.mark.spec("REP-17a")
def test_the_seed_table_and_figure_come_from_the_job_files(tmp_path):
    out = tmp_path / "run"
    shutil.copytree(EXAMPLE, out, ignore=shutil.ignore_patterns("full"))
    assert reproduce_main(["--resume", "--report-only", "--out", str(out), "--no-progress"]) in (0, None)
    assert (out / "figures" / "late_success_by_seed.png").stat().st_size > 10_000
    # Recount from the job files: 4 blocks, so late is the last block's success share, in %.
    late = {}
    for name, result in stored_results(out).items():  # loose or packed (REP-10b)
        if name.startswith("improved_parp-g0.8-"):
            last = result["blocks"][-1]
            late[name] = 100 * last["success"] / last["trials"]
    assert len(late) == 4
    learned = sum(v >= 90 for v in late.values())
    stuck = sum(v <= 10 for v in late.values())
    section = (out / "report.md").read_text().split("## Late success per seed")[1].split("## ")[0]
    row = next(line for line in section.splitlines() if line.startswith("| Improved PARP γ=0.8 | 4 |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[4:7] == [str(learned), str(stuck), str(4 - learned - stuck)]
