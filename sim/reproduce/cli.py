"""``xol reproduce``: the paper's §4 experiment on the soccer task, locally or on Ray (REP-7, REP-13, REP-14).

Examples
--------
::

    xol reproduce --quick                       # <= 5 min on 2 cores; what `make demo` runs
    xol reproduce --full --ray auto             # the paper's settings on a Ray cluster
    xol reproduce --quick --resume              # continue an interrupted run
    xol reproduce --quick --report-only         # regenerate summary, figures, report
    xol reproduce --quick --trials 800 --new    # another sweep in the same folder: the old one is set aside
    xol reproduce --camera                      # §5.4: perception through the simulated camera
    xol reproduce --study sensitivity           # the claims under variants of the simulator (STU-7)

A results folder belongs to one run at a time (a lock, REP-18) and to one
sweep (REP-19): a second run into it is refused while the first is alive;
another sweep is refused unless ``--new`` sets the folder's files aside
(into ``OUT/replaced/<UTC time>/``, nothing is deleted); ``--resume`` and
``--report-only`` use the recorded sweep and refuse flags that contradict it.
Every error is one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from xol.errors import ConfigError, SpecError
from xol.marks import PRJ_MARKS, check_mark

from .analysis import CLAIMS, evaluate_claims, final_table
from .camera import require_camera
from .diagnose import diagnose_folder
from .experiment import METHODS, PRESETS, REPRODUCTION_MARK, Experiment, camera_sweep, marked, marks_of, preset
from .report import write_comparison
from .run import Terminated, load_experiment, run_experiment, write_outputs
from .store import PACK, FolderLock, check_digest, claim_folder, describe, finished_jobs, invalid_jobs, pack_folder
from .study import STUDIES, read_study, study
from .study_report import VERDICT_MARKS
from .study_run import claim_study, invalid_study_jobs, run_study, write_study_outputs

__all__ = ["main", "run_demo", "build_parser", "experiment_from_args"]

DEFAULT_ROOT = Path("results") / "reproduce"


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``xol reproduce``."""
    p = argparse.ArgumentParser(
        prog="xol reproduce", description="Reproduce the paper's experiments (spec/reproduce.md)."
    )
    which = p.add_mutually_exclusive_group()
    which.add_argument(
        "--quick",
        dest="preset",
        action="store_const",
        const="quick",
        help="small sweep, <= 5 minutes on 2 cores (the default)",
    )
    which.add_argument(
        "--full",
        dest="preset",
        action="store_const",
        const="full",
        help="the paper's settings: 100 seeds, every gamma, 3 ms decisions",
    )
    which.add_argument("--preset", dest="preset", choices=sorted(PRESETS), help="a preset by name")
    p.add_argument("--out", type=Path, help="results folder (default results/reproduce/PRESET)")
    p.add_argument(
        "--resume",
        action="store_true",
        help="continue the sweep recorded in OUT/experiment.json (finished jobs are kept); "
        "flags that contradict it are refused",
    )
    p.add_argument(
        "--new",
        action="store_true",
        help="OUT holds another sweep: set its files aside (OUT/replaced/<time>/) and start this one",
    )
    p.add_argument("--workers", type=int, help="local worker processes (default: all CPUs)")
    p.add_argument(
        "--ray",
        metavar="ADDRESS",
        nargs="?",
        const="",
        help="run on Ray: 'local', 'auto' or a cluster address (HOST:PORT, ray://HOST:PORT); "
        "alone: $RAY_ADDRESS, else local",
    )
    p.add_argument("--ray-address", metavar="ADDRESS", help="the same as --ray ADDRESS")
    p.add_argument("--serial", action="store_true", help="run in this process (for debugging)")
    p.add_argument("--seeds", type=int, help="number of seeds 0..N-1 (a departure from the preset)")
    p.add_argument("--trials", type=int, help="trials per job")
    p.add_argument("--block", type=int, help="trials per plotted point")
    p.add_argument("--gammas", type=float, nargs="+", help="gammas of Improved PARP")
    p.add_argument(
        "--methods",
        nargs="+",
        choices=sorted(METHODS),
        help="methods to run (the learners of xol.LEARNERS with a stream code)",
    )
    p.add_argument("--decision-period", type=int, help="physics steps per decision (the paper: 1)")
    p.add_argument(
        "--mark",
        metavar="MARK",
        help=f"PRJ's state mark for PARP, PAPS and Improved PARP, one of {', '.join(PRJ_MARKS)} (REP-20; "
        f"default {REPRODUCTION_MARK!r}, Fig. 2 as written; 's2.1' is the learners' own default, §2.1's definition)",
    )
    p.add_argument(
        "--camera",
        action="store_true",
        help="§5.4: Improved PARP (gamma 0.8), Q-learning and random, 4 seeds, observing through "
        "the simulated camera (xol.sim.vision), beside the true-state run",
    )
    p.add_argument("--report-only", action="store_true", help="only regenerate summary, figures and report")
    p.add_argument(
        "--pack",
        action="store_true",
        help="pack OUT's job files (a study's: every row's) into jobs.jsonl.gz, then regenerate the outputs "
        "(REP-10b; a finished run packs itself); implies --report-only",
    )
    p.add_argument(
        "--diagnose",
        nargs="?",
        const=2,
        type=int,
        metavar="N",
        help="on a finished folder: rerun up to N (default 2) stuck seeds per arm of Improved PARP and PAPS "
        "and report what holds them (REP-17b); implies --report-only",
    )
    p.add_argument(
        "--study",
        metavar="NAME",
        help=f"run a study: the paper's claims under variants of the simulator and readings ({', '.join(STUDIES)}; "
        "STU-7); finished jobs are kept, so the same command continues it",
    )
    p.add_argument(
        "--variant",
        nargs="+",
        metavar="NAME",
        help="with --study: only these rows (and the baseline, which every row is read beside)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def experiment_from_args(args: argparse.Namespace) -> Experiment:
    """The sweep the arguments ask for: a preset, with each override a departure (REP-7, REP-8)."""
    exp = preset(args.preset or "quick")
    if args.camera:
        exp = camera_sweep(exp)
    job = exp.job
    soccer = dict(job.soccer)
    if args.decision_period is not None:
        soccer["decision_period"] = args.decision_period
    learner = job.learner
    if args.mark is not None:  # REP-20: the marked methods' mark, the other options kept
        learner = tuple(t for t in learner if t[1] != "mark") + marked(args.mark)
    job = job.replace(
        trials=job.trials if args.trials is None else args.trials,
        block=job.block if args.block is None else args.block,
        soccer=tuple(soccer.items()),
        learner=learner,
    )
    changes: dict = {"job": job}
    if args.seeds is not None:
        if args.seeds < 1:
            raise ConfigError("REP-2", "--seeds must be at least 1", args.seeds)
        changes["seeds"] = tuple(range(args.seeds))
    if args.gammas is not None:
        changes["gammas"] = tuple(args.gammas)
    if args.methods is not None:
        changes["methods"] = tuple(args.methods)
    return exp.replace(**changes)


#: The flags that choose a sweep; with --resume or --report-only they must agree with the recorded one.
SWEEP_FLAGS = ("preset", "seeds", "trials", "block", "gammas", "methods", "decision_period", "camera", "mark")


def _contradictions(args: argparse.Namespace, recorded: Experiment) -> list[str]:
    """The sweep flags of ``args`` that ask for something else than ``recorded`` (REP-19)."""
    job = recorded.job
    soccer = dict(job.soccer)
    wanted = {
        "preset": (args.preset, recorded.name),
        "seeds": (None if args.seeds is None else tuple(range(args.seeds)), recorded.seeds),
        "trials": (args.trials, job.trials),
        "block": (args.block, job.block),
        "gammas": (
            None if args.gammas is None else tuple(sorted(round(float(g), 6) for g in args.gammas)),
            recorded.gammas,
        ),
        "methods": (
            None if args.methods is None else tuple(sorted(args.methods, key=METHODS.__getitem__)),
            recorded.methods,
        ),
        "decision_period": (args.decision_period, soccer.get("decision_period", 1)),
        "camera": (args.camera or None, job.camera),
        "mark": (args.mark, marks_of(job).get("improved_parp")),
    }
    bad = []
    for flag, (asked, have) in wanted.items():
        if asked is not None and asked != have:
            bad.append(f"--{flag.replace('_', '-')} {_text(asked)} (recorded: {_text(have)})")
    return bad


def _text(v) -> str:
    if isinstance(v, tuple):
        if v and v == tuple(range(len(v))):
            return str(len(v))
        return ",".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v)
    return str(v)


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``xol reproduce`` (REP-7): every error one line on stderr, exit status 2 (CLI-1)."""
    from xol.cli import error_line

    args = build_parser().parse_args(argv)
    try:
        if args.mark is not None:  # REP-20: an unknown mark is refused citing PRJ-6, before anything runs
            args.mark = check_mark(args.mark, error=ConfigError)
        return _main(args)
    except (SpecError, OSError) as exc:
        print(error_line("xol reproduce", exc), file=sys.stderr)
        return 2


#: The sweep flags a study fixes itself (STU-6): with --study they are refused.
STUDY_FIXES = (
    "preset",
    "trials",
    "block",
    "gammas",
    "methods",
    "decision_period",
    "camera",
    "mark",
    "diagnose",
    "new",
)


def _main(args: argparse.Namespace) -> int:
    if args.workers is not None and args.workers < 1:
        raise ConfigError("REP-13", "--workers must be at least 1", args.workers)
    if args.variant is not None and args.study is None:
        raise ConfigError("STU-6", "--variant needs --study", args.variant)
    if args.pack:
        args.report_only = True  # REP-10b: packing regenerates the outputs, as --report-only does
    if args.study is not None:
        return _study(args)
    if args.ray_address is not None:
        if args.ray not in (None, "", args.ray_address):
            raise ConfigError(
                "REP-13", "--ray and --ray-address name different addresses", (args.ray, args.ray_address)
            )
        args.ray = args.ray_address
    if args.new and (args.resume or args.report_only):
        raise ConfigError(
            "REP-19", "--new starts a sweep afresh; it cannot go with --resume or --report-only", None, has_value=False
        )
    if args.camera:
        require_camera()  # CameraUnavailable (REP-14): one line, exit status 2
    if args.diagnose is not None:
        if args.diagnose < 1:
            raise ConfigError("REP-17b", "--diagnose takes a number of seeds per arm >= 1", args.diagnose)
        args.report_only = True
    if args.resume or args.report_only:
        if args.out is None:
            args.out = DEFAULT_ROOT / ((args.preset or "quick") + ("-camera" if args.camera else ""))
        exp = load_experiment(args.out)
        if exp is None:
            if args.resume:
                raise ConfigError("REP-11", "--resume needs OUT/experiment.json from an earlier run", str(args.out))
            exp = experiment_from_args(args)  # --report-only on a folder without a sweep: the asked one
        else:
            bad = _contradictions(args, exp)
            if bad:
                what = "--resume" if args.resume else "--report-only"
                raise ConfigError(
                    "REP-19",
                    f"{what} uses the sweep recorded in {args.out} ({describe(exp)}); "
                    f"these flags contradict it: {'; '.join(bad)}",
                    None,
                    has_value=False,
                )
            check_digest(args.out, exp)  # REP-19: another digest's files are neither resumed nor re-reported
    else:
        exp = experiment_from_args(args)
    out = args.out or DEFAULT_ROOT / (exp.name + ("-camera" if exp.job.camera else ""))
    executor = "ray" if args.ray is not None else ("serial" if args.serial else "pool")
    lock = FolderLock(out).acquire()
    try:
        if args.report_only:
            _report_invalid(exp, out)
            if args.pack:
                _packed(out, pack_folder(out, lock=False))
            if args.diagnose is not None:
                diagnose_folder(out, exp, finished_jobs(out, exp), args.diagnose, progress=not args.no_progress)
            made = write_outputs(exp, out)
            _print_summary(made["rates"], made, out)
            return 0
        moved = claim_folder(out, exp, new=args.new)
        if moved is not None:
            print(f"xol reproduce: the earlier files of {out} are in {moved}", file=sys.stderr)
        _report_invalid(exp, out)
        t0 = time.perf_counter()
        try:
            run = run_experiment(
                exp,
                out,
                executor=executor,
                workers=args.workers,
                ray_address=args.ray or None,
                progress=not args.no_progress,
                outputs=False,
                lock=False,
            )
        except KeyboardInterrupt as stop:  # Ctrl-C, or SIGTERM (REP-11b)
            print(
                f"\ninterrupted: finished jobs are kept in {out}/jobs; continue with "
                f"`xol reproduce --resume --out {out}`",
                file=sys.stderr,
            )
            return 143 if isinstance(stop, Terminated) else 130
        made = write_outputs(exp, out, run)
        if exp.job.camera:
            _camera_beside_true(exp, out, executor, args)
        _print_summary(made["rates"], made, out, time.perf_counter() - t0)
        return 0
    finally:
        lock.release()


def _study(args: argparse.Namespace) -> int:
    """``xol reproduce --study NAME``: run, continue or report a study (STU-6)."""
    given = [f"--{f.replace('_', '-')}" for f in STUDY_FIXES if getattr(args, f) not in (None, False)]
    if given:
        raise ConfigError("STU-6", f"a study fixes its own sweep; drop {', '.join(given)}", None, has_value=False)
    st = study(args.study)
    if args.resume and args.seeds is None:
        recorded = read_study(args.out or DEFAULT_ROOT / f"study-{st.name}")
        if recorded is None:
            raise ConfigError("REP-11", "--resume needs OUT/study.json from an earlier run", str(args.out))
        st = st.with_seeds(len(recorded["base"]["seeds"]))
    if args.seeds is not None:
        st = st.with_seeds(args.seeds)
    for name in args.variant or ():
        st.variant(name)  # STU-6: an unknown row is refused before anything runs
    out = args.out or DEFAULT_ROOT / f"study-{st.name}"
    if args.report_only:
        with FolderLock(out):  # REP-18, STU-6a: as a sweep's --report-only
            claim_study(out, st)
            _name_invalid(invalid_study_jobs(st, out))
            if args.pack:
                for v in st.variants:
                    if (out / v.name).is_dir():
                        _packed(out / v.name, pack_folder(out / v.name))
            made = write_study_outputs(st, out, lock=False)
    else:
        executor = "ray" if (args.ray is not None or args.ray_address is not None) else "pool"
        if args.serial:
            executor = "serial"
        t0 = time.perf_counter()
        try:
            run_study(
                st,
                out,
                variants=args.variant,
                executor=executor,
                workers=args.workers,
                ray_address=args.ray_address or args.ray or None,
                progress=not args.no_progress,
                outputs=False,
            )
        except KeyboardInterrupt as stop:  # Ctrl-C, or SIGTERM (REP-11b)
            print(
                f"\ninterrupted: finished jobs are kept in {out}; continue with the same command",
                file=sys.stderr,
            )
            return 143 if isinstance(stop, Terminated) else 130
        made = write_study_outputs(st, out)
        print(f"wall time: {time.perf_counter() - t0:.1f} s")
    print()
    ids = [c.id for c in made["rows"][-1].claims] if made["rows"] else list(CLAIMS)
    width = max(4, *(len(i) for i in ids))
    print(f"{'variant':<30} " + " ".join(f"{cid:>{width}}" for cid in ids))
    for r in made["rows"]:
        print(f"{r.variant.name:<30} " + " ".join(f"{VERDICT_MARKS[c.verdict]:>{width}}" for c in r.claims))
    print()
    print(f"report:  {made['report']}")
    print(f"table:   {made['csv']}")
    return 0


def _packed(out: Path, counts: tuple[int, int]) -> None:
    """Say what :func:`~xol.sim.reproduce.store.pack_folder` did (REP-10b)."""
    print(f"{out}: {counts[0]} results in {PACK} ({counts[1]} job files packed)", file=sys.stderr)


def _report_invalid(exp: Experiment, out: Path) -> None:
    """Name the job files that exist but are not valid results: they are rerun, never counted (REP-11)."""
    _name_invalid({j.name: why for j, why in invalid_jobs(out, exp).items()})


def _name_invalid(bad: dict[str, str]) -> None:
    """Print one line naming the invalid job files (name -> reason), if there are any (REP-11a)."""
    if bad:
        names = ", ".join(f"{name} ({why})" for name, why in list(bad.items())[:5])
        more = f" and {len(bad) - 5} more" if len(bad) > 5 else ""
        print(
            f"xol reproduce: {len(bad)} job file(s) are not valid results and do not count: {names}{more}",
            file=sys.stderr,
        )


def _camera_beside_true(exp: Experiment, out: Path, executor: str, args) -> None:
    """Run (or reuse) the same sweep on the true state and set the two side by side (REP-14)."""
    true_exp = exp.replace(job=exp.job.replace(camera=False))
    true_out = out.parent / (out.name.removesuffix("-camera") + "-true-state")
    run_experiment(
        true_exp,
        true_out,
        executor=executor,
        workers=args.workers,
        ray_address=args.ray or None,
        progress=not args.no_progress,
    )
    write_comparison(exp, out, true_exp, true_out)


def _print_summary(rates, made, out: Path, wall: float | None = None) -> None:
    print()
    print(f"{'claim':<72} verdict")
    for c in evaluate_claims(rates):
        print(f"{c.id}. {c.text:<68} {c.verdict}")
    print()
    print(f"{'method':<22} {'seeds':>5} {'late success %':>15} {'TimeOut %':>10} {'miss %':>8}")
    for label, n, st in final_table(rates):
        print(f"{label:<22} {n:>5} {st['success'][0]:>15.1f} {st['timeout'][0]:>10.1f} {st['miss'][0]:>8.1f}")
    print()
    if made["figures"]:
        print(f"figures: {Path(made['figures'][0]).parent}")
    print(f"report:  {made['report']}")
    print(f"summary: {made['summary']}")
    if wall is not None:
        print(f"wall time: {wall:.1f} s")


#: What ``make demo`` says after the quick reproduction (REP-21): what 4 seeds can decide, and what to try next.
DEMO_AFTER = """
What this quick run can and cannot decide.  It has 4 seeds per arm and 400
trials at a coarser decision (30 ms).  A seed's late success is nearly all or
nothing, so 4 seeds give intervals tens of points wide: its verdicts are mostly
"inconclusive" or "too few seeds", and it can neither confirm nor refute the
paper.  It shows that everything runs, and what the learning curves look like.

What the committed 100-seed runs find (sim/reproduce/example/marks/), one
sentence per reading of PRJ's "penalty state" (spec/core.md I-3):
{sentences}

Next:
  1. Read the results with their figures: sim/reproduce/example/marks/study.md,
     or the docs (make docs; docs/_build/html/reproduction/index.html).
  2. Continue the full protocol under Fig. 2 as written (it resumes; hours):
     xol reproduce --study marks --out sim/reproduce/example/marks
  3. Train a learner on a task of your own: docs/howto/train-your-own-env.md,
     and docs/howto/which-learner.md for which learner to use when.
"""


def demo_sentences() -> str:
    """The per-reading sentences of :mod:`~xol.sim.reproduce.headline`, or where they live when absent (REP-21)."""
    from .headline import readings, sentence

    try:
        return "\n".join(f"- {sentence(r)}" for r in readings())
    except FileNotFoundError:
        return "- (an installed package carries no results: they are in the repository's sim/reproduce/example/)"


def run_demo() -> int:
    """``make demo``'s part: the ``--quick`` reproduction, its summary, what it can decide and what to try next."""
    code = main(["--quick"])
    print(DEMO_AFTER.format(sentences=demo_sentences()))
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
