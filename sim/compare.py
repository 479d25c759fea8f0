"""``xol compare``: PARP against Improved PARP, with PAPS, Q-learning and random beside them.

Three experiments on generated worlds (:mod:`xol.sim.worlds`), over seeds:

*learning*
    the sparse family (``branching=3``, 2 % reward, 5 % penalty and 2 % trap
    states, ``M = 4``), as an MDP and as a POMDP (``K = N / 2``
    observations), for growing N: the success rate against trials (in
    twentieths of the run), and over the last fifth of the trials the
    success and penalty rates (penalties and timeouts) and the trials to
    reach 90 % of the final success rate.  Improved PARP runs once per γ of
    ``--gammas`` (default 0 and the library's default, 0.8).
*§2.2*
    the world of the paper's argument against PAPS
    (:func:`~xol.sim.worlds.ps_minus_world`): a rule with a 10 % risk of an
    immediate penalty beside one with a 90 % risk at the end of a chain.
    PAPS's least-PS[-] selection comes to prefer the risky rule; the penalty
    level does not.
*memory*
    the dense family (``branching = N``, one reward and one penalty state,
    ``M = 2``), each learner run for ``3 M N^2`` steps so that PARP's store
    of transitions can fill: this is the worst case behind PARP's O(MN^2),
    and the family on which its memory is fitted against N.  Observation
    spaces are not declared here, so every learner's tables grow with what it
    has seen.

Memory is measured twice: by each agent's own accounting
(:meth:`xol.Agent.memory`), and by :mod:`tracemalloc`, as the bytes
allocated while unpickling a copy of the agent less its *fixed overhead*:
the same measurement of a just-constructed learner whose tables have been
emptied (its generator, configuration and object, which do not grow with N;
:func:`fixed_overhead`).  Bands in the figures are ±1 standard error over
seeds; intervals in the report are 95 % (Student's t over seeds).

Outputs, in ``--out`` (default ``results/compare/``): ``learning.csv`` (one
row per world, seed and agent), ``curves.csv`` (one row per world, seed,
agent and twentieth of the trials), ``summary.csv`` (averaged),
``memory.csv`` (one row per N, seed and agent), ``ps_minus.csv``,
``fits.json`` (fitted exponents), ``learning.png`` and ``memory.png`` (the
figures) and ``report.md``.
"""

from __future__ import annotations

import argparse
import copy
import csv
import json
import os
import pickle
import sys
import time
import tracemalloc
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

import xol
from xol.sim.worlds import World, generate_world, ps_minus_world, run_trial

__all__ = [
    "main",
    "known_agents",
    "DEFAULT_GAMMA",
    "agent_names",
    "make_agent",
    "learning_task",
    "ps_minus_task",
    "memory_task",
    "traced_bytes",
    "fixed_overhead",
    "fit_exponent",
    "trials_to_90",
    "interval",
    "standard_error",
    "learning_figure",
    "memory_figure",
    "report",
]

#: The paper's cut of Improved PARP, the library's default (L-7), looked up, not copied.
DEFAULT_GAMMA = xol.PAPER_GAMMA


def known_agents() -> dict[str, xol.LearnerEntry]:
    """The learners ``--agents`` names.

    Display name -> entry of :data:`xol.registry.LEARNERS`, read at each call (REG-1).
    """
    return {e.name: e for e in xol.LEARNERS.values()}


DEFAULT_AGENTS = ("PARP", "Improved PARP", "PAPS", "Q-learning", "random")
MEMORY_AGENTS = ("PARP", "Improved PARP", "PAPS")
FAMILIES = ("MDP", "POMDP")
CURVE_POINTS = 20

PRESETS: dict[str, dict[str, Any]] = {
    "default": dict(
        sizes=[10, 100, 1000],
        seeds=5,
        trials=300,
        max_steps=200,
        ps_minus_trials=1000,
        memory_sizes=[10, 20, 40, 80, 160],
        memory_seeds=3,
    ),
    "quick": dict(
        sizes=[10, 30], seeds=3, trials=40, max_steps=100, ps_minus_trials=400, memory_sizes=[8, 16, 32], memory_seeds=2
    ),
}


