"""The keepaway experiment: episode duration against simulated hours of training, per learner and seed (KEEP-18).

One *job* is one arm (a fixed policy or a learner, :data:`ARMS`) trained on
one seed for ``hours`` simulated hours of 3 vs 2 keepaway; it writes one JSON
file, ``<arm>-s<seed>.json``, atomically, when it ends.  A run skips every
job whose file is already there for the same hours and task, so a stopped run
resumes by running it again (a job cut short starts over).  The report reads
the files: the mean duration over a sliding window of the last 1000
episodes, at each simulated hour, across seeds with a 95 % t interval.

The question, stated before any run (:data:`QUESTION`): does Improved PARP
reach the hand-coded policy's duration sooner than Sarsa, and how far does
it get?  The check is the published ordering (SSK05): always hold ≈ random
< hand-coded < learned, and Sarsa's curve rising severalfold over tens of
simulated hours.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from xol.errors import ConfigError, SpecError

from .checks import checks_markdown
from .config import KeepawayConfig
from .game import Game
from .keepers import FixedKeeper, SarsaKeeper, XolKeeper

__all__ = [
    "QUESTION",
    "ARMS",
    "PRESETS",
    "Preset",
    "run_job",
    "run",
    "job_path",
    "load_jobs",
    "window_means",
    "summarise",
    "report_markdown",
]

#: The XoL question of the experiment, stated before the run (issue 32).
QUESTION = "Does Improved PARP reach the hand-coded policy's duration sooner than Sarsa, and how far does it get?"
#: Episodes of the sliding window (SSK05's curves).
WINDOW = 1000
#: Format of a job file.
VERSION = 1

#: Improved PARP's penalty kinds, in order of importance: the two ways an episode ends.
_KINDS = ("taken", "out")

#: Arm name -> (what it is, builder ``(config, rng) -> decider``).
ARMS: dict[str, tuple[str, Callable[[KeepawayConfig, np.random.Generator], Any]]] = {
    "hold": ("always hold (KEEP-11)", lambda c, r: FixedKeeper("hold", c, r)),
    "random": ("random (KEEP-11)", lambda c, r: FixedKeeper("random", c, r)),
    "hand": ("hand-coded (KEEP-11)", lambda c, r: FixedKeeper("hand", c, r)),
    "sarsa": ("SMDP Sarsa on tile coding (KEEP-14)", lambda c, r: SarsaKeeper(c, r)),
    "improved_parp": (
        "Improved PARP, mapping pass, kinds taken and out",
        lambda c, r: XolKeeper("improved_parp", c, r, mapping="pass", kinds=_KINDS),
    ),
    "improved_parp_survive": (
        "Improved PARP, mapping survive (4 s), kinds taken and out",
        lambda c, r: XolKeeper("improved_parp", c, r, mapping="survive", kinds=_KINDS),
    ),
    "paps": ("PAPS, mapping pass", lambda c, r: XolKeeper("paps", c, r, mapping="pass")),
    "q_learning": (
        "Q-learning (epsilon 0.01), mapping pass",
        lambda c, r: XolKeeper("q_learning", c, r, mapping="pass", epsilon=0.01),
    ),
}


@dataclass(frozen=True)
class Preset:
    """A named experiment: arms, seeds and simulated hours per job."""

    arms: tuple[str, ...]
    #: Seeds per arm, ``0 .. seeds - 1``.
    seeds: int
    #: Simulated hours of training per job.
    hours: float


#: The experiment's presets (KEEP-18): a pilot, and the full run the issue asks for.
PRESETS = {
    "pilot": Preset(tuple(ARMS), 2, 3.0),
    "full": Preset(tuple(ARMS), 10, 30.0),
}


def job_path(out: Path, arm: str, seed: int) -> Path:
    """The file of one job."""
    return Path(out) / f"{arm}-s{seed}.json"


def _streams(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """The env's and the decider's generators of a seed, the same env stream for every arm."""
    env, agent = np.random.SeedSequence([32, seed]).spawn(2)
    return np.random.default_rng(env), np.random.default_rng(agent)


def run_job(
    arm: str, seed: int, hours: float, config: KeepawayConfig | None = None, *, wrap: Callable | None = None
) -> dict:
    """Train ``arm`` on ``seed`` for ``hours`` simulated hours; the job's record (KEEP-18).

    Episodes are played until their durations add up to ``hours``; the last
    episode is played to its end.  The record has every episode's cycles and
    outcome (``"t"`` taken, ``"o"`` out, as one string), the decisions, the
    CPU seconds, and for an XoL learner the XoL episodes' outcomes.
    ``wrap``, None unless a diagnostic asks (:mod:`xol.sim.keepaway.diagnose`,
    KEEP-19), is given the arm's decider and returns the one that plays.
    """
    if arm not in ARMS:
        raise ConfigError("KEEP-18", f"an arm is one of {sorted(ARMS)}", arm)
    cfg = config if config is not None else KeepawayConfig()
    env_rng, agent_rng = _streams(seed)
    decider = ARMS[arm][1](cfg, agent_rng)
    if wrap is not None:
        decider = wrap(decider)
    game = Game(cfg)
    limit = round(hours * 3600 / cfg.cycle)
    cycles: list[int] = []
    outcomes: list[str] = []
    total = decisions = 0
    start = time.process_time()
    while total < limit:
        game.reset(env_rng)
        while game.outcome is None:
            state, _ = game.state()
            assert game.holder is not None
            game.advance(decider.decide(state, game.holder, game.cycles * cfg.cycle))
            decisions += 1
        decider.end(game.outcome, game.cycles * cfg.cycle)
        cycles.append(game.cycles)
        outcomes.append(game.outcome[0])
        total += game.cycles
    record = {
        "version": VERSION,
        "question": QUESTION,
        "arm": arm,
        "what": ARMS[arm][0],
        "seed": seed,
        "hours": hours,
        "task": f"{cfg.n_keepers}v{cfg.n_takers}",
        "cycle": cfg.cycle,
        "episodes": len(cycles),
        "decisions": decisions,
        "cpu_seconds": round(time.process_time() - start, 3),
        "cycles": cycles,
        "outcomes": "".join(outcomes),
    }
    if isinstance(decider, XolKeeper):
        record["xol_outcomes"] = dict(decider.outcomes)
    return record


def _write(path: Path, record: dict) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(record, separators=(",", ":")) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def _done(path: Path, hours: float, task: str) -> bool:
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return record.get("version") == VERSION and record.get("hours") == hours and record.get("task") == task


def _job(args: tuple[str, int, float, str]) -> str:
    arm, seed, hours, out = args
    path = job_path(Path(out), arm, seed)
    _write(path, run_job(arm, seed, hours))
    return str(path)


def run(
    out: Path,
    arms: Iterable[str],
    seeds: Iterable[int],
    hours: float,
    workers: int = 1,
    log: Callable[[str], None] = print,
) -> list[Path]:
    """Run every (arm, seed) job that has no file yet in ``out``; resumable (KEEP-18).

    ``workers > 1`` runs jobs in a local process pool.  Returns the files of
    the jobs run now.
    """
    arms = list(arms)
    for arm in arms:
        if arm not in ARMS:
            raise ConfigError("KEEP-18", f"an arm is one of {sorted(ARMS)}", arm)
    if not (isinstance(hours, (int, float)) and math.isfinite(hours) and hours > 0):
        raise ConfigError("KEEP-18", "hours must be a finite positive number", hours)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    task = f"{KeepawayConfig().n_keepers}v{KeepawayConfig().n_takers}"
    todo = [
        (arm, seed, float(hours), str(out))
        for seed in seeds
        for arm in arms
        if not _done(job_path(out, arm, seed), float(hours), task)
    ]
    log(f"{len(todo)} job(s) to run in {out}")
    done: list[Path] = []
    if workers <= 1:
        for args in todo:
            done.append(Path(_job(args)))
            log(f"done {done[-1].name}")
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            for path in pool.map(_job, todo):
                done.append(Path(path))
                log(f"done {Path(path).name}")
    return done


def load_jobs(out: Path) -> dict[str, dict[int, dict]]:
    """Every job file of ``out``: ``{arm: {seed: record}}``.

    Raises
    ------
    SpecError
        ``KEEP-18`` naming a file that is not a job record of this version.
    """
    jobs: dict[str, dict[int, dict]] = {}
    for path in sorted(Path(out).glob("*-s*.json")):
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
            arm, seed = record["arm"], int(record["seed"])
            if record["version"] != VERSION:
                raise ValueError(record["version"])
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise SpecError("KEEP-18", f"not a keepaway job file ({exc})", str(path)) from None
        jobs.setdefault(arm, {})[seed] = record
    return jobs


def window_means(record: dict, window: int = WINDOW) -> tuple[np.ndarray, np.ndarray]:
    """``(hours, means)``: at the end of every episode, the simulated hours so far and the mean duration (s)
    of the last ``window`` episodes (all of them before the ``window``-th)."""
    seconds = np.asarray(record["cycles"], dtype=float) * record["cycle"]
    hours = np.cumsum(seconds) / 3600.0
    csum = np.concatenate([[0.0], np.cumsum(seconds)])
    idx = np.arange(1, len(seconds) + 1)
    lo = np.maximum(idx - window, 0)
    return hours, (csum[idx] - csum[lo]) / (idx - lo)


def _interval(values: list[float]) -> tuple[float, float]:
    """Mean and the half-width of its 95 % t interval (nan for one value)."""
    from scipy import stats

    x = np.asarray(values, dtype=float)
    if len(x) < 2:
        return float(x.mean()), math.nan
    return float(x.mean()), float(stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x)))


def _at(hours: np.ndarray, means: np.ndarray, h: float) -> float:
    """The window mean of the last episode that ended by ``h`` hours (nan before the first)."""
    i = int(np.searchsorted(hours, h, side="right")) - 1
    return float(means[i]) if i >= 0 else math.nan


def summarise(jobs: dict[str, dict[int, dict]], reference: str = "hand", window: int = WINDOW) -> dict:
    """The report's numbers (KEEP-18).

    For every arm: the seeds; the window mean at each whole simulated hour
    and at the end, across seeds as mean and 95 % t half-width; the
    episodes' mean duration over the whole run; and the first simulated
    hour at which a full window (from the ``window``-th episode on) reached
    the ``reference`` arm's duration (its episodes pooled over seeds), per
    seed (None if never): a window of a few lucky episodes does not count.
    """
    ref = None
    if reference in jobs:
        pooled = np.concatenate([np.asarray(r["cycles"], dtype=float) * r["cycle"] for r in jobs[reference].values()])
        ref = float(pooled.mean())
    arms = {}
    for arm in [a for a in ARMS if a in jobs] + sorted(set(jobs) - set(ARMS)):
        records = jobs[arm]
        curves = {s: window_means(r, window) for s, r in sorted(records.items())}
        top = min(r["hours"] for r in records.values())
        marks = list(range(1, int(math.floor(top)) + 1))
        by_hour = {h: _interval([_at(hs, ms, h) for hs, ms in curves.values()]) for h in marks}
        end = _interval([float(ms[-1]) for _, ms in curves.values()])
        overall = _interval([float(np.mean(r["cycles"]) * r["cycle"]) for r in records.values()])
        reached: dict[int, float | None] = {}
        if ref is not None:
            for s, (hs, ms) in curves.items():
                hit = np.flatnonzero(ms[window - 1 :] >= ref) + window - 1
                reached[s] = round(float(hs[hit[0]]), 3) if len(hit) else None
        arms[arm] = {
            "what": next(iter(records.values()))["what"],
            "seeds": sorted(records),
            "hours": top,
            "episodes": [r["episodes"] for _, r in sorted(records.items())],
            "cpu_seconds": sum(r["cpu_seconds"] for r in records.values()),
            "simulated_seconds": sum(sum(r["cycles"]) * r["cycle"] for r in records.values()),
            "window_by_hour": {h: by_hour[h] for h in marks},
            "window_at_end": end,
            "per_seed_end": [round(float(ms[-1]), 3) for _, ms in curves.values()],
            "per_seed_first_hour": [round(_at(hs, ms, 1.0), 3) for hs, ms in curves.values()] if top >= 1 else None,
            "mean_duration": overall,
            "taken_share": float(np.mean([r["outcomes"].count("t") / len(r["outcomes"]) for r in records.values()])),
            "reached_reference_at_hours": reached,
            "xol_outcomes": [r.get("xol_outcomes") for _, r in sorted(records.items())],
        }
    return {"question": QUESTION, "window": window, "reference": reference, "reference_seconds": ref, "arms": arms}


def _fmt(pair: tuple[float, float]) -> str:
    m, h = pair
    return f"{m:.2f}" if math.isnan(h) else f"{m:.2f} ± {h:.2f}"


def report_markdown(summary: dict) -> str:
    """The summary as a Markdown page."""
    lines = [
        "# Keepaway experiment report",
        "",
        f"Question (stated before the run): {summary['question']}",
        "",
        f"Window: the last {summary['window']} episodes.  ± is the 95 % t half-width across seeds.",
        "",
    ]
    if summary["reference_seconds"] is not None:
        lines += [f"Reference ({summary['reference']}): {summary['reference_seconds']:.2f} s per episode.", ""]
    marks = sorted({h for a in summary["arms"].values() for h in a["window_by_hour"]})

    def cells(a: dict, hours: list) -> list[str]:
        return [_fmt(a["window_by_hour"][h]) if h in a["window_by_hour"] else "" for h in hours]

    glance = [h for h in (1, 3, 10, 20, 30) if h in marks]
    if len(marks) > 10 and glance:  # a long run: the hours that tell the curve's shape first, every hour below
        lines += ["At a glance (s per episode, the window at these hours):", ""]
        lines += ["| arm | " + " | ".join(f"{h} h" for h in glance) + " | end |", "|" + "---|" * (len(glance) + 2)]
        for arm, a in summary["arms"].items():
            lines.append(f"| {arm} | " + " | ".join(cells(a, glance)) + f" | {_fmt(a['window_at_end'])} |")
        lines += ["", "Every whole hour:", ""]
    head = ["arm", "seeds", "hours"] + [f"{h} h" for h in marks] + ["end", "whole run", "CPU s"]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for arm, a in summary["arms"].items():
        row = [arm, str(len(a["seeds"])), f"{a['hours']:g}", *cells(a, marks)]
        row += [_fmt(a["window_at_end"]), _fmt(a["mean_duration"]), f"{a['cpu_seconds']:.0f}"]
        lines.append("| " + " | ".join(row) + " |")
    lines += ["", "Simulated hours at which the window first reached the reference (per seed; - never):", ""]
    for arm, a in summary["arms"].items():
        reached = ", ".join("-" if v is None else f"{v:.2f}" for v in a["reached_reference_at_hours"].values())
        lines.append(f"- {arm}: {reached}")
    lines.append("")
    lines += checks_markdown(summary)  # KEEP-20
    return "\n".join(lines)


def plot(jobs: dict[str, dict[int, dict]], path: Path) -> None:
    """Every seed's window curve, one colour per arm, to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.2), dpi=100)
    for k, arm in enumerate(a for a in list(ARMS) + sorted(set(jobs) - set(ARMS)) if a in jobs):
        for j, record in enumerate(jobs[arm].values()):
            hs, ms = window_means(record)
            ax.plot(hs, ms, color=f"C{k}", lw=1, label=arm if j == 0 else None)
    ax.set_xlabel("simulated hours of training")
    ax.set_ylabel(f"episode duration (s), last {WINDOW} episodes")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
