"""``xol reproduce --camera``: the §5.4 sweep through the simulated camera, beside the true state (REP-14)."""

import pytest

from xol.sim.reproduce import Job, JobConfig, departures, run_job
from xol.sim.reproduce.camera import CameraUnavailable, require_camera
from xol.sim.reproduce.cli import build_parser, experiment_from_args, main

from .conftest import strip_timing


def _camera_available() -> bool:
    try:
        require_camera()
    except CameraUnavailable:
        return False
    return True


needs_camera = pytest.mark.skipif(not _camera_available(), reason="xol.sim.vision cannot be imported")


@pytest.mark.spec("REP-14")
def test_camera_sweep_is_the_papers_real_world_one():
    exp = experiment_from_args(build_parser().parse_args(["--camera"]))
    assert exp.arms() == [("improved_parp", 0.8), ("q_learning", None), ("random", None)]
    assert exp.seeds == (0, 1, 2, 3) and exp.job.camera
    assert any("camera" in d for d in departures(exp))


@needs_camera
@pytest.mark.spec("REP-14", "REP-1")
def test_a_camera_job_is_deterministic():
    job = Job("improved_parp", 0.8, 0, JobConfig(trials=1, block=1, soccer=(("decision_period", 40),), camera=True))
    assert strip_timing(run_job(job)) == strip_timing(run_job(job))


@needs_camera
@pytest.mark.slow
@pytest.mark.spec("REP-14")
def test_camera_run_sets_its_curves_beside_the_true_state(tmp_path):
    out = tmp_path / "cam"
    assert (
        main(
            [
                "--camera",
                "--seeds",
                "1",
                "--trials",
                "1",
                "--block",
                "1",
                "--decision-period",
                "40",
                "--serial",
                "--no-progress",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    report = (out / "report.md").read_text()
    assert "## Camera beside the true state" in report
    assert (out / "figures" / "camera_vs_true_state.png").exists()
    assert len(list((tmp_path / "cam-true-state" / "jobs").glob("*.json"))) == 3
