"""Jobs: what a result holds, how it is seeded, PARP's memory limit (REP-1, REP-4, REP-5, REP-6, REP-9, REP-12)."""

import numpy as np
import pytest

from xol import ImprovedPARPConfig, QLearningConfig
from xol.sim.reproduce import Job, run_job, streams
from xol.sim.reproduce.jobs import OUTCOME_KINDS, learner_config

from .conftest import TINY_JOB, strip_timing


@pytest.fixture(scope="module")
def iparp_result():
    return run_job(Job("improved_parp", 0.8, 3, TINY_JOB))


@pytest.mark.spec("REP-6", "REP-5")
def test_result_counts_every_trial_by_block(iparp_result):
    res = iparp_result
    assert res["status"] == "complete"
    assert len(res["blocks"]) == TINY_JOB.blocks
    for block in res["blocks"]:
        assert block["trials"] == TINY_JOB.block
        assert sum(block[k] for k in OUTCOME_KINDS) == block["trials"]
        assert block["decisions"] >= block["trials"]  # at least one decision per trial
        assert block["steps"] >= block["decisions"]
    assert res["decisions"] == sum(b["decisions"] for b in res["blocks"])


@pytest.mark.spec("REP-1")
def test_a_job_run_twice_gives_the_same_result(iparp_result):
    again = run_job(Job("improved_parp", 0.8, 3, TINY_JOB))
    assert strip_timing(again) == strip_timing(iparp_result)


@pytest.mark.spec("REP-1", "REP-4")
def test_another_seed_gives_other_trials():
    a = run_job(Job("random", None, 0, TINY_JOB))
    b = run_job(Job("random", None, 1, TINY_JOB))
    assert a["blocks"] != b["blocks"]


@pytest.mark.spec("REP-4")
def test_env_stream_depends_on_the_seed_only_and_learners_differ():
    e1, a0, a1 = streams(Job("improved_parp", 0.8, 5, TINY_JOB))
    e2, b0, b1 = streams(Job("q_learning", None, 5, TINY_JOB))
    e3, c0, _ = streams(Job("improved_parp", 0.5, 5, TINY_JOB))
    words = lambda ss: ss.generate_state(4).tolist()  # noqa: E731
    assert words(e1) == words(e2) == words(e3)  # common random numbers across methods
    assert len({tuple(words(s)) for s in (a0, a1, b0, b1, c0)}) == 5  # every learner its own stream
    assert words(streams(Job("random", None, 6, TINY_JOB))[0]) != words(e1)


@pytest.mark.spec("REP-12")
def test_learners_use_their_defaults_and_only_gamma_is_set():
    assert learner_config("improved_parp", 0.6) == ImprovedPARPConfig(gamma=0.6)
    assert learner_config("q_learning", None) == QLearningConfig()


@pytest.mark.spec("REP-9")
def test_parp_stops_at_its_memory_limit_and_keeps_its_blocks():
    from xol.sim.reproduce import JobConfig, load_result

    cfg = JobConfig(trials=6, block=3, soccer=TINY_JOB.soccer, parp_memory_limit=1000)
    res = run_job(Job("parp", None, 0, cfg))
    assert res["status"] == "memory_exceeded"
    assert len(res["blocks"]) == 1
    assert res["memory"]["learner_0"]["bytes"] > 1000
    assert "transitions" in res["memory"]["learner_0"]["tables"]
    import json  # noqa: E401
    import pathlib
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        p = pathlib.Path(d) / "r.json"
        p.write_text(json.dumps(res))
        assert load_result(p, Job("parp", None, 0, cfg)) is not None  # a valid, finished result


@pytest.mark.spec("REP-9")
def test_every_job_records_each_learners_memory(iparp_result):
    mem = iparp_result["memory"]
    assert set(mem) == {"learner_0", "learner_1"}
    for m in mem.values():
        assert m["bytes"] > 0 and m["entries"] > 0 and m["rules"] == 9000 * 7
        assert set(m["tables"]) >= {"weights", "n", "n_penalty", "cls"}
    assert np.isfinite(iparp_result["timing"]["cpu_s"])
