"""Learner benchmarks: decisions per second against a plain-dict yardstick, bytes per rule, memory exponents.

* **The act + end-of-episode loop** (issue 13): Improved PARP and PAPS with
  ``M = 7`` actions on a declared space of 10,000 observations, episodes of
  20 decisions at observations drawn uniformly, each ended by a reward or a
  penalty (one in two), no world in the loop.  Beside them the same loop
  runs :class:`bench.dict_baseline.DictImprovedPARP`, Improved PARP as a
  plain-Python dict learner (checked to select the same actions).  Each is
  run ``RUNS`` times in turn, on CPU time of this one process (one core);
  the medians and the median of the paired ratios are printed with the
  targets (Improved PARP at least 250,000 decisions/s, PAPS 150,000), and a
  profile of any learner that misses its target.
* **The same loop with penalty kinds** (``spec/beyond.md``): Improved PARP
  configured with the soccer task's three kinds, ``KINDS`` (most important
  first), each penalty of the loop drawn a kind at ``KIND_MIX``, the mix of
  the reproduction's full run; printed beside the one-kind learner, with the
  median of the paired ratios to it.
* Improved PARP's bytes per rule (target: at most 17, IPARP-6), from its
  table layout, from ``memory()`` and by tracemalloc, and the derived data
  of its fast path (``xol.fast_paths``), which ``memory()`` does not count.
* Decisions per second on a 1,000-state world of the ``xol compare``
  learning family, learning and world included, for every learner.
* The exponent of memory against N for PARP, Improved PARP and PAPS on the
  dense family of ``xol compare`` (``3 M N^2`` steps each).

Figures are printed, never asserted; the exit status is 0 whatever they are.
"""

from __future__ import annotations

import cProfile
import io
import pstats
import statistics
import time

import numpy as np

import xol
from xol.sim.compare import (
    MEMORY_AGENTS,
    fit_exponent,
    known_agents,
    make_agent,
    memory_task,
    sparse_world,
    traced_bytes,
)
from xol.sim.worlds import run_trial
from xol.tables import nbytes

from .dict_baseline import DictImprovedPARP

#: The loop of issue 13: actions, declared observations, decisions per episode, episodes per run, runs.
LOOP_M, LOOP_N, LOOP_W, LOOP_EPISODES, RUNS = 7, 10_000, 20, 6_000, 5
#: The soccer task's penalty kinds, most important first, for the loop's row with kinds.
KINDS = ("intercept", "short_pass", "timeout")
#: The share of each kind among the loop's penalties: the Improved PARP jobs of the reproduction's full run
#: (``sim/reproduce/example/full/blocks.csv``: 4,517 intercepts, 3,036 short passes, 30,633 TimeOuts).
KIND_MIX = (0.12, 0.08, 0.80)
#: The loop's row of Improved PARP with the three kinds of ``KINDS``.
KINDS_ROW = "Improved PARP, 3 kinds"
#: Decisions per CPU second each learner should reach on the loop; with kinds, the one-kind learner's.
TARGETS = {"Improved PARP": 250_000, "PAPS": 150_000, KINDS_ROW: 250_000}
#: Improved PARP's bytes per rule should be at most this (IPARP-6).
BYTES_TARGET = 17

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
    agent = make_agent(name, world.n_actions, 0, world.n_observations, 0.2)
    rng = np.random.default_rng(1)
    done = trials = 0
    t0 = time.process_time()
    while done < decisions:
        done += run_trial(world, agent, rng, 200)[1]
        trials += 1
    return done / (time.process_time() - t0), trials


def loop_script(episodes: int = LOOP_EPISODES, seed: int = 0) -> tuple[list[list[int]], list[str]]:
    """The loop's observations and outcomes.

    ``episodes`` lists of ``LOOP_W`` observations, uniform over ``LOOP_N``; one outcome in two a reward.
    """
    rng = np.random.default_rng(seed)
    states = rng.integers(0, LOOP_N, size=(episodes, LOOP_W)).tolist()
    outcomes = ["reward" if r else "penalty" for r in (rng.random(episodes) < 0.5).tolist()]
    return states, outcomes


def loop_kinds(outcomes: list[str], seed: int = 0) -> list:
    """A kind of ``KINDS`` for each penalty of ``outcomes``, drawn at ``KIND_MIX``; None for a reward."""
    drawn = np.random.default_rng([seed, 1]).choice(len(KINDS), size=len(outcomes), p=KIND_MIX).tolist()
    return [KINDS[k] if o == "penalty" else None for o, k in zip(outcomes, drawn)]


