"""A run killed with SIGKILL resumes with --resume: no finished job lost, no partial file, same results (REP-11)."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from xol.sim.reproduce import Experiment, run_experiment
from xol.sim.reproduce.store import TMP_PREFIX

from .conftest import TINY_JOB, strip_timing

ARGS = [
    "--preset",
    "test",
    "--trials",
    "6",
    "--block",
    "3",
    "--decision-period",
    "40",
    "--mark",
    "s2.1",  # TINY_JOB's learners: no option (REP-20)
    "--seeds",
    "3",
    "--methods",
    "improved_parp",
    "random",
    "--gammas",
    "0.8",
    "--no-progress",
]
SWEEP = Experiment("test", ("improved_parp", "random"), (0.8,), (0, 1, 2), TINY_JOB)


def cli(out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "xol.cli", "reproduce", *ARGS, "--out", str(out), *extra]


def start_and_wait(out: Path, n_jobs: int, *extra: str, **popen) -> subprocess.Popen:
    """Start the CLI on one worker and return once ``n_jobs`` results are written (the run still going)."""
    proc = subprocess.Popen(cli(out, "--workers", "1", *extra), stdout=subprocess.DEVNULL, **popen)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if len(list((out / "jobs").glob("*.json"))) >= n_jobs:
            break
        time.sleep(0.05)
    assert proc.poll() is None, "the run finished before it could be stopped"
    return proc


def job_files(out: Path) -> dict[str, dict]:
    return {p.name: strip_timing(json.loads(p.read_text())) for p in sorted((out / "jobs").glob("*.json"))}


@pytest.mark.slow
@pytest.mark.spec("REP-11", "REP-10")
def test_kill_9_then_resume_matches_an_uninterrupted_run(tmp_path):
    killed = tmp_path / "killed"
    proc = start_and_wait(killed, 2, stderr=subprocess.DEVNULL, start_new_session=True)
    os.killpg(proc.pid, signal.SIGKILL)  # the CLI and its pool workers, mid-run
    proc.wait()
    before = job_files(killed)
    assert 2 <= len(before) < 6
    # A torn temporary file, as a kill during a write would leave it.
    (killed / "jobs" / f"{TMP_PREFIX}random-s0002.json.abc").write_text('{"format": "xol.rep')

    subprocess.run(
        [
            sys.executable,
            "-m",
            "xol.cli",
            "reproduce",
            "--resume",
            "--out",
            str(killed),
            "--no-progress",
            "--workers",
            "2",
        ],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    after = job_files(killed)
    assert all(after[name] == result for name, result in before.items())  # nothing finished was lost
    assert not list(killed.rglob(TMP_PREFIX + "*"))  # no partial file left

    clean = tmp_path / "clean"
    run_experiment(SWEEP, clean, executor="serial", progress=False)
    assert after == job_files(clean)
    for name in ("summary.csv", "blocks.csv"):
        assert (killed / name).read_text() == (clean / name).read_text()


@pytest.mark.spec("REP-11")
def test_a_rerun_skips_finished_jobs(tmp_path):
    exp = Experiment("t", ("random",), (), (0,), TINY_JOB)
    first = run_experiment(exp, tmp_path, executor="serial", progress=False, outputs=False)
    mtime = (tmp_path / "jobs" / "random-s0000.json").stat().st_mtime_ns
    second = run_experiment(exp.replace(seeds=(0, 1)), tmp_path, executor="serial", progress=False, outputs=False)
    assert (first["ran"], second["ran"], second["skipped"]) == (1, 1, 1)
    assert (tmp_path / "jobs" / "random-s0000.json").stat().st_mtime_ns == mtime


@pytest.mark.slow
@pytest.mark.spec("REP-13", "REP-11")
def test_ctrl_c_stops_cleanly_and_keeps_finished_jobs(tmp_path):
    out = tmp_path / "interrupted"
    # 120 jobs (the last --seeds wins): the run cannot end between the check and the signal, however fast a job is.
    # SIGINT back to its default in the child: a test run started in the background inherits it ignored.
    proc = start_and_wait(
        out,
        1,
        "--seeds",
        "60",
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    proc.send_signal(signal.SIGINT)  # the parent only; the workers ignore SIGINT
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert "--resume" in err
    kept = job_files(out)
    assert 1 <= len(kept) < 120
    assert not list(out.rglob(TMP_PREFIX + "*"))
