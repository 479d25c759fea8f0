"""Run a sweep into a results folder, skipping finished jobs, then regenerate its outputs (REP-10, REP-11).

:func:`run_experiment` is what ``xol reproduce`` calls: it writes
``experiment.json``, removes temporary files a killed run left, runs the
jobs without a valid result on the chosen executor with a progress bar
(time left included), writes each result atomically as it arrives, and
then regenerates ``summary.csv``, ``blocks.csv``, the figures and
``report.md`` from the job files (:func:`write_outputs`).
"""

from __future__ import annotations

import contextlib
import json
import signal
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from xol.errors import ConfigError

from .analysis import blocks_csv, collect, summary_csv
from .executors import default_workers, resolve_ray_address, run_pool, run_ray, run_serial
from .experiment import Experiment, Job
from .figures import write_figures
from .report import build_report
from .store import (
    FolderLock,
    claim_folder,
    finished_jobs,
    job_path,
    read_experiment,
    remove_partial,
    set_aside_stale,
    write_json_atomic,
    write_text_atomic,
)

__all__ = ["run_experiment", "run_jobs", "write_outputs", "load_experiment", "progress_bar", "Terminated"]


class Terminated(KeyboardInterrupt):
    """``SIGTERM`` while jobs run: raised in the main thread so the run stops as on Ctrl-C (REP-11b)."""


