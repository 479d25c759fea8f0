"""The presets' digests are pinned: a refactoring that changed one would orphan every job file of it (REP-3)."""

import pytest

from xol.sim.reproduce.experiment import PRESETS, JobConfig, learner_configs


@pytest.mark.spec("REP-3")
def test_the_presets_digests_do_not_move():
    assert {name: exp.job.digest() for name, exp in PRESETS.items()} == {
        # re-pinned when PARP's level default became "wilson-lower" (L-3, REP-3b); the digests before it,
        # which REP-3b keeps valid for the other methods' jobs, are pinned in the next test.
        "full": "43b5b538e3b2cd0b",
        "full-s2.1": "51677470e490a916",
        "quick": "816dd50aba7b00c9",
        "test": "7411dac8a3ebff21",
    }


@pytest.mark.spec("REP-3b")
def test_the_digests_before_parps_level_changed_are_the_legacy_digests():
    # The values are the digests this test pinned before the change (git history of this file): a legacy
    # digest is the digest the code without the change gave, so that those runs' files stay readable.
    before = {
        "full": "95c36f6bd054b64c",
        "full-s2.1": "a24acd9ccb491e63",
        "quick": "b0f5bd04c6a58e5d",
        "test": "293f6169f49e7b11",
    }
    for name, exp in PRESETS.items():
        assert exp.job.legacy_digests() == (before[name],)
        # the other methods' jobs are the same under both defaults: their old results count ...
        for method in ("improved_parp", "paps", "q_learning", "random"):
            assert exp.job.accepts(before[name], method)
        # ... PARP's are not (its learner changed): they run again
        assert not exp.job.accepts(before[name], "parp")
        assert exp.job.accepts(exp.job.digest(), "parp")


@pytest.mark.spec("REP-3b")
def test_a_run_that_states_the_old_value_keeps_parps_old_results_too():
    # A run stating level="point" configures PARP as the old default did: the old digest (level left out,
    # neutral at "point") names it, for PARP's jobs as well.  Stating "wilson-lower" was stated before too:
    # no legacy digest differs from today's, and PARP's old "wilson-lower" results keep today's digest.
    base = PRESETS["full-s2.1"].job
    point = base.replace(learner=(("parp", "level", "point"),))
    assert point.digest() != base.legacy_digests()[0]
    assert point.legacy_digests("parp") == base.legacy_digests()
    assert point.accepts("a24acd9ccb491e63", "parp")
    wilson = base.replace(learner=(("parp", "level", "wilson-lower"),))
    assert wilson.digest() == base.digest()
    assert wilson.legacy_digests("parp") == (wilson.digest(),)


@pytest.mark.spec("REP-3b")
def test_the_legacy_table_records_only_fields_that_are_no_longer_at_their_old_default():
    import dataclasses

    from xol.registry import LEARNERS
    from xol.sim.reproduce.experiment import LEGACY_DEFAULTS

    for method, key, old in LEGACY_DEFAULTS:
        f = {f.name: f for f in dataclasses.fields(LEARNERS[method].config)}[key]
        assert f.default != old and not f.metadata.get("neutral")


# Earlier pins: when the reproduction took Fig. 2 as written as its state mark (REP-20, RI-15), before it
# full a24acd9ccb491e63 (now full-s2.1's), quick 120ef7a98caffbe9, test dff3f1ef19214d35; before that, when
# the learners' `known` (KNOW-1, L-9) changed the default behaviour, full 7813529d102d9423, quick
# ae05099b1ff59fe9, test 84df6acc8dbf06af.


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


@pytest.mark.spec("REP-3a")
def test_a_neutral_field_is_out_of_the_digest_at_its_default_and_in_it_otherwise():
    import dataclasses

    from xol.sim.reproduce.experiment import digest_fields

    @dataclasses.dataclass(frozen=True)
    class Old:
        a: int = 1

    @dataclasses.dataclass(frozen=True)
    class New:
        a: int = 1
        b: object = dataclasses.field(default=None, metadata={"neutral": True})
        c: int = 2  # not marked: always in

    assert digest_fields(New()) == {"a": 1, "c": 2}
    assert digest_fields(New(b=3)) == {"a": 1, "b": 3, "c": 2}
    assert digest_fields(Old()) == {"a": 1}


@pytest.mark.spec("REP-3a")
def test_every_field_added_after_the_pinned_digests_is_marked_neutral():
    # The pinned digests above were taken with these fields only; a field added since must be neutral.
    import dataclasses

    from xol.registry import LEARNERS
    from xol.sim.soccer import SoccerConfig

    pinned = {"improved_parp": {"reward", "ratio", "competing", "gamma", "selection", "counting", "known"}}
    for key, fields in pinned.items():
        for f in dataclasses.fields(LEARNERS[key].config):
            assert f.name in fields or f.metadata.get("neutral"), (key, f.name)
    assert all(f.metadata.get("neutral") or f.name in SOCCER_FIELDS for f in dataclasses.fields(SoccerConfig))


#: The fields of SoccerConfig when the digests were pinned.
SOCCER_FIELDS = {
    "aligned_angle",
    "angle_noise",
    "ball_elasticity",
    "ball_mass",
    "ball_radius",
    "ball_start",
    "collision_slop",
    "contact_friction",
    "contact_tolerance",
    "decision_period",
    "dribble_speed",
    "drive_max_force",
    "dt",
    "field_length",
    "field_width",
    "forward_speed",
    "gravity",
    "kick_half_angle",
    "kick_reach",
    "learner_0_start",
    "learner_1_start",
    "min_pass_distance",
    "move_noise",
    "near_distance",
    "opponent_gain",
    "opponent_speed",
    "opponent_start",
    "pass_speed",
    "robot_elasticity",
    "robot_mass",
    "robot_radius",
    "rolling_friction",
    "solver_iterations",
    "timeout",
    "timeout_steps",
    "turn_angle",
    "wall_elasticity",
    "wall_thickness",
}


@pytest.mark.spec("REP-3a")
def test_a_job_file_names_no_neutral_option_at_its_default():
    # Improved PARP's kinds (None) is a neutral option: a job file written today must read like one
    # written before it existed, key for key (the committed example and the full run mix both).
    from pathlib import Path

    from xol.sim.reproduce import run_job
    from xol.sim.reproduce.experiment import Job

    # The full run under §2.1's mark gives the learners no option at all: the mark at its default is left out too.
    from xol.sim.reproduce.store import stored_results

    committed = stored_results(Path(__file__).resolve().parents[2] / "sim/reproduce/example/full")[
        "improved_parp-g0.8-s0001"
    ]
    assert "mark" not in committed["learner_config"]
    job = Job("improved_parp", 0.8, 1, JobConfig(trials=10, block=10, soccer=(("decision_period", 25),)))
    assert run_job(job)["learner_config"] == committed["learner_config"]
