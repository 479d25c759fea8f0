"""The same numbers from this process, the local pool and a real local Ray instance (REP-1, REP-13)."""

import json

import pytest

from xol.sim.reproduce import run_job
from xol.sim.reproduce.executors import run_pool, run_ray, run_serial

from .conftest import TINY, strip_timing


@pytest.fixture(scope="module")
def serial():
    return {job: strip_timing(res) for job, res in run_serial(TINY.jobs())}


def first_difference(a: dict, b: dict) -> str:
    """The first block (or key) where two results differ, for the failure message."""
    for i, (x, y) in enumerate(zip(a["blocks"], b["blocks"])):
        if x != y:
            return f"block {i}: {x} != {y}"
    return next((k for k in a if a[k] != b.get(k)), "no difference")


@pytest.mark.spec("REP-1", "REP-13")
def test_pool_matches_serial(serial):
    pooled = {job: strip_timing(res) for job, res in run_pool(TINY.jobs(), workers=2)}
    assert set(pooled) == set(serial)
    for job in serial:
        assert pooled[job] == serial[job], f"{job.name}: {first_difference(pooled[job], serial[job])}"


@pytest.mark.ray
@pytest.mark.slow
@pytest.mark.xdist_group("ray")
@pytest.mark.spec("REP-1", "REP-13")
def test_ray_matches_pool_and_serial(serial, ray_session):
    via_ray = {job: strip_timing(res) for job, res in run_ray(TINY.jobs(), "local")}
    assert set(via_ray) == set(serial)
    for job in serial:
        assert via_ray[job] == serial[job], f"{job.name}: {first_difference(via_ray[job], serial[job])}"
    # and the bytes written are the same too
    assert json.dumps(via_ray[TINY.jobs()[0]], sort_keys=True) == json.dumps(serial[TINY.jobs()[0]], sort_keys=True)


@pytest.mark.spec("REP-1")
def test_job_order_does_not_matter(serial):
    last = TINY.jobs()[-1]
    assert strip_timing(run_job(last)) == serial[last]
