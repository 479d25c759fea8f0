"""Stuck seeds diagnosed (REP-17b): the rerun is the job, the watching changes nothing, the shares add up."""

import pytest

from xol.errors import SpecError
from xol.sim.reproduce.diagnose import CAUSES, diagnose_job
from xol.sim.reproduce.experiment import Job, JobConfig
from xol.sim.reproduce.jobs import run_job


@pytest.mark.spec("REP-17b")
def test_watching_a_job_changes_none_of_its_outcomes_and_the_shares_add_up():
    job = Job("improved_parp", 0.8, 1, JobConfig(trials=20, block=10, soccer=(("decision_period", 25),)))
    result = run_job(job)
    d = diagnose_job(job, result)  # refused if the watched rerun's blocks differ from the plain run's
    assert d["outcomes"] == {k: v for k, v in result["blocks"][-1].items() if k in d["outcomes"]}
    for v in d["learners"].values():
        if v["decisions_in_failed_trials"]:
            assert abs(sum(v["branches"].values()) - 1) < 1e-3
            assert v["cause"] in CAUSES.values()
            assert set(v["branches"]) <= set(CAUSES)


@pytest.mark.spec("REP-17b")
def test_a_job_file_the_rerun_does_not_reproduce_is_refused():
    job = Job("paps", None, 0, JobConfig(trials=10, block=10, soccer=(("decision_period", 25),)))
    forged = run_job(job)
    forged["blocks"][0] = {**forged["blocks"][0], "success": forged["blocks"][0]["success"] + 1}
    with pytest.raises(SpecError) as info:
        diagnose_job(job, forged)
    assert info.value.clause == "REP-17b"
