"""The presets' digests are pinned: a refactoring that changed one would orphan every job file of it (REP-3)."""

import pytest

from xol.sim.reproduce.experiment import PRESETS, JobConfig, learner_configs


@pytest.mark.spec("REP-3")
def test_the_presets_digests_do_not_move():
    assert {name: exp.job.digest() for name, exp in PRESETS.items()} == {
        "full": "7813529d102d9423", "quick": "ae05099b1ff59fe9", "test": "84df6acc8dbf06af"}


@pytest.mark.spec("REP-3")
def test_the_learners_part_of_the_digest_is_the_five_methods_defaults():
    configs = learner_configs()
    assert sorted(configs) == ["improved_parp", "paps", "parp", "q_learning", "random"]
    assert configs["improved_parp"]["gamma"] == "0.8" and configs["random"] == {}


@pytest.mark.spec("REP-2")
def test_job_config_replace_validates():
    cfg = JobConfig(trials=20, block=10)
    assert cfg.replace(camera=True) == JobConfig(trials=20, block=10, camera=True)
    with pytest.raises(Exception) as e:
        cfg.replace(trials=15)
    assert e.value.clause == "REP-2"
