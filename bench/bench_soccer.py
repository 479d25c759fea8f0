"""Speed of the soccer simulator (spec/soccer.md, SOC-18): env steps per second and one timeout trial.

``python -m bench soccer``.  Figures are wall-clock on one core; they are
printed, never asserted.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from xol.sim.soccer import parallel_env


def steps_per_second(total_steps: int = 60_000, seed: int = 0) -> float:
    """Env steps per second at ``decision_period=1`` with both learners observing and acting.

    Actions are drawn in advance so the figure is the simulator's, not a
    policy's; trials are reset as they end, and resets are counted in.
    """
    env = parallel_env()
    actions = np.random.default_rng(seed).integers(7, size=(total_steps, 2)).tolist()
    obs, _ = env.reset(seed=seed)
    start = time.perf_counter()
    for a0, a1 in actions:
        if not env.agents:
            obs, _ = env.reset()
        obs, rewards, terms, truncs, infos = env.step({"learner_0": a0, "learner_1": a1})
    return total_steps / (time.perf_counter() - start)


def timeout_trial_seconds(repeats: int = 5) -> float:
    """Median wall-clock seconds of one 12 s TimeOut trial (4000 steps, both learners stopping), reset included."""
    env = parallel_env()
    stop = {"learner_0": 0, "learner_1": 0}
    times = []
    for seed in range(repeats):
        start = time.perf_counter()
        env.reset(seed=seed)
        while env.agents:
            env.step(stop)
        times.append(time.perf_counter() - start)
        assert env.outcome == "timeout" and env.steps == 4000
    return statistics.median(times)


def main() -> None:
    rate = steps_per_second()
    print(f"env steps/s, decision_period=1, two learners observing and acting: {rate:,.0f} (target >= 25,000)")
    seconds = timeout_trial_seconds()
    print(f"one 12 s timeout trial (4000 steps): {seconds:.3f} s wall clock, median of 5 (target <= 0.2 s)")


if __name__ == "__main__":
    main()
