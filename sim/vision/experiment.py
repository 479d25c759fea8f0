"""A small Fig. 16 rerun (VIS-12; paper §5.4).

Improved PARP (γ = 0.8), Q-learning and random, each with true-state and
camera observations.

``python -m xol.sim.vision.experiment --trials 200 --block 50 --seeds 4``
runs every (method, seed, perception) job, two at a time, and prints the
success rate per block; ``--out FILE`` writes one JSON line per job as it
ends, ``--markdown FILE`` the table, and ``--from FILE...`` rebuilds the
table from earlier runs.  The committed run is ``sim/vision/experiment.md``.
This is the vision package's own look at what the camera does to learning;
the paper-scale rerun is ``xol reproduce --camera``.

Each job is a job of the reproduction (:class:`xol.sim.reproduce.Job`, one
block of ``trials`` trials, a decision every ``--decision-period`` steps,
the camera at its ``"low"`` noise), run by its one learning-trial loop
(:func:`xol.sim.reproduce.jobs.run_job`) with its seeding (REP-4): every
job with one seed meets the same trials in both perceptions.  (The
committed results of ``sim/vision/experiment_results.jsonl`` were made
before this, with seeds of their own: learner ``i`` from
``default_rng([seed, 1 + i])``, trial ``k`` from
``SeedSequence(seed).generate_state(trials)[k]``; the table is rebuilt from
them with ``--from``.)
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np

from xol.sim.reproduce.experiment import CAMERA

__all__ = ["run_job", "main"]


def run_job(method: str, seed: int, camera: bool, trials: int, decision_period: int, noise: str = "low") -> dict:
    """One learning run: the reproduction's job of two ``method`` learners for ``trials`` trials; each trial's outcome.

    ``noise`` must be ``"low"``, the camera of the reproduction (REP-14).
    """
    import xol
    from xol.errors import ConfigError
    from xol.sim.reproduce.experiment import Job, JobConfig
    from xol.sim.reproduce.jobs import run_job as run_reproduction_job

    if noise != "low":
        raise ConfigError("VIS-12", "the rerun's camera is the reproduction's, of noise 'low'", noise)
    start = time.perf_counter()
    gamma = xol.PAPER_GAMMA if xol.LEARNERS[method].takes_gamma else None
    job = Job(
        method,
        gamma,
        seed,
        JobConfig(trials=trials, block=trials, soccer=(("decision_period", decision_period),), camera=camera),
    )
    outcomes: list[str] = []
    seen: dict[str, Any] = {"differ": 0, "env": None}

    def on_step(env, infos: dict) -> None:
        seen["env"] = env
        if camera and any(i["observation_tuple"] != i["true_observation_tuple"] for i in infos.values()):
            seen["differ"] += 1

    done = run_reproduction_job(job, on_step=on_step, on_trial=outcomes.append)
    result = {
        "method": method,
        "seed": seed,
        "camera": camera,
        "outcomes": outcomes,
        "decisions": done["decisions"],
        "seconds": round(time.perf_counter() - start, 1),
    }
    if camera:
        result["observations_differing"] = seen["differ"]
        result["missing"] = dict(seen["env"].missing_counts)
    return result


def success_rates(outcomes: list[str], block: int) -> list[float]:
    """Percentage of successes in each block of ``block`` trials."""
    return [100.0 * outcomes[i : i + block].count("success") / block for i in range(0, len(outcomes), block)]


def markdown(results: list[dict], block: int, header: str) -> str:
    """Mean success rate (%) over seeds per block, true state beside camera, per method."""
    lines = [
        header,
        "",
        "| method | perception | "
        + " | ".join(f"trials {i * block + 1}-{(i + 1) * block}" for i in range(len(results[0]["outcomes"]) // block))
        + " | last block by seed | decisions whose observation the camera changed (%) |",
        "|---|---|" + "---|" * (len(results[0]["outcomes"]) // block + 2),
    ]
    for method in dict.fromkeys(r["method"] for r in results):
        # pair by seed: a method's rows cover the seeds run in both perceptions (or all, if only one was run)
        by = {c: {r["seed"] for r in results if r["method"] == method and r["camera"] == c} for c in (False, True)}
        seeds = (by[False] & by[True]) or by[False] or by[True]
        for camera in (False, True):
            runs = sorted(
                (r for r in results if r["method"] == method and r["camera"] == camera and r["seed"] in seeds),
                key=lambda r: r["seed"],
            )
            if not runs:
                continue
            rates = np.array([success_rates(r["outcomes"], block) for r in runs])
            mean = " | ".join(f"{v:.1f}" for v in rates.mean(axis=0))
            last = ", ".join(f"{r['seed']}: {v:.0f}" for r, v in zip(runs, rates[:, -1]))
            differ = (
                f"{100 * sum(r['observations_differing'] for r in runs) / sum(r['decisions'] for r in runs):.1f}"
                if camera
                else ""
            )
            lines.append(f"| {method} | {'camera' if camera else 'true state'} | {mean} | {last} | {differ} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """``python -m xol.sim.vision.experiment``: run the camera-in-the-loop rerun and write its table; 0 on success."""
    parser = argparse.ArgumentParser(prog="python -m xol.sim.vision.experiment", description=__doc__.split("\n")[0])
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--block", type=int, default=50)
    parser.add_argument("--seeds", type=int, default=4, help="seeds 1 .. SEEDS")
    parser.add_argument("--seed-list", help="comma-separated seeds, instead of --seeds")
    parser.add_argument("--perception", choices=("both", "true", "camera"), default="both")
    parser.add_argument("--decision-period", type=int, default=10)
    parser.add_argument("--noise", default="low", choices=("low",), help="the camera's noise: the reproduction's")
    parser.add_argument("--methods", default=",".join(CAMERA["methods"]))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out")
    parser.add_argument("--markdown")
    parser.add_argument("--from", dest="source", nargs="+", help="build the table from the JSON lines of --out files")
    args = parser.parse_args(argv)
    if args.source:
        return _table_from(args.source, args.markdown)
    seeds = [int(v) for v in args.seed_list.split(",")] if args.seed_list else list(range(1, args.seeds + 1))
    perceptions = {"both": (False, True), "true": (False,), "camera": (True,)}[args.perception]
    # the cheap true-state jobs first, then the camera jobs method by method, so that a run cut short
    # still has the methods that learn for every seed
    jobs = [
        (m, s, c, args.trials, args.decision_period, args.noise)
        for c in perceptions
        for m in args.methods.split(",")
        for s in seeds
    ]
    out = open(args.out, "w", encoding="utf-8") if args.out else None
    with ProcessPoolExecutor(args.workers) as pool:
        results = []
        for r in pool.map(run_job, *zip(*jobs)):
            print(
                f"{r['method']:14s} seed {r['seed']} {'camera' if r['camera'] else 'true  '} "
                f"{success_rates(r['outcomes'], args.block)} ({r['seconds']} s)",
                flush=True,
            )
            results.append(r)
            if out is not None:  # one JSON line per job, as it finishes
                out.write(json.dumps({"args": vars(args), **r}) + "\n")
                out.flush()
    header = (
        f"Success rate (%) of the pass, mean over seeds {seeds}, per block of {args.block} trials; "
        f"decision period {args.decision_period} steps ({3 * args.decision_period} ms), camera noise "
        f"{args.noise!r}.  Generated by `python -m xol.sim.vision.experiment`."
    )
    text = markdown(results, args.block, header)
    print(text)
    if out is not None:
        out.close()
    if args.markdown:
        with open(args.markdown, "w", encoding="utf-8") as f:
            f.write(text)
    return 0


def _table_from(sources: list[str], target: str | None) -> int:
    """Print (and write to ``target``) the table of the jobs recorded in ``source`` (a run may be unfinished)."""
    results = []
    for source in sources:
        with open(source, encoding="utf-8") as f:
            results += [json.loads(line) for line in f if line.strip()]
    # a job run twice (two invocations) counts once; runs are deterministic, so either copy will do
    results = list({(r["method"], r["seed"], r["camera"]): r for r in results}.values())
    results.sort(key=lambda r: (r["seed"], r["camera"]))
    args = results[0]["args"]
    header = (
        f"Success rate (%) of the pass, mean over the seeds run in both perceptions, "
        f"per block of {args['block']} trials; decision period {args['decision_period']} steps "
        f"({3 * args['decision_period']} ms), camera noise {args['noise']!r}.  Generated by "
        f"`python -m xol.sim.vision.experiment`."
    )
    text = markdown(results, args["block"], header)
    print(text, end="")
    if target:
        with open(target, "w", encoding="utf-8") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
