"""Shared tiny sweeps for the reproduce tests (spec/reproduce.md).

Each job of :data:`TINY` is a few trials at a coarse decision period, about
a second of CPU; the tests never assert timings.
"""

import pytest

from xol.sim.reproduce import Experiment, JobConfig

#: Six trials in blocks of three, a decision every 40 physics steps.
TINY_JOB = JobConfig(trials=6, block=3, soccer=(("decision_period", 40),))

TINY = Experiment("tiny", ("improved_parp", "random"), (0.8,), (0, 1), TINY_JOB)


def strip_timing(result: dict) -> dict:
    """A job result without its ``timing``, the one part that is not a function of the job (REP-1)."""
    return {k: v for k, v in result.items() if k != "timing"}


@pytest.fixture(scope="session")
def ray_session():
    """One real local Ray instance for the whole session (slow to start), shut down at the end."""
    ray = pytest.importorskip("ray")
    if not ray.is_initialized():
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    yield ray
    ray.shutdown()