@contextlib.contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """Within the block, the first ``SIGTERM`` raises :class:`Terminated` in the main thread (REP-11b).

    The handler then puts the earlier one back, so a second ``SIGTERM``
    acts as it did before.  Outside the main thread, where Python cannot
    set handlers, nothing changes.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    earlier = signal.getsignal(signal.SIGTERM)
    earlier = signal.SIG_DFL if earlier is None else earlier  # None: a handler not set from Python

    def handler(signum, frame):
        signal.signal(signal.SIGTERM, earlier)
        raise Terminated()

    signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, earlier)


def load_experiment(out: Path | str) -> Experiment | None:
    """The sweep recorded in ``out/experiment.json``, or None (a corrupt file raises ConfigError, REP-19)."""
    return read_experiment(out)


def run_experiment(
    exp: Experiment,
    out: Path | str,
    *,
    executor: str = "pool",
    workers: int | None = None,
    ray_address: str | None = None,
    progress: bool = True,
    outputs: bool = True,
    new: bool = False,
    lock: bool = True,
) -> dict:
    """Run every unfinished job of ``exp`` into ``out`` and regenerate the outputs (REP-10, REP-11, REP-13).

    Parameters
    ----------
    exp : Experiment
    out : path
    executor : {"pool", "ray", "serial"}
    workers : int, optional
        Pool processes, or CPUs of a local Ray instance (default: all CPUs).
    ray_address : str, optional
        For ``executor="ray"``: ``"local"`` or a cluster address; None means
        ``$RAY_ADDRESS``, else local (REP-13c).
    progress : bool
        Show a tqdm progress bar with the time left.
    outputs : bool
        Regenerate summary, figures and report at the end.
    new : bool
        Set aside what ``out`` holds (``out/replaced/<time>/``) and start
        afresh; without it a folder recording another sweep is refused (REP-19).
    lock : bool
        Hold ``out``'s lock for the run (REP-18); False if the caller holds it.

    Returns
    -------
    dict
        The ``run.json`` record: executor, workers, jobs ran and skipped, wall seconds.

    Notes
    -----
    A ``KeyboardInterrupt`` stops the executor (pending jobs are cancelled,
    the pool's workers end), keeps every result already written and
    propagates; rerunning resumes (REP-11).  ``SIGTERM`` does the same, as
    :class:`Terminated`, a ``KeyboardInterrupt`` (REP-11b).

    Raises
    ------
    ConfigError
        REP-18 if another live run holds ``out``; REP-19 if ``out`` records
        another sweep (and not ``new``) or a corrupt one.
    """
    out = Path(out)
    if lock:
        with FolderLock(out):
            return run_experiment(
                exp,
                out,
                executor=executor,
                workers=workers,
                ray_address=ray_address,
                progress=progress,
                outputs=outputs,
                new=new,
                lock=False,
            )
    out.mkdir(parents=True, exist_ok=True)
    claim_folder(out, exp, new=new)
    remove_partial(out)
    set_aside_stale(out, exp)  # REP-3b: results of a changed default are kept, not written over
    write_json_atomic(out / "experiment.json", exp.as_dict())
    done = finished_jobs(out, exp)
    todo = [j for j in exp.jobs() if j not in done]
    bar = lambda: progress_bar(len(exp.jobs()), len(done), progress, exp.name)  # noqa: E731
    run = run_jobs(
        todo, lambda job: out, executor=executor, workers=workers, ray_address=ray_address, bar=bar, skipped=len(done)
    )
    write_json_atomic(out / "run.json", run)
    if outputs:
        write_outputs(exp, out, run)
    return run


def run_jobs(
    jobs: list[Job],
    folder_of: Callable[[Job], Path],
    *,
    executor: str = "pool",
    workers: int | None = None,
    ray_address: str | None = None,
    bar: Callable[[], Any] | None = None,
    skipped: int = 0,
) -> dict:
    """Run ``jobs`` on ``executor`` and write each result into ``folder_of(job)`` as it arrives (REP-10, REP-13).

    Returns the ``run.json`` record (executor, workers, jobs ran, the
    ``skipped`` jobs the caller found finished, wall seconds, finish time).  A ``SIGTERM``
    while the jobs run raises :class:`Terminated` (REP-11b).  ``bar`` makes the
    progress bar (or None); it is made once the executor has checked its
    arguments (a Ray address, say), so a refusal is a line of its own, and
    it is closed with the executor however the loop ends.
    """
    workers = workers or default_workers()
    if executor == "ray":
        stream = run_ray(jobs, ray_address, workers)
    elif executor == "pool":
        stream = run_pool(jobs, workers)
    elif executor == "serial":
        stream = run_serial(jobs)
    else:
        raise ConfigError("REP-13", "executor must be 'pool', 'ray' or 'serial'", executor)
    t0 = time.perf_counter()
    ran = 0
    progress = bar() if bar is not None else None  # after the executor has checked its arguments
    try:
        with sigterm_as_interrupt():  # REP-11b: SIGTERM stops the run as Ctrl-C does
            for job, result in stream:
                folder = folder_of(job)
                write_json_atomic(job_path(folder, job), result)
                ran += 1
                if progress is not None:
                    progress.set_postfix_str(job.name, refresh=False)
                    progress.update(1)
    finally:
        if progress is not None:
            progress.close()
        close = getattr(stream, "close", None)
        if close is not None:
            close()
    return {
        "executor": executor if executor != "ray" else f"ray ({resolve_ray_address(ray_address)})",
        "workers": workers,
        "ran": ran,
        "skipped": skipped,
        "wall_s": time.perf_counter() - t0,
        "finished_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }


def write_outputs(exp: Experiment, out: Path | str, run: dict | None = None) -> dict[str, Any]:
    """Regenerate ``summary.csv``, ``blocks.csv``, the figures and ``report.md`` from the job files (REP-6, REP-17)."""
    out = Path(out)
    results = finished_jobs(out, exp)
    rates = collect(exp, results)
    write_text_atomic(out / "summary.csv", summary_csv(rates))
    write_text_atomic(out / "blocks.csv", blocks_csv(rates))
    figures = write_figures(rates, out / "figures") if results else []
    if run is None:
        try:
            run = json.loads((out / "run.json").read_text())
        except (OSError, ValueError):
            run = None
    write_text_atomic(out / "report.md", build_report(rates, figures, out, run))
    return {"rates": rates, "figures": figures, "report": out / "report.md", "summary": out / "summary.csv"}


def progress_bar(total: int, initial: int, enabled: bool, name: str):
    """A tqdm bar of jobs with the time left, or None when ``enabled`` is false or tqdm is missing."""
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ModuleNotFoundError:  # pragma: no cover - tqdm is in the sim extra
        return None
    return tqdm(
        total=total, initial=initial, unit="job", desc=f"xol reproduce {name}", dynamic_ncols=True, smoothing=0.1
    )
