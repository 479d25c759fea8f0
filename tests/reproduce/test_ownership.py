"""A results folder is owned by one run and one job configuration; job files are checked (REP-11a, REP-18, REP-19).

Two real processes are started into one folder; the main process alone is
killed and its workers must end; errors from a worker arrive as one line.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from xol import SpecError
from xol.sim.reproduce import Experiment, Job, JobConfig, run_experiment
from xol.sim.reproduce.executors import run_pool, run_serial
from xol.sim.reproduce.store import (
    FolderInUse,
    FolderLock,
    check_result,
    claim_folder,
    invalid_jobs,
    job_path,
    write_json_atomic,
)

from .conftest import TINY_JOB

BASE = [
    "--preset",
    "test",
    "--block",
    "3",
    "--decision-period",
    "40",
    "--methods",
    "improved_parp",
    "random",
    "--gammas",
    "0.8",
    "--no-progress",
]


def cli(out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "xol.cli", "reproduce", *BASE, "--out", str(out), *extra]


def xol(out: Path, *extra: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(cli(out, *extra), capture_output=True, text=True, timeout=300, **kw)


def one_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    return lines[0]


def wait_for(pred, timeout=120.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if pred():
            return True
        time.sleep(0.05)
    return False


@pytest.mark.slow
@pytest.mark.spec("REP-18", "REP-19")
def test_two_concurrent_runs_into_one_folder(tmp_path):
    out = tmp_path / "shared"
    first = subprocess.Popen(
        cli(out, "--trials", "12", "--seeds", "2", "--workers", "1"),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert wait_for(lambda: (out / "experiment.json").exists())
    # Same configuration, and another one: both refused while the first is alive.
    same = xol(out, "--trials", "12", "--seeds", "2")
    other = xol(out, "--trials", "6", "--seeds", "2")
    assert first.poll() is None, "the first run ended too soon for the test"
    for second in (same, other):
        assert second.returncode == 2
        assert "REP-18" in one_line(second.stderr) and f"pid {first.pid}" in second.stderr
    _, err = first.communicate(timeout=300)
    assert first.returncode == 0, err
    recorded = json.loads((out / "experiment.json").read_text())
    assert recorded["job"]["trials"] == 12
    names = sorted(p.name for p in (out / "jobs").glob("*.json"))
    assert len(names) == 4  # only the first run's jobs, each once
    assert all(json.loads((out / "jobs" / n).read_text())["config"]["trials"] == 12 for n in names)


@pytest.mark.spec("REP-18")
def test_a_dead_holder_never_blocks_the_folder(tmp_path):
    holder = subprocess.Popen(
        [
            sys.executable,
            "-c",
            (
                "import sys, time; from xol.sim.reproduce.store import FolderLock; "
                f"FolderLock({str(tmp_path)!r}).acquire(); print('held', flush=True); time.sleep(600)"
            ),
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    assert holder.stdout.readline().strip() == "held"
    with pytest.raises(FolderInUse, match=f"pid {holder.pid}"):
        FolderLock(tmp_path).acquire()
    holder.kill()  # SIGKILL: no chance to clean up
    holder.wait()
    assert (tmp_path / ".lock").exists()  # the file stays, the lock does not
    with FolderLock(tmp_path):
        pass


@pytest.mark.spec("REP-19")
def test_another_configuration_is_refused_unless_new(tmp_path, capsys):

    exp = Experiment("t", ("random",), (), (0,), TINY_JOB)
    run_experiment(exp, tmp_path, executor="serial", progress=False)
    before = (tmp_path / "jobs" / "random-s0000.json").read_bytes()
    other = exp.replace(job=JobConfig(trials=9, block=3, soccer=(("decision_period", 40),)))
    with pytest.raises(SpecError, match="REP-19"):
        run_experiment(other, tmp_path, executor="serial", progress=False)
    assert (tmp_path / "jobs" / "random-s0000.json").read_bytes() == before  # untouched
    # More seeds of the same job configuration reuse the finished job.
    assert claim_folder(tmp_path, exp.replace(seeds=(0, 1))) is None
    # --new sets everything aside, deleting nothing.
    run = run_experiment(other, tmp_path, executor="serial", progress=False, new=True)
    assert run["ran"] == 1
    (aside,) = (tmp_path / "replaced").iterdir()
    assert (aside / "jobs" / "random-s0000.json").read_bytes() == before
    assert json.loads((tmp_path / "experiment.json").read_text())["job"]["trials"] == 9


@pytest.mark.spec("REP-19")
@pytest.mark.parametrize("mode", ["--resume", "--report-only"])
def test_resume_and_report_only_refuse_contradicting_flags(tmp_path, capsys, mode):
    from xol.sim.reproduce.cli import main

    exp = Experiment("test", ("random",), (), (0,), TINY_JOB)
    run_experiment(exp, tmp_path, executor="serial", progress=False)
    report = (tmp_path / "report.md").read_text()
    assert main([mode, "--out", str(tmp_path), "--trials", "60", "--seeds", "8", "--no-progress"]) == 2
    line = one_line(capsys.readouterr().err)
    assert "--trials 60 (recorded: 6)" in line and "--seeds 8 (recorded: 1)" in line
    assert (tmp_path / "report.md").read_text() == report
    # Flags that agree with the record are fine.
    assert main([mode, "--out", str(tmp_path), "--trials", "6", "--no-progress"]) == 0


def _made_by_other_defaults(out: Path) -> None:
    """Rewrite ``out`` as code with other learner defaults would have made it: every digest another."""
    for path in [out / "experiment.json", *(out / "jobs").glob("*.json")]:
        data = json.loads(path.read_text())
        data["digest"] = "0123456789abcdef"
        path.write_text(json.dumps(data))


def _files(out: Path) -> dict[str, bytes]:
    """The folder's files and job files by name, without the lock (it records its holder)."""
    return {
        p.name: p.read_bytes() for p in [*out.iterdir(), *(out / "jobs").iterdir()] if p.is_file() and p.name != ".lock"
    }


