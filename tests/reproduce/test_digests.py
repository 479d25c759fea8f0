"""The presets' digests are pinned: a refactoring that changed one would orphan every job file of it (REP-3)."""

import pytest

from xol.sim.reproduce.experiment import PRESETS, JobConfig, learner_configs


@pytest.mark.spec("REP-3")
def test_the_presets_digests_do_not_move():
    assert {name: exp.job.digest() for name, exp in PRESETS.items()} == {
        # re-pinned when the reproduction took Fig. 2 as written as its state mark (REP-20, RI-15); before:
        # full a24acd9ccb491e63 (now full-s2.1's), quick 120ef7a98caffbe9, test dff3f1ef19214d35.
        # Before that, when the learners' `known` (KNOW-1, L-9) changed the default behaviour:
        # full 7813529d102d9423, quick ae05099b1ff59fe9, test 84df6acc8dbf06af
        "full": "95c36f6bd054b64c",
        "full-s2.1": "a24acd9ccb491e63",
        "quick": "b0f5bd04c6a58e5d",
        "test": "293f6169f49e7b11",
    }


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