def loop_rate(agent, states: list[list[int]], outcomes: list[str], kinds: list | None = None) -> float:
    """Decisions per CPU second of ``act`` for every observation and ``end_episode`` after each episode.

    With ``kinds``, each episode ends with ``end_episode(outcome, kind)``.
    """
    act, end = agent.act, agent.end_episode
    t0 = time.process_time()
    if kinds is None:
        for episode, outcome in zip(states, outcomes):
            for s in episode:
                act(s)
            end(outcome)
    else:
        for episode, outcome, kind in zip(states, outcomes, kinds):
            for s in episode:
                act(s)
            end(outcome, kind)
    return len(states) * LOOP_W / (time.process_time() - t0)


def loop_makers() -> dict:
    """The loop's learners, each a fresh agent seeded 0; the yardstick first."""
    return {
        "plain-dict Improved PARP": lambda: DictImprovedPARP(LOOP_M, np.random.default_rng(0)),
        "Improved PARP": lambda: xol.ImprovedPARP(LOOP_M, seed=0, observations=LOOP_N),
        "PAPS": lambda: xol.PAPS(LOOP_M, seed=0, observations=LOOP_N),
        KINDS_ROW: lambda: xol.ImprovedPARP(LOOP_M, xol.ImprovedPARPConfig(kinds=KINDS), seed=0, observations=LOOP_N),
    }


def same_actions(episodes: int = 2000) -> bool:
    """Whether the yardstick selects what ``xol.ImprovedPARP`` selects on the loop."""
    states, outcomes = loop_script(episodes, seed=1)
    a, b = DictImprovedPARP(LOOP_M, np.random.default_rng(5)), xol.ImprovedPARP(LOOP_M, seed=5, observations=LOOP_N)
    for episode, outcome in zip(states, outcomes):
        for s in episode:
            if a.act(s) != b.act(s):
                return False
        a.end_episode(outcome)
        b.end_episode(outcome)
    return True


