"""Speed of the keepaway simulator (spec/keepaway.md; issue 32 item 5).

``python -m bench keepaway``.  On one core, in CPU time.  Rows: simulated
cycles per CPU second under the hand-coded, random and always-hold keepers
(resets counted in), bare pymunk stepping the same bodies, the simulator's two fast forms
against their reference forms on the calls of a hand-coded run (GetOpen's ``OpenSpots`` against
the plain-float ``open_spots``, the skipping ``intercepts`` against ``_intercepts_scan``), the cost of the
issue's experiment (10 seeds x 30 simulated hours = 1.08 M cycles a seed, 10.8 M in all) at
the measured rate, the CPU seconds per simulated hour of every arm of ``xol keepaway``
(its learner's decisions counted in) and the full experiment's cost from them, and a
profile of the hand-coded run.  Figures are printed, never asserted; the target is
10,000 cycles per CPU second.
"""

from __future__ import annotations

import cProfile
import os
import pstats
import time

import numpy as np

from xol.sim.keepaway import POLICIES, Game, KeepawayConfig, skills
from xol.sim.keepaway.experiment import PRESETS, run_job

CYCLES = 20_000
TARGET = 10_000
EXPERIMENT_CYCLES = 10 * 30 * 3600 * 10  # 10 seeds x 30 h x 3600 s x 10 cycles/s
#: Simulated hours of each arm's timing run (the learners start from scratch: an early-training rate).
ARM_HOURS = 0.1


def _one_core() -> None:
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        pass


def cycle_rate(policy: str, cycles: int = CYCLES, seed: int = 0) -> float:
    """Simulated cycles per CPU second under ``policy``, resets and decisions counted in."""
    cfg = KeepawayConfig()
    game, rng, prng, done = Game(cfg), np.random.default_rng(seed), np.random.default_rng(seed + 1), 0
    decide = POLICIES[policy]
    start = time.process_time()
    while done < cycles:
        game.reset(rng)
        while game.outcome is None:
            s, _ = game.state()
            game.advance(decide(s, prng))
        done += game.cycles
    return done / (time.process_time() - start)


def bare_rate(steps: int = 40_000) -> float:
    """Physics steps per CPU second of the same five players and ball, nothing else."""
    cfg = KeepawayConfig()
    game = Game(cfg)
    game.reset(np.random.default_rng(0))
    field = game.field
    assert field is not None
    start = time.process_time()
    field.step(cfg.cycle / cfg.substeps * steps, steps)
    return steps / (time.process_time() - start)


def _calls(cycles: int = 3_000, seed: int = 0) -> tuple[list[tuple], list[tuple]]:
    """The arguments of every GetOpen and intercept call of ``cycles`` hand-coded cycles."""
    cfg = KeepawayConfig()
    game, rng, prng, done = Game(cfg), np.random.default_rng(seed), np.random.default_rng(seed + 1), 0
    spots, reaches = [], []
    fast_spots, fast_reaches = game._open_spots, skills.intercepts

    def record_spots(*args):
        spots.append(args)
        return fast_spots(*args)

    def record_reaches(*args, **kw):
        reaches.append((args, kw))
        return fast_reaches(*args, **kw)

    game._open_spots = record_spots
    skills.intercepts = record_reaches
    try:
        while done < cycles:
            game.reset(rng)
            while game.outcome is None:
                s, _ = game.state()
                game.advance(POLICIES["hand"](s, prng))
            done += game.cycles
    finally:
        skills.intercepts = fast_reaches
    return spots, reaches


def _per_call(fn, calls: list, repeats: int = 3) -> float:
    """CPU microseconds per call of ``fn`` over ``calls``, the best of ``repeats``."""
    best = float("inf")
    for _ in range(repeats):
        start = time.process_time()
        for args in calls:
            fn(*args)
        best = min(best, time.process_time() - start)
    return best / len(calls) * 1e6


def form_rates() -> list[tuple[str, float, float]]:
    """``(what, fast, reference)`` microseconds per call of each fast form and its reference form."""
    cfg = KeepawayConfig()
    spots, reaches = _calls()
    fast, points = skills.OpenSpots(cfg, cfg.n_keepers + cfg.n_takers), _grid_points(cfg)
    plain = [(*a, cfg, points) for a in spots]
    scans = [a[:5] for a, _ in reaches]
    return [
        ("GetOpen, OpenSpots against open_spots", _per_call(fast, spots), _per_call(skills.open_spots, plain)),
        (
            "intercepts (keepers racing) against every cycle",
            _per_call(lambda *a: skills.intercepts(*a, race=cfg.n_keepers), scans),
            _per_call(skills._intercepts_scan, scans),
        ),
    ]


def _grid_points(cfg: KeepawayConfig) -> list[tuple[float, float]]:
    """GetOpen's grid as the plain-float form takes it."""
    return [(float(x), float(y)) for x, y in skills.grid(cfg).tolist()]


def main() -> None:
    _one_core()
    cfg = KeepawayConfig()
    rates = {p: cycle_rate(p) for p in ("hand", "random", "hold")}
    for p, r in rates.items():
        print(f"cycles / CPU s, {p:6s} keepers: {r:9.0f}   (target {TARGET}; {r / TARGET:.2f} x)")
    bare = bare_rate()
    print(
        f"bare pymunk steps / CPU s:         {bare:9.0f}   ({bare / cfg.substeps:.0f} cycles of {cfg.substeps} steps)"
    )
    for what, fast, reference in form_rates():
        print(f"{what:50s} {fast:6.1f} us a call, {reference:6.1f} us the reference ({reference / fast:.1f} x)")
    hours = EXPERIMENT_CYCLES / rates["hand"] / 3600
    print(f"the experiment, 10 seeds x 30 simulated h ({EXPERIMENT_CYCLES / 1e6:.0f} M cycles): {hours:.1f} CPU-hours")
    full = PRESETS["full"]
    total = 0.0
    for arm in full.arms:
        record = run_job(arm, 0, ARM_HOURS)
        per_hour = record["cpu_seconds"] / (sum(record["cycles"]) * cfg.cycle / 3600)
        total += per_hour * full.hours * full.seeds
        rate = 3600 / cfg.cycle / per_hour
        print(f"xol keepaway arm {arm:22s} {per_hour:7.1f} CPU s per simulated hour ({rate:6.0f} cycles / CPU s)")
    what = f"{full.seeds} seeds x {full.hours:g} h x {len(full.arms)} arms"
    print(f"xol keepaway --preset full ({what}): {total / 3600:.1f} CPU-hours")
    profile = cProfile.Profile()
    profile.runcall(cycle_rate, "hand", 5_000)
    pstats.Stats(profile).sort_stats("tottime").print_stats(8)


if __name__ == "__main__":
    main()
