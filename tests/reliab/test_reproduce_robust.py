"""``xol reproduce`` under a full disk, SIGTERM and a study's --report-only (REP-10a, REP-11b, STU-6a)."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
from pathlib import Path

import pytest

from xol.cli import error_line
from xol.sim.reproduce import store
from xol.sim.reproduce.cli import main
from xol.sim.reproduce.store import TMP_PREFIX, FolderLock, write_json_atomic
from xol.sim.reproduce.study import study

from ..reproduce.test_resume import job_files, start_and_wait


def _full_disk(monkeypatch, where: str = "") -> None:
    """Every fsync of the store of a file whose path holds ``where`` fails as on a full disk: ENOSPC, no name."""
    real = os.fsync

    def fsync(fd):
        if where in os.readlink(f"/proc/self/fd/{fd}"):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(fd)

    monkeypatch.setattr(store.os, "fsync", fsync)


@pytest.mark.skipif(not Path("/proc/self/fd").is_dir(), reason="reads /proc/self/fd")
@pytest.mark.spec("REP-10a")
def test_a_full_disk_names_the_file_and_leaves_no_temporary(tmp_path, monkeypatch):
    _full_disk(monkeypatch)
    target = tmp_path / "jobs" / "random-s0003.json"
    with pytest.raises(OSError) as caught:
        write_json_atomic(target, {"x": 1})
    assert caught.value.errno == errno.ENOSPC and caught.value.filename == str(target)
    line = error_line("xol reproduce", caught.value)  # a long path is shown shortened in the middle
    assert line.startswith("xol reproduce: [CLI-1] cannot use '")
    assert line.endswith("/jobs/random-s0003.json': No space left on device"), line
    assert list(tmp_path.rglob("*")) == [tmp_path / "jobs"]  # no temporary file, no result


@pytest.mark.skipif(not Path("/proc/self/fd").is_dir(), reason="reads /proc/self/fd")
@pytest.mark.spec("REP-10a")
def test_a_full_disk_during_a_run_is_one_line_naming_the_job_file(tmp_path, monkeypatch, capsys):
    _full_disk(monkeypatch, where="/jobs/.tmp-")  # the disk fills up at the first job file
    out = tmp_path / "r"
    argv = ["--preset", "test", "--trials", "3", "--block", "3", "--decision-period", "40", "--seeds", "1"]
    argv += ["--methods", "random", "--serial", "--no-progress", "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "No space left on device" in err[0], err
    assert err[0].endswith("/jobs/random-s0000.json': No space left on device"), err
    assert not list(out.rglob(TMP_PREFIX + "*")) and (out / "experiment.json").exists()


@pytest.mark.slow
@pytest.mark.spec("REP-11b", "REP-11")
def test_sigterm_stops_the_run_as_ctrl_c_and_says_finished_jobs_are_kept(tmp_path):
    out = tmp_path / "terminated"
    # 120 jobs: the run cannot end between the check and the signal, however fast a job is
    proc = start_and_wait(out, 1, "--seeds", "60", stderr=subprocess.PIPE, text=True)
    proc.send_signal(signal.SIGTERM)  # the main process only
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert f"interrupted: finished jobs are kept in {out}/jobs" in err and "--resume" in err
    assert "Traceback" not in err
    assert 1 <= len(job_files(out)) < 120
    assert not list(out.rglob(TMP_PREFIX + "*"))
    FolderLock(out).acquire().release()  # the lock went with the run


@pytest.fixture
def study_folder(tmp_path) -> Path:
    """A folder claimed by the ``tiny`` study, with two job files that are not valid results."""
    out = tmp_path / "study"
    write_json_atomic(out / "study.json", study("tiny").as_dict())
    (out / "default" / "jobs").mkdir(parents=True)
    (out / "default" / "jobs" / "paps-s0000.json").write_text('{"format": "xol.rep')  # torn
    (out / "opponent-fast" / "jobs").mkdir(parents=True)
    (out / "opponent-fast" / "jobs" / "random-s0001.json").write_text("[]")
    return out


@pytest.mark.spec("STU-6a", "REP-18")
def test_a_studys_report_only_is_refused_while_a_run_holds_the_folder(study_folder, capsys):
    with FolderLock(study_folder):
        assert main(["--study", "tiny", "--report-only", "--out", str(study_folder)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "[REP-18]" in err[0] and f"pid {os.getpid()}" in err[0], err
    assert not (study_folder / "study.md").exists()


@pytest.mark.spec("STU-6a", "REP-11a")
def test_a_studys_report_only_names_the_job_files_that_do_not_count(study_folder, capsys):
    assert main(["--study", "tiny", "--report-only", "--out", str(study_folder)]) == 0
    err = capsys.readouterr().err
    assert "2 job file(s) are not valid results and do not count" in err
    assert "default/paps-s0000 (unreadable (JSONDecodeError))" in err
    assert "opponent-fast/random-s0001 (not a job file of this format)" in err
    assert (study_folder / "study.md").exists()
