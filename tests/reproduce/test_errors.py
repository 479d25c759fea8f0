"""Bad configurations are rejected up front with the clause they break (REP-2, REP-7, REP-13, REP-14)."""

import sys

import pytest

from xol.errors import ConfigError
from xol.sim.reproduce import Experiment, Job, JobConfig, cli, preset

from .conftest import TINY_JOB


@pytest.mark.spec("REP-2")
@pytest.mark.parametrize(
    "kwargs",
    [
        dict(trials=0),
        dict(trials=150, block=100),
        dict(block=-1),
        dict(trials=1.5),
        dict(trials=True),
        dict(camera="yes"),
        dict(parp_memory_limit=0),
    ],
)
def test_bad_job_config(kwargs):
    with pytest.raises(ConfigError) as e:
        JobConfig(**kwargs)
    assert e.value.clause == "REP-2"


@pytest.mark.spec("REP-2")
def test_bad_soccer_override_cites_the_simulator():
    with pytest.raises(ConfigError) as e:
        JobConfig(soccer=(("decision_perod", 10),))
    assert e.value.clause == "SOC-2"
    with pytest.raises(ConfigError):
        JobConfig(soccer=(("decision_period", 0),))


@pytest.mark.spec("REP-2")
@pytest.mark.parametrize(
    "args",
    [
        ("sarsa", None, 0),
        ("improved_parp", None, 0),
        ("paps", 0.8, 0),
        ("improved_parp", 1.5, 0),
        ("improved_parp", float("nan"), 0),
        ("random", None, -1),
        ("random", None, 1.0),
    ],
)
def test_bad_job(args):
    with pytest.raises(ConfigError) as e:
        Job(*args, TINY_JOB)
    assert e.value.clause == "REP-2"


@pytest.mark.spec("REP-2")
@pytest.mark.parametrize(
    "kwargs",
    [
        dict(methods=()),
        dict(methods=("paps", "paps")),
        dict(methods=("improved_parp",), gammas=()),
        dict(gammas=(0.8, 0.8)),
        dict(seeds=()),
        dict(seeds=(1, 1)),
        dict(methods=("dqn",)),
    ],
)
def test_bad_experiment(kwargs):
    base = dict(name="x", methods=("improved_parp", "random"), gammas=(0.8,), seeds=(0,), job=TINY_JOB)
    with pytest.raises(ConfigError) as e:
        Experiment(**{**base, **kwargs})
    assert e.value.clause == "REP-2"


@pytest.mark.spec("REP-7")
def test_unknown_preset():
    with pytest.raises(ConfigError) as e:
        preset("huge")
    assert e.value.clause == "REP-7"


@pytest.mark.spec("REP-2")
def test_cli_prints_the_error_and_exits_2(tmp_path, capsys):
    assert cli.main(["--preset", "test", "--trials", "15", "--out", str(tmp_path), "--no-progress"]) == 2
    assert "[REP-2]" in capsys.readouterr().err
    assert not (tmp_path / "jobs").exists()  # rejected before any job ran


@pytest.mark.spec("REP-11")
def test_resume_without_an_earlier_run(tmp_path, capsys):
    assert cli.main(["--resume", "--out", str(tmp_path / "none"), "--no-progress"]) == 2
    assert "[REP-11]" in capsys.readouterr().err


@pytest.mark.spec("REP-14")
def test_camera_not_available_exits_2(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "xol.sim.vision.camera_loop", None)  # import -> ImportError
    assert cli.main(["--camera", "--out", str(tmp_path), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "[REP-14]" in err and "not available" in err and "camera_loop" in err
    assert not (tmp_path / "jobs").exists()


@pytest.mark.spec("REP-14")
def test_a_camera_job_without_the_vision_is_its_own_error(monkeypatch):
    from xol.sim.reproduce.camera import CameraUnavailable
    from xol.sim.reproduce.jobs import run_job

    monkeypatch.setitem(sys.modules, "xol.sim.vision.camera_loop", None)
    with pytest.raises(CameraUnavailable) as e:
        run_job(Job("random", None, 0, TINY_JOB.replace(camera=True)))
    assert e.value.clause == "REP-14" and isinstance(e.value.__cause__, ImportError)


@pytest.mark.spec("REP-13")
def test_ray_missing_is_a_clear_error(monkeypatch):
    from xol.sim.reproduce.executors import run_ray

    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ModuleNotFoundError
    with pytest.raises(ConfigError) as e:
        list(run_ray([], "local"))
    assert e.value.clause == "REP-13"


@pytest.mark.spec("REP-13")
def test_unknown_executor(tmp_path):
    from xol.sim.reproduce import run_experiment

    exp = Experiment("x", ("random",), (), (0,), TINY_JOB)
    with pytest.raises(ConfigError) as e:
        run_experiment(exp, tmp_path, executor="slurm", progress=False)
    assert e.value.clause == "REP-13"


@pytest.mark.spec("REP-13")
def test_cli_rejects_zero_workers(tmp_path, capsys):
    assert cli.main(["--preset", "test", "--workers", "0", "--out", str(tmp_path), "--no-progress"]) == 2
    assert "[REP-13]" in capsys.readouterr().err
