"""Where jobs run: in this process, on a local process pool, or on Ray (REP-13).

Each executor takes a list of jobs and yields ``(job, result)`` as jobs
finish, in whatever order they finish; every one of them calls the same
:func:`~xol.sim.reproduce.jobs.run_job` and nothing else, so a job's result
does not depend on the executor (REP-1).  There is no scheduler here: the
pool is :class:`concurrent.futures.ProcessPoolExecutor`, the cluster is Ray's
(``ray.remote`` tasks and a ``ray.wait`` loop).  Ray is an optional extra,
imported only when asked for.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

from xol.errors import ConfigError

from .experiment import Job
from .jobs import run_job

__all__ = ["run_serial", "run_pool", "run_ray", "default_workers"]


def default_workers() -> int:
    """The CPUs this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def run_serial(jobs: Sequence[Job]) -> Iterator[tuple[Job, dict]]:
    """Run the jobs one after another in this process."""
    for job in jobs:
        yield job, run_job(job)


def _ignore_sigint() -> None:
    # Ctrl-C goes to the whole process group; the parent alone handles it,
    # so a worker is never interrupted half-way through building a result.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_pool(jobs: Sequence[Job], workers: int) -> Iterator[tuple[Job, dict]]:
    """Run the jobs on ``workers`` local processes (REP-13).

    Workers are started with the ``spawn`` method (no state inherited from
    the parent, which may hold a Ray client or threads).  At most
    ``2 * workers`` jobs are queued at a time.  If the consumer stops (for
    example on Ctrl-C), pending jobs are cancelled and the workers are shut
    down; finished results already yielded are not affected (REP-11).
    """
    if workers < 1:
        raise ConfigError("REP-13", "workers must be at least 1", workers)
    context = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=_ignore_sigint)
    todo = list(jobs)[::-1]
    running = {}
    try:
        while todo or running:
            while todo and len(running) < 2 * workers:
                job = todo.pop()
                running[pool.submit(run_job, job)] = job
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for fut in done:
                job = running.pop(fut)
                yield job, fut.result()
    finally:
        for fut in running:
            fut.cancel()
        _shutdown(pool)


def _shutdown(pool: ProcessPoolExecutor) -> None:
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    # A worker half-way through a long job would otherwise keep the
    # interpreter alive at exit; its result is discarded anyway.
    for proc in procs:
        if proc.is_alive():
            proc.terminate()
    for proc in procs:
        proc.join(timeout=5)


def run_ray(jobs: Sequence[Job], address: str, workers: int | None = None) -> Iterator[tuple[Job, dict]]:
    """Run the jobs as Ray tasks, one CPU each (REP-13).

    Parameters
    ----------
    jobs : sequence of Job
    address : str
        ``"local"`` starts (or reuses) a Ray instance on this machine with
        ``workers`` CPUs; anything else is passed to ``ray.init(address=...)``
        (e.g. ``"auto"`` or ``"ray://head:10001"``).  A Ray instance already
        initialised in this process is reused as it is.
    workers : int, optional
        CPUs of a local instance (default: all).

    Raises
    ------
    ConfigError
        REP-13 if Ray is not installed.
    """
    try:
        import ray
    except ModuleNotFoundError:
        raise ConfigError("REP-13", "Ray is not installed; install the extra: pip install 'xol[ray]'",
                          None, has_value=False) from None
    if not ray.is_initialized():
        if address == "local":
            ray.init(num_cpus=workers or default_workers(), include_dashboard=False,
                     log_to_driver=False, configure_logging=False)
        else:
            ray.init(address=address, log_to_driver=False, configure_logging=False)
    task = ray.remote(num_cpus=1, max_retries=2)(run_job)
    pending = {task.remote(job): job for job in jobs}
    try:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                job = pending.pop(ref)
                yield job, ray.get(ref)
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
