"""Result files are written atomically and only valid ones count as finished (REP-3, REP-10, REP-11)."""

import json
import os

import pytest

from xol.sim.reproduce import Job, JobConfig, job_path, load_result, write_json_atomic
from xol.sim.reproduce.store import TMP_PREFIX, finished_jobs, remove_partial

from .conftest import TINY, TINY_JOB


def fake_result(job: Job, blocks=None) -> dict:
    from xol.sim.reproduce.experiment import JOB_FORMAT

    block = {
        "trials": job.config.block,
        "success": 1,
        "intercept": 0,
        "timeout": job.config.block - 1,
        "short_pass": 0,
        "decisions": 10,
        "steps": 100,
    }
    n = job.config.blocks if blocks is None else blocks
    return {
        "format": JOB_FORMAT,
        "method": job.method,
        "gamma": job.gamma,
        "seed": job.seed,
        "digest": job.config.digest(),
        "status": "complete",
        "blocks": [block] * n,
        "decisions": 10 * n,
        "steps": 100 * n,
    }


@pytest.mark.spec("REP-10")
def test_atomic_write_leaves_no_temporary_file(tmp_path):
    p = write_json_atomic(tmp_path / "a.json", {"x": 1})
    assert json.loads(p.read_text()) == {"x": 1}
    assert os.listdir(tmp_path) == ["a.json"]


@pytest.mark.spec("REP-10")
def test_a_write_that_fails_leaves_the_old_file_whole(tmp_path):
    p = write_json_atomic(tmp_path / "a.json", {"x": 1})
    with pytest.raises(TypeError):
        write_json_atomic(p, {"x": object()})  # not JSON: fails half-way through the dump
    assert json.loads(p.read_text()) == {"x": 1}
    assert os.listdir(tmp_path) == ["a.json"]


@pytest.mark.spec("REP-11")
@pytest.mark.parametrize("spoil", ["truncated", "other_digest", "other_seed", "missing_block", "bad_status"])
def test_only_valid_results_count_as_finished(tmp_path, spoil):
    job = Job("improved_parp", 0.8, 0, TINY_JOB)
    path = job_path(tmp_path, job)
    good = fake_result(job)
    write_json_atomic(path, good)
    assert load_result(path, job) is not None
    bad = dict(good)
    if spoil == "truncated":
        path.write_text(json.dumps(good)[:-7])
    else:
        if spoil == "other_digest":
            bad["digest"] = "0" * 16
        elif spoil == "other_seed":
            bad["seed"] = 1
        elif spoil == "missing_block":
            bad["blocks"] = bad["blocks"][:-1]
        elif spoil == "bad_status":
            bad["status"] = "running"
        write_json_atomic(path, bad)
    assert load_result(path, job) is None


@pytest.mark.spec("REP-3")
def test_digest_changes_with_every_setting():
    base = TINY_JOB.digest()
    others = [
        JobConfig(trials=9, block=3, soccer=TINY_JOB.soccer),
        JobConfig(trials=6, block=2, soccer=TINY_JOB.soccer),
        JobConfig(trials=6, block=3, soccer=(("decision_period", 41),)),
        JobConfig(trials=6, block=3, soccer=TINY_JOB.soccer + (("pass_speed", 2.0),)),
        JobConfig(trials=6, block=3, soccer=TINY_JOB.soccer, camera=True),
        JobConfig(trials=6, block=3, soccer=TINY_JOB.soccer, parp_memory_limit=10),
    ]
    digests = {base, *(c.digest() for c in others)}
    assert len(digests) == 1 + len(others)
    # Same resolved configuration, same digest: an override equal to the default changes nothing.
    assert JobConfig(trials=6, block=3, soccer=TINY_JOB.soccer + (("dt", 0.003),)).digest() == base


@pytest.mark.spec("REP-11")
def test_finished_jobs_and_partial_files(tmp_path):
    jobs = TINY.jobs()
    write_json_atomic(job_path(tmp_path, jobs[0]), fake_result(jobs[0]))
    (tmp_path / "jobs" / f"{TMP_PREFIX}{jobs[1].name}.json.x").write_text('{"half')
    assert list(finished_jobs(tmp_path, TINY)) == [jobs[0]]
    removed = remove_partial(tmp_path)
    assert len(removed) == 1 and not removed[0].exists()


@pytest.mark.spec("REP-3b")
def test_a_changed_default_keeps_the_other_methods_results_and_sets_parps_aside(tmp_path):
    # Results written under the digest before PARP's level changed: the PAPS one still counts (its learner is
    # configured as it was); the PARP one does not (it ran under the point estimate), so a run moves it into
    # replaced/<time>/jobs/ rather than writing over it, and the PAPS file stays where it is.
    from xol.sim.reproduce import Experiment
    from xol.sim.reproduce.store import STALE, check_result, set_aside_stale

    exp = Experiment("legacy", ("paps", "parp"), (), (0,), TINY_JOB)
    (old,) = TINY_JOB.legacy_digests()
    paps, parp = (Job(m, None, 0, TINY_JOB) for m in ("paps", "parp"))
    for job in (paps, parp):
        write_json_atomic(job_path(tmp_path, job), {**fake_result(job), "digest": old})
    assert check_result(json.loads(job_path(tmp_path, paps).read_text()), paps) is None
    assert check_result(json.loads(job_path(tmp_path, parp).read_text()), parp) == STALE
    assert set(finished_jobs(tmp_path, exp)) == {paps}
    dest = set_aside_stale(tmp_path, exp)
    assert dest is not None and dest.parent.name == "replaced"
    assert [p.name for p in (dest / "jobs").iterdir()] == [job_path(tmp_path, parp).name]
    assert not job_path(tmp_path, parp).exists() and job_path(tmp_path, paps).exists()
    assert set_aside_stale(tmp_path, exp) is None  # nothing left to move


@pytest.mark.spec("REP-3b")
def test_packing_a_rerun_keeps_the_packed_result_it_replaces(tmp_path):
    import gzip

    from xol.sim.reproduce.store import PACK, pack_folder

    job = Job("parp", None, 0, TINY_JOB)
    (old,) = TINY_JOB.legacy_digests()
    write_json_atomic(job_path(tmp_path, job), {**fake_result(job), "digest": old})
    assert pack_folder(tmp_path) == (1, 1)
    write_json_atomic(job_path(tmp_path, job), fake_result(job))  # the rerun under today's default
    assert pack_folder(tmp_path) == (1, 1)
    (kept,) = (tmp_path / "replaced").glob(f"*/{PACK}")
    lines = [json.loads(x) for x in gzip.open(kept, "rt")]
    assert [(x["name"], x["result"]["digest"]) for x in lines] == [(job.name, old)]
    (now,) = [json.loads(x) for x in gzip.open(tmp_path / PACK, "rt")]
    assert now["result"]["digest"] == TINY_JOB.digest()
