"""A learner default changed after results were published: what stays, what reruns, what is kept (REP-3b)."""

import json

import pytest

from xol.sim.reproduce import Experiment, Job, job_path, write_json_atomic
from xol.sim.reproduce.experiment import LEGACY_DEFAULTS
from xol.sim.reproduce.store import PACK, claim_folder, pack_folder, set_aside_stale, stored_results

from .conftest import TINY_JOB
from .test_store import fake_result

#: The digest TINY_JOB had before PARP's level default changed.
(OLD,) = TINY_JOB.legacy_digests()


def _legacy_folder(out, exp):
    """``out`` as the code before the change left it: its record and every job's file under the old digest."""
    out.mkdir(parents=True, exist_ok=True)
    write_json_atomic(out / "experiment.json", {**exp.as_dict(), "digest": OLD})
    for job in exp.jobs():
        write_json_atomic(job_path(out, job), {**fake_result(job), "digest": OLD})


@pytest.mark.spec("REP-3b", "REP-19")
def test_a_run_over_a_folder_made_before_the_change_keeps_paps_and_reruns_parp(tmp_path):
    # The folder records the old digest: accepted (a legacy digest of the asked configuration).  PAPS's fake
    # result is kept as it is (not rerun: its bytes stay); PARP's moves to replaced/<time>/jobs/ and reruns.
    from xol.sim.reproduce.run import run_experiment

    exp = Experiment("legacy", ("paps", "parp"), (), (0,), TINY_JOB)
    out = tmp_path / "sweep"
    _legacy_folder(out, exp)
    paps, parp = exp.jobs()
    before = job_path(out, paps).read_bytes()
    run_experiment(exp, out, executor="serial", progress=False, outputs=False)
    assert job_path(out, paps).read_bytes() == before
    assert json.loads(job_path(out, parp).read_text())["digest"] == TINY_JOB.digest()
    (kept,) = (tmp_path / "sweep" / "replaced").glob("*/jobs/*.json")
    assert kept.name == job_path(out, parp).name and json.loads(kept.read_text())["digest"] == OLD
    assert json.loads((out / "experiment.json").read_text())["digest"] == TINY_JOB.digest()


@pytest.mark.spec("REP-3b", "REP-19")
def test_a_folder_made_before_the_change_is_claimed_by_a_run_that_pins_the_old_value(tmp_path):
    # The parp-level study's baseline now states level="point"; its folder, recorded without it under the old
    # digest, is the same configuration.  A run asking for another level is another sweep, refused.
    exp = Experiment("legacy", ("parp",), (), (0,), TINY_JOB)
    _legacy_folder(tmp_path, exp)
    pinned = exp.replace(job=TINY_JOB.replace(learner=(("parp", "level", "point"),)))
    assert claim_folder(tmp_path, pinned) is None
    other = exp.replace(job=TINY_JOB.replace(learner=(("parp", "confidence", 0.9),)))
    with pytest.raises(Exception, match=r"\[REP-19\].*another sweep"):
        claim_folder(tmp_path, other)


@pytest.mark.spec("REP-3b", "STU-6")
def test_a_study_recorded_under_the_old_baseline_digest_is_claimed(tmp_path):
    from xol.sim.reproduce.study import study
    from xol.sim.reproduce.study_run import claim_study

    st = study("tiny")
    record = st.as_dict()
    (old,) = st.base.job.legacy_digests()
    record["base"] = {**record["base"], "digest": old}
    (tmp_path / "study.json").write_text(json.dumps(record))
    claim_study(tmp_path, st)  # accepted
    record["base"]["digest"] = "0" * 16
    (tmp_path / "study.json").write_text(json.dumps(record))
    with pytest.raises(Exception, match=r"\[STU-6\]"):
        claim_study(tmp_path, st)


@pytest.mark.spec("REP-3b", "REP-10b")
def test_through_a_symlinked_jobs_folder_the_old_file_is_kept_where_it_lives(tmp_path):
    exp = Experiment("legacy", ("parp",), (), (0,), TINY_JOB)
    real = tmp_path / "real"
    _legacy_folder(real, exp)
    row = tmp_path / "row"
    row.mkdir()
    (row / "jobs").symlink_to(real / "jobs")
    dest = set_aside_stale(row, exp)
    assert dest is not None and dest.parent == real / "replaced"
    assert [p.name for p in (dest / "jobs").iterdir()] == [job_path(real, exp.jobs()[0]).name]
    assert not any((real / "jobs").iterdir())


@pytest.mark.spec("REP-3b", "REP-10b")
def test_packing_never_replaces_a_borrowed_pack(tmp_path):
    exp = Experiment("legacy", ("parp",), (), (0,), TINY_JOB)
    real = tmp_path / "real"
    _legacy_folder(real, exp)
    pack_folder(real)
    row = tmp_path / "row"
    row.mkdir()
    (row / PACK).symlink_to(real / PACK)
    job = exp.jobs()[0]
    write_json_atomic(job_path(row, job), fake_result(job))
    pack_folder(row)
    assert (row / PACK).is_symlink() and job_path(row, job).exists()
    assert stored_results(real)[job.name]["digest"] == OLD


@pytest.mark.spec("REP-3b")
def test_packing_keeps_a_packed_result_replaced_by_a_loose_non_result(tmp_path):
    job = Job("parp", None, 0, TINY_JOB)
    write_json_atomic(job_path(tmp_path, job), fake_result(job))
    pack_folder(tmp_path)
    job_path(tmp_path, job).parent.mkdir(exist_ok=True)  # packing removed the emptied jobs/
    job_path(tmp_path, job).write_text("[]")
    pack_folder(tmp_path)
    (kept,) = (tmp_path / "replaced").glob(f"*/{PACK}")
    assert kept.exists()


@pytest.mark.spec("REP-3b")
def test_each_changed_field_has_one_entry():
    pairs = [(m, k) for m, k, _ in LEGACY_DEFAULTS]
    assert len(pairs) == len(set(pairs))


@pytest.mark.spec("REP-3")
def test_an_option_given_as_1_and_as_1_0_gets_its_own_digest_whatever_came_first():
    a = TINY_JOB.replace(learner=(("q_learning", "discount", 1),))
    b = TINY_JOB.replace(learner=(("q_learning", "discount", 1.0),))
    first = (a.digest(), b.digest())
    assert first[0] != first[1]  # the payload writes the value as given (repr), so the two differ
    from xol.sim.reproduce.experiment import _digest

    _digest.cache_clear()
    assert (b.digest(), a.digest()) == (first[1], first[0])


@pytest.mark.spec("REP-3b")
def test_the_docs_say_which_methods_rerun_for_a_legacy_run_and_nothing_for_a_current_one():
    from tests.docs.ext import load_ext

    mod = load_ext("xol_results")
    exp = Experiment("legacy", ("paps", "parp"), (), (0,), TINY_JOB)
    (line,) = mod.stale_lines({**exp.as_dict(), "digest": OLD})
    assert "REP-3b" in line and "those of\nparp" not in line and "parp run again" in line
    assert mod.stale_lines(exp.as_dict()) == []
    no_parp = Experiment("legacy", ("paps",), (), (0,), TINY_JOB)
    assert mod.stale_lines({**no_parp.as_dict(), "digest": OLD}) == []