def agent_names(agents: list[str], gammas: list[float]) -> list[tuple[str, str, float]]:
    """``(label, agent, gamma)`` for each agent; one that takes γ once per γ, labelled e.g. ``Improved PARP γ=g``.

    >>> agent_names(["PARP", "Improved PARP"], [0.0, 0.8])
    [('PARP', 'PARP', 0.8), ('Improved PARP γ=0', 'Improved PARP', 0.0), ('Improved PARP γ=0.8', 'Improved PARP', 0.8)]
    """
    out = []
    known = known_agents()
    for name in agents:
        if known[name].takes_gamma:
            out += [(f"{name} γ={g:g}", name, g) for g in gammas]
        else:
            out.append((name, name, DEFAULT_GAMMA))
    return out


def make_agent(name: str, m: int, seed: int, observations, gamma: float = DEFAULT_GAMMA) -> xol.Agent:
    """A fresh agent of :func:`known_agents`.

    ``gamma`` is given to a learner that takes one (:func:`xol.make_learner`).
    """
    entry = known_agents()[name]
    config = {"gamma": gamma} if entry.takes_gamma else {}
    return xol.make_learner(entry.key, m, seed=seed, observations=observations, **config)


def sparse_world(n: int, seed: int, pomdp: bool = False) -> World:
    """The learning family: branching 3, 2 % reward, 5 % penalty, 2 % trap states, M = 4.

    With ``pomdp``, the ``N`` states are aliased onto ``K = N // 2`` observations (WLD-7).
    """
    return generate_world(
        n_states=n,
        n_actions=4,
        branching=3,
        n_reward=max(1, n // 50),
        n_penalty=max(1, n // 20),
        n_traps=n // 50,
        n_observations=n // 2 if pomdp else None,
        seed=seed,
    )


def dense_world(n: int, seed: int) -> World:
    """The memory family: every rule can lead to every state (branching N), M = 2."""
    return generate_world(n_states=n, n_actions=2, branching=n, n_reward=1, n_penalty=1, seed=seed)


def traced_bytes(agent: xol.Agent, repeats: int = 5) -> int:
    """Bytes :mod:`tracemalloc` sees allocated while unpickling a copy of ``agent``: the least of ``repeats``.

    One untraced unpickling goes first, so that caches the first one fills
    (of classes, reducers) are not counted.  A single reading varies by a
    few hundred bytes from call to call (the interpreter's own allocations
    during the unpickling), which at a few kilobytes of tables moves a
    fitted exponent by a tenth; the least of several readings is the
    copy's own size plus the least of that noise.
    """
    blob = pickle.dumps(agent, protocol=pickle.HIGHEST_PROTOCOL)
    pickle.loads(blob)
    sizes = []
    for _ in range(repeats):
        tracemalloc.start()
        try:
            clone = pickle.loads(blob)
            size, _ = tracemalloc.get_traced_memory()
        finally:
            tracemalloc.stop()
        del clone
        sizes.append(size)
    return min(sizes)


def fixed_overhead(agent: xol.Agent) -> int:
    """:func:`traced_bytes` of ``agent`` with its tables emptied: what does not grow with what it learns.

    The learner's object, configuration, generator and action set stay; each
    array of its ``TABLES`` is replaced by one of no rows and the state index
    by a fresh one, so only the tables' fixed headers remain.  Measured on a
    just-constructed learner, this is the overhead that ``xol compare``
    subtracts from the traced bytes before fitting exponents (a fixed ~6 KB
    would otherwise flatten the fit of an O(MN) learner at small N).  The
    tables are emptied because a just-constructed learner's blank rows are
    the ones it goes on to fill; subtracting them too over-corrects.
    """
    bare = copy.copy(agent)
    for name, (dtype, _) in type(agent).TABLES.items():
        setattr(bare, name, np.empty((0, agent.n_actions), dtype))
    bare.index = xol.state_index.StateIndex()
    return traced_bytes(bare)


def trials_to_90(successes: Sequence[int], final: float) -> int:
    """Trials until the moving success rate (window ``len/10``) first reaches 90 % of ``final``.

    The count runs to the end of the first window whose mean is at least
    ``0.9 * final`` (within 1e-9, against rounding of the mean).
    """
    if final <= 0:
        return 0
    w = max(1, len(successes) // 10)
    running = np.convolve(np.asarray(successes, float), np.ones(w) / w, mode="valid")
    hit = np.nonzero(running >= 0.9 * final - 1e-9)[0]
    return int(hit[0]) + w if hit.size else len(successes)


def standard_error(values) -> float:
    """Standard error of the mean over seeds (sample standard deviation / sqrt(n)); 0 for one value."""
    x = np.asarray(values, float)
    return float(x.std(ddof=1) / np.sqrt(x.size)) if x.size > 1 else 0.0


def interval(values, confidence: float = 0.95, low: float = 0.0, high: float = 1.0) -> tuple[float, float, float]:
    """Mean and the ``confidence`` interval of the mean by Student's t over ``values`` (one per seed).

    With one value, or none that differ, the interval is the mean itself;
    the bounds are clipped to ``[low, high]`` (default [0, 1], where every
    rate lies).

    >>> [round(v, 3) for v in interval([0.4, 0.6, 0.5, 0.5])]
    [0.5, 0.37, 0.63]
    """
    x = np.asarray(values, float)
    mean = float(x.mean())
    if x.size < 2:
        return mean, mean, mean
    half = float(stats.t.ppf(0.5 + confidence / 2, x.size - 1)) * standard_error(x)
    return mean, max(low, mean - half), min(high, mean + half)


def learning_task(args: tuple) -> tuple[list[dict], list[dict]]:
    """Every agent for ``trials`` trials on one sparse world (one family, N and seed).

    Returns ``(rows, curve)``: one row per agent, and one per agent and
    twentieth of the trials with its success rate.
    """
    family, n, seed, trials, max_steps, agents = args
    world = sparse_world(n, seed, pomdp=family == "POMDP")
    rows, curve = [], []
    block = max(1, trials // CURVE_POINTS)
    for label, name, gamma in agents:
        agent = make_agent(name, 4, seed, world.n_observations, gamma)
        rng = np.random.default_rng([seed, 1])
        t0 = time.perf_counter()
        results = [run_trial(world, agent, rng, max_steps) for _ in range(trials)]
        seconds = time.perf_counter() - t0
        outcomes = [o for o, _ in results]
        wins = [o == "reward" for o in outcomes]
        for end in range(block, trials + 1, block):
            curve.append(
                {
                    "family": family,
                    "n_states": n,
                    "seed": seed,
                    "agent": label,
                    "trial": end,
                    "success_rate": sum(wins[end - block : end]) / block,
                }
            )
        tail = outcomes[-max(1, trials // 5) :]
        success = tail.count("reward") / len(tail)
        mem = agent.memory()
        rows.append(
            {
                "family": family,
                "agent": label,
                "n_states": n,
                "seed": seed,
                "trials": trials,
                "success_rate": success,
                "penalty_rate": (tail.count("penalty") + tail.count("timeout")) / len(tail),
                "timeout_rate": tail.count("timeout") / len(tail),
                "trials_to_90": trials_to_90(wins, success),
                "steps": sum(s for _, s in results),
                "seconds": seconds,
                "entries": mem["entries"],
                "bytes": mem["bytes"],
                "traced_bytes": traced_bytes(agent),
            }
        )
    return rows, curve


def ps_minus_task(args: tuple) -> list[dict]:
    """Every agent on the §2.2 world; rates over the last half of the trials."""
    seed, trials, agents = args
    world = ps_minus_world()
    rows = []
    for label, name, gamma in agents:
        agent = make_agent(name, world.n_actions, seed, world.n_observations, gamma)
        rng = np.random.default_rng([seed, 3])
        outcomes = [run_trial(world, agent, rng, 50)[0] for _ in range(trials)]
        tail = outcomes[trials // 2 :]
        risky = agent.policy(world.start)[1]
        rows.append(
            {
                "agent": label,
                "seed": seed,
                "trials": trials,
                "success_rate": tail.count("reward") / len(tail),
                "penalty_rate": 1 - tail.count("reward") / len(tail),
                "p_risky_rule": risky,
            }
        )
    return rows


def memory_task(args: tuple) -> list[dict]:
    """The memory agents for ``3 M N^2`` steps on one dense world: one row per agent."""
    n, seed = args
    world = dense_world(n, seed)
    budget = 3 * world.n_actions * n * n
    rows = []
    for name in MEMORY_AGENTS:
        agent = make_agent(name, world.n_actions, seed, None)
        overhead = fixed_overhead(make_agent(name, world.n_actions, seed, None))
        rng = np.random.default_rng([seed, 2])
        steps = 0
        while steps < budget:
            steps += run_trial(world, agent, rng, 10 * n)[1]
        mem = agent.memory()
        traced = traced_bytes(agent)
        rows.append(
            {
                "agent": name,
                "n_states": n,
                "seed": seed,
                "steps": steps,
                "entries": mem["entries"],
                "bytes": mem["bytes"],
                "traced_bytes": traced,
                "overhead_bytes": overhead,
                "traced_net_bytes": traced - overhead,
                "transitions": sum(map(len, getattr(agent, "transitions", {}).values())) if name == "PARP" else "",
            }
        )
    return rows


def fit_exponent(ns: list[float], values: list[float]) -> float:
    """Slope of ``log(value)`` against ``log(n)`` by least squares."""
    return float(np.polyfit(np.log(ns), np.log(values), 1)[0])


def _average(rows: list[dict], keys: list[str], fields: list[str]) -> list[dict]:
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in keys), []).append(r)
    out = []
    for key, rs in groups.items():
        out.append(
            {**dict(zip(keys, key)), "seeds": len(rs), **{f: float(np.mean([float(r[f]) for r in rs])) for f in fields}}
        )
    return out


def fits(mem: list[dict], learn: list[dict] | None = None) -> dict:
    """Fitted exponents of bytes against N: per measure, ``{agent: exponent}``.

    ``dense`` (:meth:`~xol.Agent.memory`), ``dense_traced`` (tracemalloc),
    ``dense_traced_net`` (tracemalloc less :func:`fixed_overhead`),
    ``dense_larger_half`` and ``dense_traced_net_larger_half`` (the same on
    the larger half of the N, where fixed costs weigh least), over the
    seeds' means on the dense worlds; ``sparse`` (memory()) on the MDP learning worlds.
    """
    out: dict = {
        "dense": {},
        "dense_traced": {},
        "dense_traced_net": {},
        "dense_larger_half": {},
        "dense_traced_net_larger_half": {},
        "sparse": {},
    }
    avg = _average(mem, ["agent", "n_states"], ["bytes", "traced_bytes", "traced_net_bytes"])
    for name in MEMORY_AGENTS:
        rs = sorted((r for r in avg if r["agent"] == name), key=lambda r: float(r["n_states"]))
        if len(rs) < 2:
            continue
        ns = [float(r["n_states"]) for r in rs]
        for key, field in (
            ("dense", "bytes"),
            ("dense_traced", "traced_bytes"),
            ("dense_traced_net", "traced_net_bytes"),
        ):
            out[key][name] = fit_exponent(ns, [r[field] for r in rs])
        big = rs[len(rs) // 2 :] if len(rs) >= 4 else rs  # the larger half: fixed overheads fade
        big_ns = [float(r["n_states"]) for r in big]
        out["dense_larger_half"][name] = fit_exponent(big_ns, [r["bytes"] for r in big])
        out["dense_traced_net_larger_half"][name] = fit_exponent(big_ns, [r["traced_net_bytes"] for r in big])
    lavg = _average([r for r in learn or [] if r["family"] == "MDP"], ["agent", "n_states"], ["bytes"])
    for name in ("PARP", f"Improved PARP γ={DEFAULT_GAMMA:g}"):
        rs = [r for r in lavg if r["agent"] == name]
        if len(rs) >= 2:
            out["sparse"][name] = fit_exponent([float(r["n_states"]) for r in rs], [r["bytes"] for r in rs])
    return out


def _write_csv(path: Path, rows: list[dict]) -> None:
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 11, "axes.titlesize": 12, "axes.labelsize": 11, "legend.fontsize": 9})
    return plt


def _bands(rows: list[dict], x: str, y: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(xs, means, standard errors)`` of ``y`` over the rows (one per seed) at each ``x``."""
    xs = sorted({float(r[x]) for r in rows})
    ys = [[float(r[y]) for r in rows if float(r[x]) == v] for v in xs]
    return np.array(xs), np.array([np.mean(v) for v in ys]), np.array([standard_error(v) for v in ys])


def learning_figure(curves: list[dict]):
    """Success rate against trials: one panel per family (rows) and N (columns), one line per agent,
    each with a band of ±1 standard error over seeds."""
    plt = _pyplot()
    families = [f for f in FAMILIES if any(r["family"] == f for r in curves)]
    sizes = sorted({int(r["n_states"]) for r in curves})
    agents = list(dict.fromkeys(r["agent"] for r in curves))
    fig, axes = plt.subplots(
        len(families), len(sizes), figsize=(3.6 * len(sizes), 3.1 * len(families) + 0.8), sharey=True, squeeze=False
    )
    for i, family in enumerate(families):
        for j, n in enumerate(sizes):
            ax = axes[i][j]
            for k, name in enumerate(agents):
                rs = [r for r in curves if r["family"] == family and int(r["n_states"]) == n and r["agent"] == name]
                if not rs:
                    continue
                xs, mean, se = _bands(rs, "trial", "success_rate")
                (line,) = ax.plot(xs, mean, color=f"C{k}", label=name, linewidth=1.6)
                ax.fill_between(xs, mean - se, mean + se, color=line.get_color(), alpha=0.2, linewidth=0)
            ax.set_title(f"{family}, N = {n}")
            ax.set_ylim(-0.02, 1.02)
            ax.grid(alpha=0.3)
            if i == len(families) - 1:
                ax.set_xlabel("trial")
            if j == 0:
                ax.set_ylabel("success rate")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, frameon=False)
    fig.suptitle("Success rate against trials (band: ±1 standard error over seeds)")
    fig.tight_layout(rect=(0, 0.06 + 0.04 / len(families), 1, 1))
    return fig


def memory_figure(mem: list[dict], exponents: dict):
    """Bytes against N on log-log axes, by memory() and by tracemalloc less the fixed overhead; one line
    per learner with a band of ±1 standard error over seeds and its fitted exponent printed."""
    plt = _pyplot()
    panels = (
        ("bytes", "dense", "agent's own accounting, memory()"),
        ("traced_net_bytes", "dense_traced_net", "tracemalloc less fixed overhead"),
    )
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), sharey=True)
    for ax, (field, key, title) in zip(axes, panels):
        for k, name in enumerate(MEMORY_AGENTS):
            rs = [r for r in mem if r["agent"] == name]
            if not rs:
                continue
            xs, mean, se = _bands(rs, "n_states", field)
            slope = exponents[key].get(name, float("nan"))
            (line,) = ax.loglog(xs, mean, marker="osd"[k], color=f"C{k}", label=f"{name}: exponent {slope:.2f}")
            ax.fill_between(
                xs, np.maximum(mean - se, mean * 0.5), mean + se, color=line.get_color(), alpha=0.25, linewidth=0
            )
        ax.set_xlabel("N (states)")
        ax.set_title(title)
        ax.grid(alpha=0.3, which="both")
        ax.legend(loc="upper left", title="fitted exponent of bytes in N", fontsize=10)
    axes[0].set_ylabel("bytes")
    fig.suptitle(
        "Memory on dense worlds after 3MN² steps: PARP O(MN²) against Improved PARP O(MN)\n"
        "(band: ±1 standard error over seeds)"
    )
    fig.tight_layout()
    return fig


def _save(fig, path: Path) -> None:
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=100)
    plt.close(fig)


def success_table(learn: list[dict]) -> list[dict]:
    """Success rate over the last fifth, mean and 95 % interval over seeds, per family, N and agent."""
    out = []
    keys = list(dict.fromkeys((r["family"], int(r["n_states"]), r["agent"]) for r in learn))
    for family, n, agent in sorted(keys, key=lambda k: (FAMILIES.index(k[0]), k[1])):
        vals = [
            float(r["success_rate"])
            for r in learn
            if (r["family"], int(r["n_states"]), r["agent"]) == (family, n, agent)
        ]
        mean, low, high = interval(vals)
        out.append(
            {
                "family": family,
                "n_states": n,
                "agent": agent,
                "seeds": len(vals),
                "success_rate": mean,
                "low": low,
                "high": high,
            }
        )
    return out


def report(
    learn: list[dict], mem: list[dict], ps_rows: list[dict], exponents: dict, config: dict, seconds: float | None = None
) -> str:
    """``report.md``: the fitted exponents and the success rates with their 95 % intervals, from the rows."""
    lines = ["# xol compare", ""]
    lines += [f"Configuration: `{json.dumps(config, ensure_ascii=False)}`", ""]
    if seconds is not None:
        lines += [f"Wall time: {seconds:.0f} s.", ""]
    lines += [
        "## Memory: fitted exponents of bytes against N",
        "",
        "Dense worlds (branching N, M = 2), 3MN² steps, N = "
        f"{', '.join(str(n) for n in sorted({int(r['n_states']) for r in mem}))}, "
        f"{len({r['seed'] for r in mem})} seeds; least squares on log-log over the seeds' means.  "
        "*tracemalloc, net* is the traced size less the fixed overhead: the traced size of a "
        "just-constructed learner with its tables emptied (generator, configuration, object), "
        "measured in the same run.",
        "",
        "| learner | memory() | tracemalloc, net | tracemalloc, raw | memory(), larger half | "
        "tracemalloc net, larger half | fixed overhead (bytes) |",
        "|---|---|---|---|---|---|---|",
    ]
    for name in MEMORY_AGENTS:
        if name in exponents["dense"]:
            over = np.mean([float(r["overhead_bytes"]) for r in mem if r["agent"] == name])
            cells = [
                exponents[k][name]
                for k in (
                    "dense",
                    "dense_traced_net",
                    "dense_traced",
                    "dense_larger_half",
                    "dense_traced_net_larger_half",
                )
            ]
            lines.append(f"| {name} | " + " | ".join(f"{v:.2f}" for v in cells) + f" | {over:.0f} |")
    lines += [
        "",
        "![Memory against N](memory.png)",
        "",
        "## Success rate over the last fifth of the trials (mean, 95 % interval over seeds)",
        "",
        "| world | N | agent | seeds | success | 95 % interval |",
        "|---|---|---|---|---|---|",
    ]
    for r in success_table(learn):
        lines.append(
            f"| {r['family']} | {r['n_states']} | {r['agent']} | {r['seeds']} | {r['success_rate']:.2f} | "
            f"{r['low']:.2f}–{r['high']:.2f} |"
        )
    lines += ["", "![Success rate against trials](learning.png)", ""]
    if ps_rows:
        lines += [
            "## The §2.2 world (10 % risk now, or 90 % after a chain of 6)",
            "",
            "| agent | success | penalty | P(risky rule at x) |",
            "|---|---|---|---|",
        ]
        order = list(dict.fromkeys(r["agent"] for r in ps_rows))
        for r in sorted(
            _average(ps_rows, ["agent"], ["success_rate", "penalty_rate", "p_risky_rule"]),
            key=lambda r: order.index(r["agent"]),
        ):
            lines.append(
                f"| {r['agent']} | {r['success_rate']:.2f} | {r['penalty_rate']:.2f} | {r['p_risky_rule']:.2f} |"
            )
    return "\n".join(lines) + "\n"


def _run(fn, tasks: list, jobs: int, desc: str) -> list:
    from tqdm import tqdm

    if jobs <= 1:
        return [fn(t) for t in tqdm(tasks, desc=desc, unit="task")]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        return list(tqdm(pool.map(fn, tasks), total=len(tasks), desc=desc, unit="task"))


def _numbers(text: str) -> list[float]:
    return [float(x) for x in text.split(",")]


def _check_arguments(names: list[str], gammas: list[float], cfg: dict) -> str | None:
    """The first problem with the arguments, as one line, or None."""
    known = known_agents()
    unknown = [x for x in names if x not in known]
    if unknown or not names:
        return f"unknown agents {unknown}; known: {', '.join(known)}"
    for entry in (known[x] for x in names):
        for g in gammas if entry.takes_gamma else ():
            try:
                entry.config(gamma=g)  # the learner's configuration decides (PL-4 for Improved PARP)
            except xol.SpecError as e:
                return str(e)
    for key, low in (("sizes", 3), ("memory_sizes", 3)):
        bad = [n for n in cfg[key] if n < low]
        if bad or not cfg[key]:
            return f"--{key.replace('_', '-')}: a world needs at least {low} states (WLD-1), got {cfg[key]}"
    for key in ("seeds", "memory_seeds", "trials", "max_steps"):
        if cfg[key] < 1:
            return f"--{key.replace('_', '-')} must be at least 1, got {cfg[key]}"
    return None


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``xol compare``; returns the exit status."""
    from xol.cli import whole  # CLI-1: bad numbers refused at parse time

    p = argparse.ArgumentParser(prog="xol compare", description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="a run of seconds (for tests)")
    p.add_argument("--out", default="results/compare", help="output folder (default results/compare)")
    p.add_argument("--sizes", type=lambda s: [int(x) for x in s.split(",")], help="N of the learning worlds")
    p.add_argument("--memory-sizes", type=lambda s: [int(x) for x in s.split(",")], help="N of the dense worlds")
    p.add_argument("--seeds", type=whole(1), help="seeds per learning world")
    p.add_argument("--memory-seeds", type=whole(1), help="seeds per dense world")
    p.add_argument("--trials", type=whole(1), help="trials per agent and world")
    p.add_argument("--max-steps", type=whole(1), help="steps before a trial times out (a penalty)")
    p.add_argument(
        "--gammas",
        type=_numbers,
        default=[0.0, DEFAULT_GAMMA],
        help=f"Improved PARP's cuts, one run each (default 0,{DEFAULT_GAMMA:g})",
    )
    p.add_argument(
        "--agents",
        default=",".join(DEFAULT_AGENTS),
        help="comma-separated subset of: " + ", ".join(known_agents()) + f" (default {','.join(DEFAULT_AGENTS)})",
    )
    p.add_argument("--jobs", type=whole(1), default=min(2, os.cpu_count() or 1), help="worker processes")
    a = p.parse_args(argv)
    cfg = dict(PRESETS["quick" if a.quick else "default"])
    for k in ("sizes", "memory_sizes", "seeds", "memory_seeds", "trials", "max_steps"):
        if getattr(a, k) is not None:
            cfg[k] = getattr(a, k)
    names = [x.strip() for x in a.agents.split(",") if x.strip()]
    problem = _check_arguments(names, a.gammas, cfg)
    if problem:
        print(f"xol compare: {problem}", file=sys.stderr)  # one line, exit status 2
        return 2
    agents = agent_names(names, a.gammas)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()

    tasks = [
        (f, n, s, cfg["trials"], cfg["max_steps"], agents)
        for f in FAMILIES
        for n in cfg["sizes"]
        for s in range(cfg["seeds"])
    ]
    tasks.sort(key=lambda t: -t[1])  # the big worlds first, for the pool
    results = _run(learning_task, tasks, a.jobs, "learning")
    learn = [r for rows, _ in results for r in rows]
    curves = [r for _, curve in results for r in curve]
    ps_rows = [
        r
        for rows in _run(
            ps_minus_task, [(s, cfg["ps_minus_trials"], agents) for s in range(cfg["seeds"])], a.jobs, "§2.2 world"
        )
        for r in rows
    ]
    mtasks = [(n, s) for n in sorted(cfg["memory_sizes"], reverse=True) for s in range(cfg["memory_seeds"])]
    mem = sorted(
        (r for rows in _run(memory_task, mtasks, a.jobs, "memory") for r in rows),
        key=lambda r: (MEMORY_AGENTS.index(r["agent"]), r["n_states"], r["seed"]),
    )

    fields = [
        "success_rate",
        "penalty_rate",
        "timeout_rate",
        "trials_to_90",
        "entries",
        "bytes",
        "traced_bytes",
        "steps",
        "seconds",
    ]
    order = {label: i for i, (label, _, _) in enumerate(agents)}
    learn.sort(key=lambda r: (FAMILIES.index(r["family"]), r["n_states"], order[r["agent"]], r["seed"]))
    summary = _average(learn, ["family", "n_states", "agent"], fields)
    exponents = fits(mem, learn)
    config = {**cfg, "gammas": a.gammas, "agents": [label for label, _, _ in agents]}
    _write_csv(out / "learning.csv", learn)
    _write_csv(out / "curves.csv", curves)
    _write_csv(out / "summary.csv", summary)
    _write_csv(out / "memory.csv", mem)
    _write_csv(out / "ps_minus.csv", ps_rows)
    (out / "fits.json").write_text(json.dumps({"config": config, "exponents": exponents}, indent=1) + "\n")
    _save(learning_figure(curves), out / "learning.png")
    _save(memory_figure(mem, exponents), out / "memory.png")
    seconds = time.perf_counter() - t0
    text = report(learn, mem, ps_rows, exponents, config, seconds)
    (out / "report.md").write_text(text)
    print(text)
    print(f"wrote {out}/ in {seconds:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