@pytest.mark.spec("REP-19")
@pytest.mark.parametrize("mode", [[], ["--resume"], ["--report-only"]])
def test_a_folder_of_another_digest_is_refused_and_left_as_it_is(tmp_path, capsys, mode):
    # Same job fields, other digest: what a change of a learner's defaults leaves behind.
    # Resuming would rerun every job over the old files; a report would count 0 of them.
    from xol.sim.reproduce.cli import main

    exp = Experiment("test", ("random",), (), (0,), TINY_JOB)
    run_experiment(exp, tmp_path, executor="serial", progress=False)
    _made_by_other_defaults(tmp_path)
    before = _files(tmp_path)
    flags = mode or ["--preset", "test", "--trials", "6", "--block", "3", "--decision-period", "40", "--mark", "s2.1"]
    flags = flags if mode else [*flags, "--methods", "random", "--seeds", "1"]
    if not mode:
        with pytest.raises(SpecError, match="REP-19") as err:
            run_experiment(exp, tmp_path, executor="serial", progress=False)
        assert "0123456789abcdef" in str(err.value) and exp.job.digest() in str(err.value)
    assert main([*flags, "--out", str(tmp_path), "--no-progress"]) == 2
    line = one_line(capsys.readouterr().err)
    assert "REP-19" in line and "0123456789abcdef" in line and "--new" in line
    after = _files(tmp_path)
    assert after == before
    if not mode:  # --new sets the old files aside and runs afresh
        assert run_experiment(exp, tmp_path, executor="serial", progress=False, new=True)["ran"] == 1
        (aside,) = (tmp_path / "replaced").iterdir()
        assert (aside / "jobs" / "random-s0000.json").read_bytes() == before["random-s0000.json"]


@pytest.mark.spec("REP-19", "CLI-1")
def test_resume_on_a_corrupt_experiment_json(tmp_path, capsys):
    from xol.sim.reproduce.cli import main

    (tmp_path / "experiment.json").write_text('{"name": "test", "meth')
    assert main(["--resume", "--out", str(tmp_path)]) == 2
    assert "corrupt" in one_line(capsys.readouterr().err)


