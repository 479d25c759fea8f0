"""``xol soccer``: run one trial of the pass task, print its outcome, optionally draw it (SOC-17).

Examples
--------
``xol soccer --agent random --render trial.gif``
``xol soccer --agent pass --partner stop --seed 3``
"""

from __future__ import annotations

import argparse
import sys

from xol.errors import SpecError, check_positive

from .config import make_config
from .env import SoccerPassEnv
from .policies import POLICIES
from .trial import run_trial, write_trial_gif

__all__ = ["main"]


def _positive(text: str) -> float:
    """An ``argparse`` type: a finite number > 0 (CLI-1)."""
    try:
        return check_positive(float(text), "CLI-1", "the value")
    except ValueError:  # float() of a word, or the check's SpecError (a ValueError)
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text}") from None


def _parser() -> argparse.ArgumentParser:
    from xol.cli import whole

    p = argparse.ArgumentParser(prog="xol soccer", description="Run one trial of the soccer pass task.")
    p.add_argument("--agent", choices=sorted(POLICIES), default="random", help="policy of learner_0")
    p.add_argument(
        "--partner", choices=sorted(POLICIES), default=None, help="policy of learner_1 (default: as --agent)"
    )
    p.add_argument("--seed", type=whole(0), default=0)  # CLI-1
    p.add_argument(
        "--decision-period", type=whole(1), default=1, help="physics steps per decision (default 1, the paper's)"
    )
    p.add_argument("--render", metavar="GIF", default=None, help="write the trial as an animated GIF")
    p.add_argument("--fps", type=_positive, default=30.0, help="frames per simulated second of the GIF")
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``xol soccer``; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        config = make_config(decision_period=args.decision_period)
    except SpecError as exc:
        print(f"xol soccer: {exc}", file=sys.stderr)
        return 2
    policies = (POLICIES[args.agent], POLICIES[args.partner or args.agent])
    if args.render:
        env = SoccerPassEnv(config, render_mode="rgb_array")
        result = write_trial_gif(env, policies, args.render, args.seed, fps=args.fps)
    else:
        result = run_trial(SoccerPassEnv(config), policies, args.seed)
    print(f"outcome: {result.outcome}")
    print(f"steps: {result.steps} ({result.steps * config.dt:.3f} s simulated, {result.decisions} decisions)")
    if args.render:
        print(f"wrote {args.render}")
    return 0
