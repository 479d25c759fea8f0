"""Speed of the soccer simulator (spec/soccer.md, SOC-18; issue 13's soccer rows).

``python -m bench soccer``.  On one core (the process pins itself to the
first CPU it may use), measured in CPU time so other processes on the
machine do not count; every row is printed beside its baseline measured in
the same run, as a rate and as a ratio.  Figures are printed, never
asserted: a missed target is reported, not failed.

Rows:

* env steps per second, PettingZoo, random actions, a decision every step
  (``decision_period = 1``), both learners observing and acting, resets
  counted in: the fast env (target >= 120,000), the spec env (the readable
  form, what the env ran before the fast form), and bare pymunk stepping the
  same bodies (the floor: no observation, no actions);
* reset time, fast and spec (target <= 0.2 ms), beside the world alone:
  building (and dropping) the spec's pymunk ``World`` and the fast env's
  ``LeanWorld``;
* one 12 s TimeOut trial (4000 steps), reset included (SOC-18: <= 0.2 s);
* a profile of the fast env: where the remaining time goes.
"""

from __future__ import annotations

import cProfile
import os
import pstats
import statistics
import time

import numpy as np

from xol.sim.soccer import Poses, SoccerConfig
from xol.sim.soccer.env import SoccerPassEnv, SoccerPassSpecEnv
from xol.sim.soccer.physics import LeanWorld, World

STEPS = 40_000
REPEATS = 5
TARGET_STEPS, TARGET_RESET_MS, TARGET_TRIAL_S = 120_000, 0.2, 0.2
#: Issue 13's floor, measured for bare pymunk on the machine the targets were set on.
ISSUE_BARE = 518_000


def _one_core() -> None:
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        pass


def env_rate(env_class, steps: int = STEPS, seed: int = 0) -> float:
    """Env steps per CPU second at ``decision_period=1``, random actions drawn in advance, resets counted in."""
    env = env_class()
    actions = np.random.default_rng(seed).integers(7, size=(steps, 2)).tolist()
    env.reset(seed=seed)
    start = time.process_time()
    for a0, a1 in actions:
        if not env.agents:
            env.reset()
        env.step({"learner_0": a0, "learner_1": a1})
    return steps / (time.process_time() - start)


def bare_rate(steps: int = STEPS) -> float:
    """``Space.step`` calls per CPU second on the env's world: the same bodies, nothing else."""
    cfg = SoccerConfig()
    world = World(cfg, Poses(cfg.learner_0_start, cfg.learner_1_start, cfg.opponent_start, cfg.ball_start))
    space, dt = world.space, cfg.dt
    start = time.process_time()
    for _ in range(steps):
        space.step(dt)
    return steps / (time.process_time() - start)


def reset_ms(env_class, resets: int = 300) -> float:
    """CPU milliseconds per ``reset(seed=k)`` (the world built anew, the noise drawn)."""
    env = env_class()
    start = time.process_time()
    for k in range(resets):
        env.reset(seed=k)
    return (time.process_time() - start) / resets * 1e3


def world_ms(world_class, builds: int = 300) -> float:
    """CPU milliseconds to build (and drop) one world of the initial poses: most of a reset."""
    cfg = SoccerConfig()
    start = Poses(cfg.learner_0_start, cfg.learner_1_start, cfg.opponent_start, cfg.ball_start)
    t0 = time.process_time()
    for _ in range(builds):
        world_class(cfg, start)
    return (time.process_time() - t0) / builds * 1e3


def timeout_trial_seconds(repeats: int = 5) -> float:
    """Median CPU seconds of one 12 s TimeOut trial (4000 steps, both learners stopping), reset included."""
    env = SoccerPassEnv()
    stop = {"learner_0": 0, "learner_1": 0}
    times = []
    for seed in range(repeats):
        start = time.process_time()
        env.reset(seed=seed)
        while env.agents:
            env.step(stop)
        times.append(time.process_time() - start)
        assert env.outcome == "timeout" and env.steps == 4000
    return statistics.median(times)


def profile_rows(steps: int = 20_000, top: int = 10) -> list[tuple[float, str]]:
    """The functions of the fast env's step loop with the largest share of its own time (cProfile)."""
    env = SoccerPassEnv()
    actions = np.random.default_rng(1).integers(7, size=(steps, 2)).tolist()
    env.reset(seed=1)

    def loop():
        for a0, a1 in actions:
            if not env.agents:
                env.reset()
            env.step({"learner_0": a0, "learner_1": a1})

    profiler = cProfile.Profile()
    profiler.runcall(loop)
    stats = pstats.Stats(profiler).stats
    total = sum(v[2] for v in stats.values())
    rows = sorted(
        ((v[2] / total, f"{os.path.basename(k[0])}:{k[2]}" if k[0] != "~" else k[2]) for k, v in stats.items()),
        reverse=True,
    )
    return rows[:top]


def main() -> None:
    _one_core()
    fast, spec, bare = [], [], []
    for _ in range(REPEATS):  # interleaved, so a change of load touches all three alike
        fast.append(env_rate(SoccerPassEnv))
        spec.append(env_rate(SoccerPassSpecEnv))
        bare.append(bare_rate())
    f, s, b = statistics.median(fast), statistics.median(spec), statistics.median(bare)
    print(f"soccer env, PettingZoo, random actions, a decision every step (median of {REPEATS}, CPU time, one core):")
    print(f"  fast env     {f:10,.0f} steps/s   {f / b:5.3f} x bare pymunk   {f / s:4.2f} x spec env")
    print(f"  spec env     {s:10,.0f} steps/s   {s / b:5.3f} x bare pymunk")
    print(f"  bare pymunk  {b:10,.0f} steps/s   (the floor: Space.step on the same bodies)")
    scaled = TARGET_STEPS / ISSUE_BARE
    print(
        f"  target >= {TARGET_STEPS:,} steps/s, i.e. {scaled:.3f} x bare pymunk ({TARGET_STEPS:,} / {ISSUE_BARE:,}); "
        f"here {'met' if f >= TARGET_STEPS else 'missed'} as a rate, "
        f"{'met' if f / b >= scaled else 'missed'} as a ratio ({f / b:.3f})"
    )
    rows = [
        (reset_ms(SoccerPassEnv), reset_ms(SoccerPassSpecEnv), world_ms(LeanWorld), world_ms(World))
        for _ in range(REPEATS)
    ]  # interleaved
    rf, rs, wl, ws = (statistics.median(col) for col in zip(*rows))
    print(
        f"soccer reset: fast {rf:.3f} ms, spec {rs:.3f} ms ({rs / rf:.1f} x); target <= {TARGET_RESET_MS} ms: "
        f"{'met' if rf <= TARGET_RESET_MS else 'missed'}"
    )
    print(f"  of which the world: LeanWorld {wl:.3f} ms (fast env), World {ws:.3f} ms (spec env), built and dropped")
    seconds = timeout_trial_seconds()
    print(
        f"one 12 s timeout trial (4000 steps), fast env: {seconds:.3f} s CPU, median of 5 "
        f"(target <= {TARGET_TRIAL_S} s): {'met' if seconds <= TARGET_TRIAL_S else 'missed'}"
    )
    print("profile of the fast env's step loop (share of its own time, cProfile, which inflates small calls):")
    for share, name in profile_rows():
        print(f"  {share:6.1%}  {name}")


if __name__ == "__main__":
    main()
