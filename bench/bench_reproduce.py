"""Speed of ``xol reproduce`` (spec/reproduce.md, REP-16).

Decisions per second per core over a sweep, and the speed-up from 1 to 2 workers.

``python -m bench reproduce``.  The same small sweep (8 jobs) runs on a
pool of 1 worker and of 2 workers into fresh folders; figures are printed,
never asserted.  On a machine shared with other work the wall times (and
so the speed-up) are what that machine gave at the time.
"""

from __future__ import annotations

import cProfile
import os
import pstats
import tempfile
import time

from xol import PAPER_GAMMA
from xol.sim.reproduce import Experiment, JobConfig, run_experiment
from xol.sim.reproduce.analysis import throughput
from xol.sim.reproduce.experiment import Job
from xol.sim.reproduce.jobs import run_job
from xol.sim.reproduce.store import finished_jobs

#: Target of issue 13 for the whole sweep at the paper's settings (a decision every physics step).
TARGET = 80_000

#: Improved PARP (gamma 0.8) and random, 4 seeds, 100 trials at a decision every 30 ms: 8 jobs of a
#: few CPU seconds each, so that 2 workers are not left waiting on one long job.
SWEEP = Experiment(
    "bench",
    ("improved_parp", "random"),
    (PAPER_GAMMA,),
    (0, 1, 2, 3),
    JobConfig(trials=100, soccer=(("decision_period", 10),)),
)


def sweep_seconds(workers: int, exp: Experiment = SWEEP) -> tuple[float, dict]:
    """Wall seconds of ``exp`` on a pool of ``workers``, and the sweep's throughput (decisions per CPU second)."""
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        run_experiment(exp, out, executor="pool", workers=workers, progress=False, outputs=False)
        wall = time.perf_counter() - t0
        return wall, throughput(finished_jobs(out, exp))


def learner_share(method: str = "improved_parp", gamma: float | None = PAPER_GAMMA, trials: int = 40) -> None:
    """Decisions per CPU second of one job at the paper's decision period (every physics step).

    And the learners' share of it (cProfile).
    """
    job = Job(method, gamma, 0, JobConfig(trials=trials, block=trials))
    t0 = time.process_time()
    res = run_job(job)
    rate = res["decisions"] / (time.process_time() - t0)
    prof = cProfile.Profile()
    prof.runcall(run_job, job)
    stats = pstats.Stats(prof).stats
    total = sum(v[2] for v in stats.values())

    def cumulative(names, where):
        return sum(v[3] for k, v in stats.items() if k[2] in names and where in k[0])

    learners = cumulative(("act", "end_episode", "reset_episode"), "reference")
    env = cumulative(("step", "reset"), os.path.join("soccer", "env.py"))
    # the job's own loop: run_job's own time and the dict of actions it builds each decision
    loop = sum(v[2] for k, v in stats.items() if k[2] in ("run_job", "<dictcomp>") and k[0].endswith("jobs.py"))
    print(
        f"{method} (gamma {gamma}), {trials} trials, a decision every physics step: {rate:,.0f} decisions/s per core "
        f"(target for the whole sweep {TARGET:,}); under cProfile the learners take {learners / total:.0%} "
        f"(act, end_episode), the soccer env {env / total:.0%} (step, reset), the job's loop {loop / total:.0%}"
    )


def main() -> None:
    for method, gamma in (("improved_parp", PAPER_GAMMA), ("paps", None)):
        learner_share(method, gamma)
    load = os.getloadavg()[0]
    w1, tp = sweep_seconds(1)
    print(
        f"sweep of {tp['jobs']} jobs, {tp['decisions']:,} decisions: "
        f"{tp['decisions_per_cpu_s']:,.0f} decisions/s per core ({tp['steps_per_cpu_s']:,.0f} physics steps/s)"
    )
    w2, tp2 = sweep_seconds(2)
    print(f"wall time: 1 worker {w1:.1f} s, 2 workers {w2:.1f} s: speed-up {w1 / w2:.2f}x")
    # How much of a core each worker got: near 1 on an idle machine; far below it, the
    # speed-up measures the machine's other work, not the executor.
    print(
        f"CPU share per worker: {tp['cpu_s'] / w1:.2f} (1 worker), {tp2['cpu_s'] / (2 * w2):.2f} (2 workers); "
        f"load average before {load:.1f}, after {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs"
    )


if __name__ == "__main__":
    main()
