"""Which learner when: every learner on every toy-text task of Gymnasium and two generated worlds, measured.

The experiment behind the how-to page *Which learner when*
(``docs/howto/which-learner.md``).  Each learner of :data:`LEARNERS` is
trained on each task of :data:`TASKS` for the task's number of episodes,
once per seed, and each run is written to a file of its own under
:data:`RUNS` (``<task>/<learner>-seed<k>.json``), so an interrupted
experiment goes on where it stopped.  :func:`summarize` then reads the
committed runs and gives, per task and learner:

*final success*
    the fraction of the last fifth of the episodes that ended in the
    reward, mean over seeds with a 95 % Student-t interval
    (:func:`xol.sim.compare.interval`);
*episodes to the level*
    the task's *level* is halfway from the random agent's final success to
    the best learner's (:func:`task_level`); a run reaches it at the first
    episode where the success over a sliding window of
    :func:`window_of` episodes is at least the level, counted to the end of
    that window (:func:`episodes_to_level`).  Reported: the median over the
    seeds that reached it, and how many did.

Tasks.  The Gymnasium tasks run through the documented loop,
:func:`xol.sim.gym.make_agent` and :func:`xol.sim.gym.train`, with the
presets' outcomes (GYM-7): FrozenLake's hole and CliffWalking's cliff are
penalties (the cliff does not end Gymnasium's episode: it sends the agent
back to the start, and the penalty ends the agent's episode there, GYM-4),
Taxi's illegal moves and Blackjack's losses are penalties, and a time limit
is discarded (W-2).  Blackjack fits a discrete learner (a ``Tuple`` of
``Discrete``, 704 observations, 2 actions); its success is the win rate.
The generated worlds are the MDPs of ``sparse_world`` in :mod:`xol.sim.compare` (a
new world per seed), run with :func:`xol.sim.worlds.run_trial` as
``xol compare`` runs them: a trial of more than :data:`WORLD_MAX_STEPS`
steps ends in a timeout penalty.

Run ``python -m xol.sim.which_learner run`` (about 30 CPU-minutes for the
ten seeds; ``--tasks``, ``--learners``, ``--seeds`` choose a part), then
``python -m xol.sim.which_learner report`` to write the table, the summary
and the figure into :data:`REPORT` from the runs.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from statistics import median
from typing import Any

import numpy as np

import xol
from xol.sim.compare import _pyplot, _write_csv, interval, sparse_world
from xol.sim.gym import make, make_agent, train
from xol.sim.worlds import run_trial

__all__ = [
    "Task",
    "TASKS",
    "LEARNERS",
    "RUNS",
    "pack",
    "unpack",
    "REPORT",
    "WORLD_MAX_STEPS",
    "run",
    "run_all",
    "load_runs",
    "window_of",
    "episodes_to_level",
    "task_level",
    "summarize",
    "table",
    "figure",
    "main",
]

#: Where each run is kept, one JSON file per task, learner and seed.
RUNS = Path(__file__).resolve().parent / "which_learner_results" / "runs"
#: Where :func:`main` ``report`` writes ``table.md``, ``summary.csv`` and ``which-learner.png``.
REPORT = Path(__file__).resolve().parents[1] / "docs" / "_static" / "which-learner"
#: The step limit of a trial in a generated world (a timeout penalty after it), as ``xol compare``'s default.
WORLD_MAX_STEPS = 200
#: The final success is measured over this last fraction of the episodes.
FINAL_FRACTION = 0.2


@dataclass(frozen=True)
class Task:
    """One task of the table.

    Attributes
    ----------
    title : str
        Its name in the table.
    episodes : int
        Environment episodes (trials, in a generated world) per run.
    env_id : str or None
        A preset id of :data:`xol.sim.gym.PRESETS`, None for a generated world.
    kwargs : dict
        Given to :func:`xol.sim.gym.make`.
    world_states : int or None
        N of the generated world (``sparse_world`` of :mod:`xol.sim.compare`).
    stochastic : bool
        Whether a rule's successor is drawn at random.
    """

    title: str
    episodes: int
    env_id: str | None = None
    kwargs: dict = field(default_factory=dict)
    world_states: int | None = None
    stochastic: bool = False


#: task key -> task, in the order of the table (episodes chosen so the best learner levels off).
TASKS: dict[str, Task] = {
    "frozenlake4": Task("FrozenLake 4×4", 500, "FrozenLake-v1", {"is_slippery": False}),
    "frozenlake4-slippery": Task("FrozenLake 4×4 slippery", 2000, "FrozenLake-v1", {"is_slippery": True}, None, True),
    "frozenlake8": Task("FrozenLake 8×8", 1000, "FrozenLake8x8-v1", {"is_slippery": False}),
    "frozenlake8-slippery": Task(
        "FrozenLake 8×8 slippery", 3000, "FrozenLake8x8-v1", {"is_slippery": True}, None, True
    ),
    "cliffwalking": Task("CliffWalking (cliff a penalty)", 500, "CliffWalking-v1"),
    "cliffwalking-slippery": Task(
        "CliffWalking slippery (cliff a penalty)", 2000, "CliffWalkingSlippery-v1", {}, None, True
    ),
    "taxi": Task("Taxi-v4", 2000, "Taxi-v4"),
    "blackjack": Task("Blackjack (win rate)", 10000, "Blackjack-v1", {}, None, True),
    "world-100": Task("generated world, N = 100", 600, world_states=100, stochastic=True),
    "world-1000": Task("generated world, N = 1000", 600, world_states=1000, stochastic=True),
}

#: learner key -> (label, registry key, configuration): Improved PARP at the paper's γ and at 0.5, each
#: under the §2.1 mark and Fig. 2 as written (I-3); PAPS and PARP under §2.1; Q-learning; random.
LEARNERS: dict[str, tuple[str, str, dict[str, Any]]] = {
    "iparp-0.8": (f"Improved PARP γ={xol.PAPER_GAMMA:g}", "improved_parp", {"gamma": xol.PAPER_GAMMA}),
    "iparp-0.8-fig2": (
        f"Improved PARP γ={xol.PAPER_GAMMA:g}, fig2-literal",
        "improved_parp",
        {"gamma": xol.PAPER_GAMMA, "mark": "fig2-literal"},
    ),
    "iparp-0.5": ("Improved PARP γ=0.5", "improved_parp", {"gamma": 0.5}),
    "iparp-0.5-fig2": ("Improved PARP γ=0.5, fig2-literal", "improved_parp", {"gamma": 0.5, "mark": "fig2-literal"}),
    "paps": ("PAPS", "paps", {}),
    "parp": ("PARP", "parp", {}),
    "q": ("Q-learning", "q_learning", {}),
    "random": ("random", "random", {}),
}


def run(task_key: str, learner_key: str, seed: int, episodes: int | None = None) -> dict:
    """One learner on one task with one seed (the agent's, the environment's and the world's).

    Returns the run's record: its per-episode successes (``wins``, in
    :func:`pack`'s hex), final success and penalties, steps, CPU seconds
    and the agent's memory (:meth:`xol.Agent.memory`).
    """
    task, (_, key, config) = TASKS[task_key], LEARNERS[learner_key]
    n = task.episodes if episodes is None else episodes
    t0 = time.process_time()
    if task.env_id is not None:
        env = make(task.env_id, **task.kwargs)
        agent = make_agent(env, xol.LEARNERS[key].cls, seed=seed, **config)
        log = train(agent, env, n, seed=seed, progress=False)
        env.close()
        wins = [o == "reward" for o in log.outcomes]
        penalties, steps = log.penalties, log.steps
    else:
        assert task.world_states is not None
        world = sparse_world(task.world_states, seed)
        agent = xol.make_learner(key, world.n_actions, seed=seed, observations=world.n_observations, **config)
        rng = np.random.default_rng([seed, 1])
        trials = [run_trial(world, agent, rng, WORLD_MAX_STEPS) for _ in range(n)]
        wins = [o == "reward" for o, _ in trials]
        penalties, steps = [int(o != "reward") for o, _ in trials], [s for _, s in trials]
    tail = max(1, round(n * FINAL_FRACTION))
    return {
        "task": task_key,
        "learner": learner_key,
        "seed": seed,
        "episodes": n,
        "final_success": float(np.mean(wins[-tail:])),
        "final_penalties": float(np.mean(penalties[-tail:])),
        "steps": int(sum(steps)),
        "cpu_seconds": round(time.process_time() - t0, 3),
        "bytes": int(agent.memory()["bytes"]),
        "wins": pack(wins),
    }


def pack(wins) -> str:
    """Per-episode successes as hex, eight episodes a byte, the first the high bit; :func:`unpack` reads it.

    >>> pack([1, 0, 0, 0, 0, 0, 0, 1, 1]), unpack("8180", 9).tolist()
    ('8180', [1, 0, 0, 0, 0, 0, 0, 1, 1])
    """
    return np.packbits(np.asarray(wins, dtype=np.uint8)).tobytes().hex()


def unpack(text: str, episodes: int) -> np.ndarray:
    """The first ``episodes`` successes of :func:`pack`'s hex, as an array of 0 and 1."""
    return np.unpackbits(np.frombuffer(bytes.fromhex(text), np.uint8))[:episodes]


def _path(runs: Path, task_key: str, learner_key: str, seed: int) -> Path:
    return runs / task_key / f"{learner_key}-seed{seed}.json"


def run_all(tasks, learners, seeds, runs: Path = RUNS, echo=print, episodes: int | None = None) -> float:
    """Run every missing (task, learner, seed) and write each as soon as it ends; the CPU seconds spent.

    A run whose file exists is skipped, so the experiment resumes; a file
    is written whole or not at all (a temporary file renamed over it).
    ``episodes`` overrides every task's own count (for tests).
    """
    spent = 0.0
    for t in tasks:
        for lk in learners:
            for s in seeds:
                path = _path(runs, t, lk, s)
                if path.exists():
                    continue
                rec = run(t, lk, s, episodes)
                path.parent.mkdir(parents=True, exist_ok=True)
                tmp = path.with_suffix(".tmp")
                tmp.write_text(json.dumps(rec) + "\n")
                os.replace(tmp, path)
                spent += rec["cpu_seconds"]
                echo(f"{t} {lk} seed {s}: final {rec['final_success']:.2f} ({rec['cpu_seconds']:.1f} s)")
    return spent


def load_runs(runs: Path = RUNS) -> list[dict]:
    """Every run record under ``runs``, in the order of :data:`TASKS`, :data:`LEARNERS` and seed."""
    recs = [json.loads(p.read_text()) for p in runs.glob("*/*.json")]
    order_t, order_l = list(TASKS), list(LEARNERS)
    known = [r for r in recs if r["task"] in TASKS and r["learner"] in LEARNERS]
    return sorted(known, key=lambda r: (order_t.index(r["task"]), order_l.index(r["learner"]), r["seed"]))


def window_of(episodes: int) -> int:
    """The sliding window of :func:`episodes_to_level`: a fortieth of the run, at least 20 episodes.

    >>> window_of(500), window_of(3000), window_of(10000)
    (20, 75, 250)
    """
    return max(20, episodes // 40)


def episodes_to_level(wins, level: float, window: int) -> int | None:
    """Episodes until the success over ``window`` consecutive episodes first reaches ``level``; None if never.

    The count runs to the end of the first such window (within 1e-9, against
    rounding of the mean).

    >>> episodes_to_level([0, 0, 0, 0, 1, 1, 1, 1, 1, 1], 0.5, 4)
    6
    >>> episodes_to_level([0, 0, 0, 1], 0.5, 4) is None
    True
    """
    x = np.asarray(wins, float)
    if x.size < window:
        return None
    running = np.convolve(x, np.ones(window) / window, mode="valid")
    hit = np.nonzero(running >= level - 1e-9)[0]
    return int(hit[0]) + window if hit.size else None


def task_level(finals: dict[str, float]) -> float | None:
    """The level of a task: halfway from the random agent's mean final success to the best learner's.

    ``finals`` maps each learner key to its mean final success.  None when
    no learner beats random by at least 0.02 (no level worth reaching).

    >>> task_level({"random": 0.0, "q": 0.8, "paps": 0.4})
    0.4
    >>> task_level({"random": 0.3, "q": 0.31}) is None
    True
    """
    base = finals.get("random", 0.0)
    best = max(finals.values())
    if best < base + 0.02:
        return None
    return base + (best - base) / 2


def summarize(records: list[dict]) -> list[dict]:
    """One row per task and learner: seeds, final success with its 95 % interval, the level, episodes to it."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in records:
        groups.setdefault((r["task"], r["learner"]), []).append(r)
    rows = []
    for t in TASKS:
        mine = {lk: g for (tk, lk), g in groups.items() if tk == t}
        if not mine:
            continue
        finals = {lk: float(np.mean([r["final_success"] for r in g])) for lk, g in mine.items()}
        level = task_level(finals)
        for lk in (k for k in LEARNERS if k in mine):
            g = mine[lk]
            mean, low, high = interval([r["final_success"] for r in g])
            reached = (
                []
                if level is None
                else [episodes_to_level(unpack(r["wins"], r["episodes"]), level, window_of(r["episodes"])) for r in g]
            )
            hits = [e for e in reached if e is not None]
            rows.append(
                {
                    "task": t,
                    "learner": lk,
                    "seeds": len(g),
                    "episodes": g[0]["episodes"],
                    "final_success": mean,
                    "low": low,
                    "high": high,
                    "final_penalties": float(np.mean([r["final_penalties"] for r in g])),
                    "level": level,
                    "reached": len(hits),
                    "median_episodes": median(hits) if hits else None,
                    "best": finals[lk] == max(finals.values()),
                    "cpu_seconds": float(sum(r["cpu_seconds"] for r in g)),
                    "bytes": float(np.mean([r["bytes"] for r in g])),
                }
            )
    return rows


def table(rows: list[dict]) -> str:
    """The Markdown table of :func:`summarize`'s rows: the best final success of each task in bold."""
    lines = [
        "| task | learner | final success (95 % interval) | level | episodes to level: median "
        "(seeds reached) | penalties per episode, final |",
        "|---|---|---|---|---|---|",
    ]
    last = None
    seeds = {t: max(r["seeds"] for r in rows if r["task"] == t) for t in {r["task"] for r in rows}}
    for r in rows:
        task = TASKS[r["task"]]
        cell = "" if r["task"] == last else f"{task.title} ({task.episodes} episodes, {seeds[r['task']]} seeds)"
        last = r["task"]
        success = f"{r['final_success']:.2f} ({r['low']:.2f}–{r['high']:.2f})"
        if r["best"]:
            success = f"**{success}**"
        level = "—" if r["level"] is None else f"{r['level']:.2f}"
        if r["level"] is None:
            reach = "—"
        elif r["median_episodes"] is None:
            reach = f"never (0/{r['seeds']})"
        else:
            reach = f"{r['median_episodes']:g} ({r['reached']}/{r['seeds']})"
        lines.append(
            f"| {cell} | {LEARNERS[r['learner']][0]} | {success} | {level} | {reach} | {r['final_penalties']:.2f} |"
        )
    return "\n".join(lines) + "\n"


def figure(rows: list[dict]):
    """A heat map of the mean final success, tasks down and learners across, each cell annotated."""
    plt = _pyplot()
    tasks = [t for t in TASKS if any(r["task"] == t for r in rows)]
    learners = [lk for lk in LEARNERS if any(r["learner"] == lk for r in rows)]
    grid = np.full((len(tasks), len(learners)), np.nan)
    for r in rows:
        grid[tasks.index(r["task"]), learners.index(r["learner"])] = r["final_success"]
    fig, ax = plt.subplots(figsize=(11, 0.55 * len(tasks) + 2.2))
    ax.imshow(grid, cmap="viridis", vmin=0, vmax=1, aspect="auto")
    for i in range(len(tasks)):
        for j in range(len(learners)):
            if not np.isnan(grid[i, j]):
                ax.text(j, i, f"{grid[i, j]:.2f}", ha="center", va="center", color="w" if grid[i, j] < 0.6 else "k")
    ax.set_yticks(range(len(tasks)), [TASKS[t].title for t in tasks])
    labels = [LEARNERS[lk][0].replace(", ", ",\n") for lk in learners]
    ax.set_xticks(range(len(learners)), labels, rotation=30, ha="right")
    ax.tick_params(axis="x", labelsize=8)
    ax.set_title("Final success (last fifth of the episodes), mean over seeds")
    fig.tight_layout()
    return fig


def main(argv: list[str] | None = None) -> int:
    """``python -m xol.sim.which_learner run|report``; returns the exit status."""
    p = argparse.ArgumentParser(prog="python -m xol.sim.which_learner", description=__doc__.split("\n\n")[0])
    p.add_argument("command", choices=["run", "report"])
    p.add_argument("--tasks", nargs="*", default=list(TASKS), choices=list(TASKS))
    p.add_argument("--learners", nargs="*", default=list(LEARNERS), choices=list(LEARNERS))
    p.add_argument("--seeds", type=int, default=10, help="seeds 0 .. SEEDS-1 (default 10)")
    p.add_argument("--runs", type=Path, default=RUNS, help="the folder of the runs")
    p.add_argument("--out", type=Path, default=REPORT, help="where report writes (default docs/_static/which-learner)")
    a = p.parse_args(argv)
    if a.command == "run":
        spent = run_all(a.tasks, a.learners, range(a.seeds), a.runs, echo=lambda s: print(s, flush=True))
        print(f"{spent:.0f} s of CPU in the runs")
        return 0
    rows = summarize(load_runs(a.runs))
    if not rows:
        print(f"no runs under {a.runs}", file=sys.stderr)
        return 1
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "table.md").write_text(table(rows))
    _write_csv(a.out / "summary.csv", rows)
    fig = figure(rows)
    fig.savefig(a.out / "which-learner.png", dpi=100)
    total = sum(r["cpu_seconds"] for r in rows)
    print(f"{len(rows)} rows from {sum(r['seeds'] for r in rows)} runs ({total / 60:.1f} CPU-minutes) -> {a.out}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
