"""Learner benchmarks: decisions per second, bytes per rule, memory exponents.

* Improved PARP's decisions per second, learning included, on a 1,000-state
  world of the ``xol compare`` learning family, on one core (target: at least
  100,000), with the other learners beside it.  The world's own cost is
  measured alone (the same loop with a fixed action) and reported, so the
  agent's share can be read off.
* Improved PARP's bytes per rule with a declared 1,000-state space (target:
  at most 64), by its own accounting and by tracemalloc.
* The exponent of memory against N for PARP, Improved PARP and PAPS on the
  dense family of ``xol compare`` (``3 M N^2`` steps each).
"""

from __future__ import annotations

import time

import numpy as np

import xol
from xol.sim.compare import AGENTS, MEMORY_AGENTS, fit_exponent, memory_task, sparse_world, traced_bytes
from xol.sim.worlds import run_trial

N = 1000
DECISIONS = 300_000


def _world_only(world, steps: int) -> float:
    """CPU seconds for ``steps`` world steps with action 0 and the same trial resets."""
    rng = np.random.default_rng(0)
    obs, step, outcome = world.observation, world.step, world.outcome
    t0 = time.process_time()
    done, s, t = 0, world.start, 0
    while done < steps:
        _ = obs[s]
        s = step(s, 0, rng.random())
        done += 1
        t += 1
        if outcome(s) is not None or t >= 200:
            s, t = world.start, 0
    return time.process_time() - t0


def decisions_per_second(name: str, world, decisions: int) -> tuple[float, int]:
    """Decisions per CPU second of one learner, learning and world included, and the trials run.

    CPU time (``time.process_time``) of this one process: the machine may be
    shared, and the target is "on one core".
    """
    agent = AGENTS[name](world.n_actions, 0, world.n_observations, 0.2)
    rng = np.random.default_rng(1)
    done = trials = 0
    t0 = time.process_time()
    while done < decisions:
        done += run_trial(world, agent, rng, 200)[1]
        trials += 1
    return done / (time.process_time() - t0), trials


def main() -> None:
    world = sparse_world(N, 0)
    world_s = _world_only(world, DECISIONS)
    print(f"world alone: {DECISIONS / world_s:,.0f} steps/s ({world_s / DECISIONS * 1e6:.2f} us/step)")
    print(f"decisions per CPU second, learning and world included, N={N}, M=4, one process:")
    for name in AGENTS:
        rate, trials = decisions_per_second(name, world, DECISIONS if name == "Improved PARP" else DECISIONS // 3)
        agent_us = 1e6 / rate - world_s / DECISIONS * 1e6
        print(f"  {name:14s} {rate:10,.0f} /s  ({trials} trials; agent alone ~{1e6 / agent_us:,.0f} /s)")

    ag = xol.ImprovedPARP(4, seed=0, observations=N)
    rng = np.random.default_rng(2)
    for _ in range(2000):
        run_trial(world, ag, rng, 200)
    m = ag.memory()
    print(f"Improved PARP bytes per rule (declared N={N}, M=4, after 2000 trials): "
          f"{m['bytes'] / m['rules']:.2f} own accounting, {traced_bytes(ag) / m['rules']:.2f} tracemalloc")

    sizes = [10, 20, 40, 80, 160]
    rows = [r for n in sizes for r in memory_task((n, 0, 0.2))]
    print("memory on the dense family (branching N, M=2, 3MN^2 steps):")
    for name in MEMORY_AGENTS:
        rs = sorted((r for r in rows if r["agent"] == name), key=lambda r: r["n_states"])
        own = fit_exponent([r["n_states"] for r in rs], [r["bytes"] for r in rs])
        traced = fit_exponent([r["n_states"] for r in rs], [r["traced_bytes"] for r in rs])
        print(f"  {name:14s} bytes {[r['bytes'] for r in rs]}  exponent {own:.2f} (tracemalloc {traced:.2f})")


if __name__ == "__main__":
    main()
