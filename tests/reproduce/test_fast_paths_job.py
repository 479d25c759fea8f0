"""A job gives the same file with the learners' fast paths and with their spec forms (REP-1, L-8).

The learners built inside :func:`xol.fast_paths.spec_paths` use ``act_spec``,
``policy_spec`` and ``_learn_spec`` throughout; the job's result, timing
aside, must be the same bytes.  The first block of a committed example job
is rerun too: the fast paths (and IPARP-8's int32 counts) must give the
committed outcomes.
"""

import json
from pathlib import Path

import pytest

from xol.fast_paths import spec_paths
from xol.sim.reproduce import JobConfig, run_job
from xol.sim.reproduce.experiment import Job
from xol.sim.reproduce.store import stored_results

from .conftest import TINY_JOB, strip_timing

EXAMPLE = Path(__file__).resolve().parents[2] / "sim" / "reproduce" / "example"


def _bytes(result: dict) -> str:
    return json.dumps(strip_timing(result), sort_keys=True)


@pytest.mark.spec("REP-1", "AG-3", "IPARP-4", "PAPS-3")
@pytest.mark.parametrize(
    "method, gamma",
    [
        ("improved_parp", 0.5),
        ("improved_parp", 1.0),
        ("paps", None),
        ("parp", None),
        ("q_learning", None),
        ("random", None),
    ],
)
def test_a_job_is_the_same_bytes_with_the_fast_and_the_spec_paths(method, gamma):
    job = Job(method, gamma, 1, JobConfig(trials=12, block=4, soccer=TINY_JOB.soccer))
    fast = run_job(job)
    with spec_paths():
        spec = run_job(job)
    assert _bytes(fast) == _bytes(spec)


@pytest.mark.spec("REP-1", "IPARP-8")
@pytest.mark.parametrize("name", ["improved_parp-g0.8-s0001.json", "paps-s0002.json"])
def test_the_first_block_of_a_committed_example_job_is_reproduced(name):
    committed = stored_results(EXAMPLE)[name.removesuffix(".json")]
    cfg = committed["config"]
    job = Job(
        committed["method"],
        committed["gamma"],
        committed["seed"],
        JobConfig(
            trials=cfg["block"],
            block=cfg["block"],
            soccer=tuple(cfg["soccer"].items()),
            learner=tuple(tuple(t) for t in cfg.get("learner", ())),  # the state mark (REP-20)
        ),
    )
    # The env's trial seeds are a prefix of the committed job's, so the first block is the same trials.
    assert run_job(job)["blocks"][0] == committed["blocks"][0]


@pytest.mark.spec("REP-1", "REP-3a", "REP-3b")
@pytest.mark.parametrize(
    "name", ["paps-s0000.json", "improved_parp-g1-s0000.json", "q_learning-s0001.json", "random-s0002.json"]
)
def test_a_whole_committed_example_job_is_rerun_to_the_same_bytes(name):
    # The refactorings (registry, agent split, one trial loop, fast simulator) change no result: the
    # committed job file is reproduced field for field, timing aside (issue 12's "behaviour must not change").
    # Its digest is the one before PARP's level default changed (REP-3b): still this job's, as the rerun shows.
    committed = stored_results(EXAMPLE)[name.removesuffix(".json")]
    job = Job(committed["method"], committed["gamma"], committed["seed"], JobConfig.from_dict(committed["config"]))
    rerun = run_job(job)
    assert rerun["digest"] == job.config.digest() != committed["digest"]
    assert job.config.accepts(committed["digest"], job.method)
    assert _bytes({**rerun, "digest": None}) == _bytes({**committed, "digest": None})
