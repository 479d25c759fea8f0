"""``xol keepaway``: run the keepaway experiment and report it (KEEP-18).

::

    xol keepaway run --preset pilot --out results/keepaway-pilot      # resumable
    xol keepaway run --arms sarsa,improved_parp --seeds 10 --hours 30 --workers 2 --out results/keepaway
    xol keepaway report results/keepaway-pilot                        # report.md, report.json, curves.png
    xol keepaway arms
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from xol.cli import finite, whole

from .experiment import ARMS, PRESETS, QUESTION, load_jobs, plot, report_markdown, run, summarise

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="xol keepaway", description=f"The keepaway experiment.  {QUESTION}")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run the (arm, seed) jobs that have no file yet")
    r.add_argument("--preset", choices=sorted(PRESETS), default="pilot", help="arms, seeds and hours (default pilot)")
    r.add_argument("--arms", help="comma-separated arms instead of the preset's (see xol keepaway arms)")
    r.add_argument("--seeds", type=whole(1), help="seeds 0 .. N-1 instead of the preset's")
    r.add_argument("--first-seed", type=whole(0), default=0, help="the first seed (default 0)")
    r.add_argument("--hours", type=finite(1e-6, 1e4), help="simulated hours per job instead of the preset's")
    r.add_argument("--workers", type=whole(1), default=1, help="processes of a local pool (default 1)")
    r.add_argument("--out", type=Path, required=True, help="folder of the job files")
    q = sub.add_parser("report", help="summarise a folder of job files")
    q.add_argument("folder", type=Path)
    q.add_argument("--reference", default="hand", help="the arm whose duration is the target (default hand)")
    sub.add_parser("arms", help="list the arms")
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``xol keepaway``."""
    args = _parser().parse_args(argv)
    if args.command == "arms":
        for name, (what, _) in ARMS.items():
            print(f"{name:24s} {what}")
        return 0
    if args.command == "run":
        preset = PRESETS[args.preset]
        arms = args.arms.split(",") if args.arms else list(preset.arms)
        n = args.seeds if args.seeds is not None else preset.seeds
        hours = args.hours if args.hours is not None else preset.hours
        run(args.out, arms, range(args.first_seed, args.first_seed + n), hours, workers=args.workers)
        return 0
    jobs = load_jobs(args.folder)
    summary = summarise(jobs, reference=args.reference)
    (args.folder / "report.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")
    text = report_markdown(summary)
    (args.folder / "report.md").write_text(text, encoding="utf-8")
    if jobs:
        plot(jobs, args.folder / "curves.png")
    print(text)
    return 0
