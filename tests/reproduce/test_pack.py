"""Packed job files (REP-10b): one gzip file per finished sweep, read with the loose files by every reader."""

import gzip
import json

import pytest

from xol.sim.reproduce import cli, job_path, write_json_atomic
from xol.sim.reproduce.store import (
    PACK,
    finished_jobs,
    invalid_jobs,
    is_finished,
    pack_bytes,
    pack_folder,
    stored_results,
)

from .conftest import TINY
from .test_store import fake_result


def _write_all(folder, exp):
    for job in exp.jobs():
        write_json_atomic(job_path(folder, job), fake_result(job))


@pytest.mark.spec("REP-10b", "REP-11")
def test_a_packed_folder_reads_as_the_loose_one_and_the_loose_files_go(tmp_path):
    _write_all(tmp_path, TINY)
    loose = finished_jobs(tmp_path, TINY)
    assert len(loose) == len(TINY.jobs())
    assert pack_folder(tmp_path) == (len(TINY.jobs()), len(TINY.jobs()))
    assert not (tmp_path / "jobs").exists() and (tmp_path / PACK).exists()
    assert finished_jobs(tmp_path, TINY) == loose
    assert all(is_finished(tmp_path, job) for job in TINY.jobs())
    assert invalid_jobs(tmp_path, TINY) == {}
    # one JSON line per job, sorted by name
    lines = gzip.decompress((tmp_path / PACK).read_bytes()).decode().splitlines()
    assert [json.loads(x)["name"] for x in lines] == sorted(j.name for j in TINY.jobs())
    assert pack_folder(tmp_path) == (len(TINY.jobs()), 0)  # nothing loose: nothing written


@pytest.mark.spec("REP-10b")
def test_the_same_results_pack_to_the_same_bytes(tmp_path):
    results = {"b": {"x": 1}, "a": {"y": [1, 2]}}
    assert pack_bytes(results) == pack_bytes(dict(reversed(results.items())))
    assert pack_bytes(results) != pack_bytes({**results, "c": {}})


@pytest.mark.spec("REP-10b", "REP-11")
def test_a_loose_file_stands_before_its_packed_copy_and_a_resumed_run_merges(tmp_path):
    jobs = TINY.jobs()
    write_json_atomic(job_path(tmp_path, jobs[0]), fake_result(jobs[0]))
    pack_folder(tmp_path)
    # a later run writes the second job loose, and a damaged loose copy of the first
    write_json_atomic(job_path(tmp_path, jobs[1]), fake_result(jobs[1]))
    assert set(finished_jobs(tmp_path, TINY)) == {jobs[0], jobs[1]}
    job_path(tmp_path, jobs[0]).write_text("{not json")
    assert jobs[0] not in finished_jobs(tmp_path, TINY)
    assert invalid_jobs(tmp_path, TINY)[jobs[0]].startswith("unreadable")
    # packing keeps the damaged file where it is and merges the good one
    assert pack_folder(tmp_path) == (2, 1)
    assert job_path(tmp_path, jobs[0]).exists()
    assert set(stored_results(tmp_path)) == {jobs[0].name, jobs[1].name}


@pytest.mark.spec("REP-10b", "REP-11")
def test_a_damaged_pack_is_named_and_counts_nothing(tmp_path):
    _write_all(tmp_path, TINY)
    pack_folder(tmp_path)
    data = bytearray((tmp_path / PACK).read_bytes())
    data[len(data) // 2] ^= 0xFF
    (tmp_path / PACK).write_bytes(bytes(data))
    bad = invalid_jobs(tmp_path, TINY)
    assert bad and all(isinstance(v, str) for v in bad.values())
    assert len(finished_jobs(tmp_path, TINY)) < len(TINY.jobs())


@pytest.mark.spec("REP-10b")
def test_a_borrowed_jobs_folder_is_never_packed_from_its_link(tmp_path):
    real = tmp_path / "real"
    _write_all(real, TINY)
    (tmp_path / "link").mkdir()
    (tmp_path / "link" / "jobs").symlink_to(real / "jobs")
    assert pack_folder(tmp_path / "link") == (0, 0)
    assert len(list((real / "jobs").glob("*.json"))) == len(TINY.jobs())


@pytest.mark.spec("REP-10b")
def test_the_pack_flag_packs_and_reports(tmp_path, capsys):
    out = tmp_path / "run"
    assert cli.main(["--preset", "test", "--seeds", "1", "--out", str(out), "--no-progress", "--serial"]) == 0
    n = len(list((out / "jobs").glob("*.json")))
    report = (out / "report.md").read_text()
    assert cli.main(["--pack", "--out", str(out), "--no-progress"]) == 0
    assert f"{n} results in jobs.jsonl.gz ({n} job files packed)" in capsys.readouterr().err
    assert (out / PACK).exists() and not (out / "jobs").exists()
    assert (out / "report.md").read_text() == report  # the outputs, regenerated from the pack, are the same
    # a resumed run finds every job finished in the pack, and runs none
    assert cli.main(["--resume", "--out", str(out), "--no-progress", "--serial"]) == 0
    assert json.loads((out / "run.json").read_text())["ran"] == 0
