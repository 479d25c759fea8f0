"""Where jobs run: in this process, on a local process pool, or on Ray (REP-13).

Each executor takes a list of jobs and yields ``(job, result)`` as jobs
finish, in whatever order they finish; every one of them calls the same
:func:`~xol.sim.reproduce.jobs.run_job` and nothing else, so a job's result
does not depend on the executor (REP-1).  There is no scheduler here: the
pool is :class:`concurrent.futures.ProcessPoolExecutor`, the cluster is Ray's
(``ray.remote`` tasks and a ``ray.wait`` loop).  Ray is an optional extra,
imported only when asked for.

Workers never outlive the run (REP-13b): each pool worker asks the Linux
kernel, in its initializer, for SIGKILL when its parent dies
(``prctl(PR_SET_PDEATHSIG)`` through ctypes), so ``kill -TERM`` or
``kill -KILL`` of the main process alone ends its workers too; on other
systems a daemon thread polls the parent's pid each second instead.  A job's
error crosses back as the same exception (the errors pickle, ERR-2); Ray's
wrapper ``RayTaskError`` is unwrapped, so the user sees the same one-line
message from the pool, from Ray and in-process.
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import socket
import sys
import threading
import time
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait

from xol.errors import ConfigError

from .experiment import Job
from .jobs import run_job

__all__ = ["run_serial", "run_pool", "run_ray", "default_workers", "resolve_ray_address", "RAY_CONNECT_TIMEOUT_S"]

#: Seconds to wait for a Ray cluster's address to answer before giving up (REP-13c).
RAY_CONNECT_TIMEOUT_S = 10.0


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


_PR_SET_PDEATHSIG = 1


def _worker_init(parent: int) -> None:
    """Initializer of every pool worker: ignore Ctrl-C, and end when the parent ends (REP-13b)."""
    # Ctrl-C goes to the whole process group; the parent alone handles it,
    # so a worker is never interrupted half-way through building a result.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if not _die_with_parent(parent):
        threading.Thread(target=_watch_parent, args=(parent,), daemon=True, name="xol-parent-watch").start()


def _die_with_parent(parent: int) -> bool:
    """Ask Linux for SIGKILL when the parent dies; False where prctl is not available."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) != 0:
            return False
    except (OSError, AttributeError):  # pragma: no cover - a libc without prctl
        return False
    if os.getppid() != parent:  # the parent died before the request: end now
        os._exit(1)
    return True


def _watch_parent(parent: int) -> None:  # pragma: no cover - used where prctl is missing
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(1)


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
    pool = ProcessPoolExecutor(
        max_workers=workers, mp_context=context, initializer=_worker_init, initargs=(os.getpid(),)
    )
    todo = list(jobs)[::-1]
    running: dict[Future, Job] = {}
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


def resolve_ray_address(address: str | None) -> str:
    """The Ray address to use: ``address`` if given, else ``$RAY_ADDRESS``, else ``"local"`` (REP-13c).

    >>> resolve_ray_address("ray://head:10001")
    'ray://head:10001'
    """
    if address:
        return address
    return os.environ.get("RAY_ADDRESS") or "local"


def _check_reachable(address: str, timeout: float) -> None:
    """Refuse an address whose host does not answer within ``timeout`` seconds (REP-13c).

    ``ray.init`` retries an unreachable GCS without end; a TCP connection
    attempt first turns that into one line.  ``auto`` and ``local`` are
    left to Ray, which answers them at once.
    """
    if address in ("auto", "local"):
        return
    hostport = address.split("://", 1)[-1].rstrip("/")
    host, sep, port = hostport.rpartition(":")
    if not sep or not port.isdigit():
        raise ConfigError("REP-13", "a Ray address must be 'local', 'auto' or HOST:PORT (or ray://HOST:PORT)", address)
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout).close()
    except OSError as exc:
        raise ConfigError(
            "REP-13",
            f"no Ray cluster answers at {address} within {timeout:g} s ({exc.strerror or type(exc).__name__})",
            None,
            has_value=False,
        ) from None


def run_ray(jobs: Sequence[Job], address: str | None, workers: int | None = None) -> Iterator[tuple[Job, dict]]:
    """Run the jobs as Ray tasks, one CPU each (REP-13).

    Parameters
    ----------
    jobs : sequence of Job
    address : str or None
        ``"local"`` starts (or reuses) a Ray instance on this machine with
        ``workers`` CPUs; anything else is passed to ``ray.init(address=...)``
        (e.g. ``"auto"``, ``"head:6379"`` or ``"ray://head:10001"``); None
        means ``$RAY_ADDRESS``, else local (:func:`resolve_ray_address`).  A
        Ray instance already initialised in this process is reused as it is.
    workers : int, optional
        CPUs of a local instance (default: all).

    Raises
    ------
    ConfigError
        REP-13 if Ray is not installed, the address does not answer within
        :data:`RAY_CONNECT_TIMEOUT_S`, or Ray cannot connect to it.
    """
    try:
        import ray
    except ModuleNotFoundError:
        raise ConfigError(
            "REP-13", "Ray is not installed; install the extra: pip install 'xol[ray]'", None, has_value=False
        ) from None
    address = resolve_ray_address(address)
    if not ray.is_initialized():
        if address == "local":
            ray.init(
                num_cpus=workers or default_workers(),
                include_dashboard=False,
                log_to_driver=False,
                configure_logging=False,
            )
        else:
            _check_reachable(address, RAY_CONNECT_TIMEOUT_S)
            try:
                ray.init(address=address, log_to_driver=False, configure_logging=False)
            except Exception as exc:  # ConnectionError, RaySystemError, ...: one line either way (CLI-1)
                first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
                raise ConfigError(
                    "REP-13", f"cannot connect to Ray at {address}: {first}", None, has_value=False
                ) from None
    return _ray_stream(ray, jobs)  # connected now, before any progress bar (CLI-1)


def _ray_stream(ray, jobs: Sequence[Job]) -> Iterator[tuple[Job, dict]]:
    task = ray.remote(num_cpus=1, max_retries=2)(run_job)
    pending = {task.remote(job): job for job in jobs}
    try:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                job = pending.pop(ref)
                try:
                    result = ray.get(ref)
                except ray.exceptions.RayTaskError as exc:
                    cause = getattr(exc, "cause", None)
                    if isinstance(cause, Exception):
                        raise cause from None  # the job's own error, one line (ERR-2)
                    raise
                yield job, result
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