def fake(job: Job, **block_changes) -> dict:
    from xol.sim.reproduce.experiment import JOB_FORMAT

    b = job.config.block
    block = {
        "trials": b,
        "success": 1,
        "intercept": 0,
        "timeout": b - 1,
        "short_pass": 0,
        "decisions": 10 * b,
        "steps": 100 * b,
        **block_changes,
    }
    n = job.config.blocks
    return {
        "format": JOB_FORMAT,
        "method": job.method,
        "gamma": job.gamma,
        "seed": job.seed,
        "digest": job.config.digest(),
        "status": "complete",
        "blocks": [block] * n,
        "decisions": block["decisions"] * n,
        "steps": block["steps"] * n,
    }


@pytest.mark.spec("REP-11a")
@pytest.mark.parametrize(
    "changes",
    [
        {"success": 50, "timeout": -3 - 44},  # the 500 % success, with a negative TimeOut
        {"success": 3, "timeout": 1},  # outcomes sum to 4 of 3 trials
        {"timeout": -1, "success": 4},  # a negative count even though the sum is right
        {"trials": 10},  # not the configured block
        {"decisions": 1},  # fewer decisions than trials
        {"success": True, "timeout": 2},  # a bool is not a count
        {"success": 0.5, "timeout": 2.5},  # nor a float
    ],
)
def test_invariant_breaking_job_files_never_count(tmp_path, changes):
    job = Job("random", None, 0, TINY_JOB)
    assert check_result(fake(job), job) is None
    bad = fake(job, **changes)
    assert check_result(bad, job) is not None
    write_json_atomic(job_path(tmp_path, job), bad)
    exp = Experiment("t", ("random",), (), (0,), TINY_JOB)
    assert job in invalid_jobs(tmp_path, exp)
    assert run_experiment(exp, tmp_path, executor="serial", progress=False)["ran"] == 1  # rerun, not trusted
    assert check_result(json.loads(job_path(tmp_path, job).read_text()), job) is None


@pytest.mark.spec("REP-11a")
def test_totals_must_match_the_blocks():
    job = Job("random", None, 0, TINY_JOB)
    bad = fake(job)
    bad["steps"] += 1
    assert "steps" in check_result(bad, job)


def broken_job() -> Job:
    """A job whose soccer override the simulator refuses only when the job runs (in the worker)."""
    cfg = JobConfig(trials=3, block=3)
    object.__setattr__(cfg, "soccer", (("decision_period", 0),))
    return Job("random", None, 0, cfg)


@pytest.mark.spec("REP-13b", "ERR-2")
def test_a_worker_error_is_the_same_line_from_serial_and_pool():
    with pytest.raises(SpecError) as serial:
        list(run_serial([broken_job()]))
    with pytest.raises(SpecError) as pooled:
        list(run_pool([broken_job()], workers=1))
    assert type(pooled.value) is type(serial.value)
    assert str(pooled.value) == str(serial.value) and "\n" not in str(serial.value)


@pytest.mark.ray
@pytest.mark.slow
@pytest.mark.xdist_group("ray")
@pytest.mark.spec("REP-13b", "ERR-2")
def test_a_worker_error_is_the_same_line_from_ray(ray_session):
    from xol.sim.reproduce.executors import run_ray

    with pytest.raises(SpecError) as serial:
        list(run_serial([broken_job()]))
    with pytest.raises(SpecError) as via_ray:
        list(run_ray([broken_job()], "local"))
    assert type(via_ray.value) is type(serial.value) and str(via_ray.value) == str(serial.value)


def children(pid: int) -> set[int]:
    kids = set()
    for task in Path(f"/proc/{pid}/task").iterdir():
        kids |= {int(x) for x in (task / "children").read_text().split()}
    return kids


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except FileNotFoundError:
        return False
    return state not in ("Z", "X")


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.spec("REP-13b")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_killing_only_the_main_process_ends_its_workers(tmp_path, sig):
    proc = subprocess.Popen(
        cli(tmp_path / "r", "--trials", "60", "--seeds", "2", "--workers", "2"),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        # Two workers and the resource tracker; wait until the workers are busy.
        assert wait_for(lambda: len(children(proc.pid)) >= 3, 600), children(proc.pid)
        kids = children(proc.pid)
        os.kill(proc.pid, sig)  # the main process alone, not its group
        proc.wait(timeout=30)
        assert wait_for(lambda: not any(alive(k) for k in kids), 20), [k for k in kids if alive(k)]
    finally:
        if proc.poll() is None:
            proc.kill()