def profile_loop(make, top: int = 8, *, with_kinds: bool = False) -> str:
    """The ``top`` functions by own time of one run of the loop (cProfile)."""
    states, outcomes = loop_script(LOOP_EPISODES // 3)
    agent = make()
    prof = cProfile.Profile()
    prof.runcall(loop_rate, agent, states, outcomes, loop_kinds(outcomes) if with_kinds else None)
    out = io.StringIO()
    pstats.Stats(prof, stream=out).strip_dirs().sort_stats("tottime").print_stats(top)
    lines = [ln for ln in out.getvalue().splitlines() if ln.strip()]
    start = next(i for i, ln in enumerate(lines) if ln.lstrip().startswith("ncalls"))
    return "\n".join("      " + ln for ln in lines[start : start + top + 1])


def loop_rows(runs: int = RUNS) -> dict:
    """Median rates and paired ratios to the yardstick over ``runs`` turns; prints the rows."""
    states, outcomes = loop_script()
    kinds = loop_kinds(outcomes)
    makers = loop_makers()
    rates: dict[str, list[float]] = {name: [] for name in makers}
    for _ in range(runs):
        for name, make in makers.items():
            rates[name].append(loop_rate(make(), states, outcomes, kinds if name == KINDS_ROW else None))
    base = next(iter(makers))
    print(
        f"act + end of episode, M={LOOP_M}, {LOOP_N:,} declared states, {LOOP_W}-decision episodes, "
        f"{LOOP_EPISODES * LOOP_W:,} decisions a run, median of {runs} runs, CPU time of one process:"
    )
    print(f"  {'learner':26s} {'decisions/s':>12s} {'target':>10s} {'x yardstick':>12s}  verdict")
    result = {}
    for name, values in rates.items():
        rate = statistics.median(values)
        ratio = statistics.median(v / b for v, b in zip(values, rates[base]))
        target = TARGETS.get(name)
        verdict = "yardstick" if name == base else ("met" if rate >= target else f"missed by {target - rate:,.0f}/s")
        print(
            f"  {name:26s} {rate:12,.0f} {target or 0:10,} {ratio:11.2f}x  {verdict}".replace(
                f" {0:10,} ", f" {'-':>10s} "
            )
        )
        result[name] = {"rate": rate, "ratio": ratio, "target": target, "spread": (min(values), max(values))}
    print(
        "  (spread min..max: "
        + ", ".join(f"{n} {r['spread'][0]:,.0f}..{r['spread'][1]:,.0f}" for n, r in result.items())
        + ")"
    )
    one, three = rates["Improved PARP"], rates[KINDS_ROW]
    print(
        f"  {KINDS_ROW} (kinds {', '.join(KINDS)}; penalties at {', '.join(f'{p:.0%}' for p in KIND_MIX)}): "
        f"{statistics.median(three):,.0f} decisions/s, "
        f"{statistics.median(k / o for k, o in zip(three, one)):.2f}x the one-kind Improved PARP"
    )
    print(f"  the yardstick selects the same actions as xol.ImprovedPARP: {'yes' if same_actions() else 'NO'}")
    for name, r in result.items():
        if r["target"] and r["rate"] < r["target"]:
            print(f"  profile of {name} (what the remaining gap is made of), own time per function:")
            print(profile_loop(makers[name], with_kinds=name == KINDS_ROW))
    return result


def bytes_rows() -> None:
    """Improved PARP's bytes per rule: the layout, memory(), tracemalloc, and the derived data beside it."""
    layout = sum(np.dtype(dtype).itemsize for dtype, _ in xol.ImprovedPARP.TABLES.values())
    cells = ", ".join(f"{name} {np.dtype(dtype).name}" for name, (dtype, _) in xol.ImprovedPARP.TABLES.items())
    states, outcomes = loop_script(LOOP_EPISODES // 2)
    ag = xol.ImprovedPARP(LOOP_M, seed=0, observations=LOOP_N)
    loop_rate(ag, states, outcomes)
    m = ag.memory()
    derived = nbytes([getattr(ag, name) for name in ("_walks", "_rational", "_penalised", "_subsets")])
    print(
        f"Improved PARP bytes per rule (target <= {BYTES_TARGET}; {LOOP_N:,} declared states, M={LOOP_M}, "
        f"after {len(states):,} episodes of the loop):"
    )
    print(f"  table layout {layout} ({cells}): {'met' if layout <= BYTES_TARGET else 'missed'}")
    print(
        f"  memory(): {m['bytes'] / m['rules']:.2f} ({m['bytes']:,} bytes, {m['rules']:,} rules); "
        f"tracemalloc {traced_bytes(ag) / m['rules']:.2f}"
    )
    print(
        f"  the fast path's derived data (walks, rational actions, flags; not learned state, not in memory()): "
        f"{derived / m['rules']:.2f} bytes per rule"
    )


def world_rows() -> None:
    """Decisions per second on the sparse world, bytes per rule there, memory exponents (the earlier rows)."""
    world = sparse_world(N, 0)
    world_s = _world_only(world, DECISIONS)
    print(f"world alone: {DECISIONS / world_s:,.0f} steps/s ({world_s / DECISIONS * 1e6:.2f} us/step)")
    print(f"decisions per CPU second, learning and world included, N={N}, M=4, one process:")
    for name in known_agents():  # every learner of xol.LEARNERS
        rate, trials = decisions_per_second(name, world, DECISIONS if name == "Improved PARP" else DECISIONS // 3)
        agent_us = 1e6 / rate - world_s / DECISIONS * 1e6
        print(f"  {name:14s} {rate:10,.0f} /s  ({trials} trials; agent alone ~{1e6 / agent_us:,.0f} /s)")

    ag = xol.ImprovedPARP(4, seed=0, observations=N)
    rng = np.random.default_rng(2)
    for _ in range(2000):
        run_trial(world, ag, rng, 200)
    m = ag.memory()
    print(
        f"Improved PARP bytes per rule (declared N={N}, M=4, after 2000 trials): "
        f"{m['bytes'] / m['rules']:.2f} own accounting, {traced_bytes(ag) / m['rules']:.2f} tracemalloc"
    )

    sizes = [10, 20, 40, 80, 160]
    rows = [r for n in sizes for r in memory_task((n, 0))]
    print("memory on the dense family (branching N, M=2, 3MN^2 steps):")
    for name in MEMORY_AGENTS:
        rs = sorted((r for r in rows if r["agent"] == name), key=lambda r: r["n_states"])
        own = fit_exponent([r["n_states"] for r in rs], [r["bytes"] for r in rs])
        traced = fit_exponent([r["n_states"] for r in rs], [r["traced_bytes"] for r in rs])
        net = fit_exponent([r["n_states"] for r in rs], [r["traced_net_bytes"] for r in rs])
        print(
            f"  {name:14s} bytes {[r['bytes'] for r in rs]}  exponent {own:.2f} "
            f"(tracemalloc {traced:.2f}; minus the fixed overhead {net:.2f})"
        )


def main() -> None:
    loop_rows()
    bytes_rows()
    world_rows()


if __name__ == "__main__":
    main()
