"""The results folder: one file per job, written atomically; what counts as finished (REP-10, REP-11).

Layout of ``OUT`` (default ``results/reproduce/<preset>``)::

    experiment.json        the sweep (Experiment.as_dict), written first
    jobs/<job.name>.json   one result per (method, gamma, seed)
    summary.csv            block rates, mean and spread across seeds
    blocks.csv             block rates per seed
    figures/*.png          Figs. 6-9 and 16 in the paper's style
    report.md              the claims, the verdicts, the numbers
    run.json               how the last run went (executor, workers, wall time)

A result file is written to a temporary file in the same folder, flushed
and fsynced, then renamed over its final name with :func:`os.replace`, so a
reader sees either no file or a whole one, even after ``kill -9`` (REP-10).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from .experiment import JOB_FORMAT, Experiment, Job

__all__ = ["write_json_atomic", "write_text_atomic", "job_path", "load_result", "is_finished", "finished_jobs",
           "remove_partial", "TMP_PREFIX"]

#: Prefix of the temporary files of :func:`write_json_atomic`; never a result.
TMP_PREFIX = ".tmp-"


def write_json_atomic(path: Path | str, data: Any) -> Path:
    """Write ``data`` as JSON to ``path`` atomically: temp file, fsync, ``os.replace`` (REP-10).

    The whole text is made before the temporary file is opened, so data
    that cannot be written as JSON leaves nothing behind.
    """
    return write_text_atomic(path, json.dumps(data, indent=1, sort_keys=True) + "\n")


def write_text_atomic(path: Path | str, text: str) -> Path:
    """Write ``text`` to ``path`` atomically (REP-10).

    To a temporary file in the same folder, flushed and fsynced, renamed
    over ``path`` with :func:`os.replace`; then the folder is fsynced so the
    new name survives a crash.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=TMP_PREFIX + path.name + ".", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)
    return path


def job_path(out: Path | str, job: Job) -> Path:
    """Where the result of ``job`` lives (REP-10)."""
    return Path(out) / "jobs" / f"{job.name}.json"


def load_result(path: Path | str, job: Job) -> dict | None:
    """The result stored at ``path`` if it is a whole, valid result of ``job``; else None (REP-11).

    Valid means: it parses as JSON, has this module's format tag, names the
    same method, gamma and seed, carries the digest of ``job.config``, and
    has one block per ``job.config.block`` trials (all of them, or fewer
    with status ``memory_exceeded``).
    """
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("format") != JOB_FORMAT:
        return None
    if (data.get("method"), data.get("gamma"), data.get("seed")) != (job.method, job.gamma, job.seed):
        return None
    if data.get("digest") != job.config.digest():
        return None
    blocks = data.get("blocks")
    if not isinstance(blocks, list):
        return None
    if data.get("status") == "complete":
        if len(blocks) != job.config.blocks:
            return None
    elif data.get("status") != "memory_exceeded":
        return None
    if any(not isinstance(b, dict) or b.get("trials") != job.config.block for b in blocks):
        return None
    return data


def is_finished(out: Path | str, job: Job) -> bool:
    """Whether ``job`` has a valid result in ``out`` (REP-11)."""
    return load_result(job_path(out, job), job) is not None


def finished_jobs(out: Path | str, exp: Experiment) -> dict[Job, dict]:
    """The jobs of ``exp`` with a valid result in ``out``, with their results."""
    found = {}
    for job in exp.jobs():
        data = load_result(job_path(out, job), job)
        if data is not None:
            found[job] = data
    return found


def remove_partial(out: Path | str) -> list[Path]:
    """Delete the temporary files a killed run left behind; return them (REP-11)."""
    removed = []
    for sub in (Path(out), Path(out) / "jobs", Path(out) / "figures"):
        if sub.is_dir():
            for p in sub.glob(TMP_PREFIX + "*"):
                p.unlink(missing_ok=True)
                removed.append(p)
    return removed
