"""The results folder: one file per job, written atomically; what counts as finished (REP-10, REP-11).

Layout of ``OUT`` (default ``results/reproduce/<preset>``)::

    experiment.json        the sweep (Experiment.as_dict), written first
    jobs/<job.name>.json   one result per (method, gamma, seed), as each job finishes
    jobs.jsonl.gz          the packed results: the job files of a finished sweep (REP-10b)
    summary.csv            block rates, mean and spread across seeds
    blocks.csv             block rates per seed
    figures/*.png          Figs. 6-9 and 16 in the paper's style
    report.md              the claims, the verdicts, the numbers
    run.json               how the last run went (executor, workers, wall time)
    .lock                  held (``fcntl.flock``) by the one run writing here (REP-18)
    replaced/<UTC time>/   an earlier sweep's files, set aside by ``--new`` (REP-19)

A result file is written to a temporary file in the same folder, flushed
and fsynced, then renamed over its final name with :func:`os.replace`, so a
reader sees either no file or a whole one, even after ``kill -9`` (REP-10).

A finished sweep's job files are *packed* (REP-10b, :func:`pack_folder`):
one gzip file of one JSON line per job, sorted by job name and written
byte for byte the same for the same results, so that a committed run is
one file that does not change when nothing in it does.  Every reader
(:func:`stored`, and through it :func:`finished_jobs`, :func:`invalid_jobs`,
a resumed run) reads both: a loose file, written later, stands before the
packed copy of the same job.
"""

from __future__ import annotations

import fcntl
import gzip
import io
import json
import os
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

from xol.errors import ConfigError, is_whole

from .experiment import JOB_FORMAT, Experiment, Job

__all__ = [
    "write_json_atomic",
    "write_text_atomic",
    "write_bytes_atomic",
    "pack_bytes",
    "job_path",
    "load_result",
    "check_result",
    "is_finished",
    "finished_jobs",
    "invalid_jobs",
    "remove_partial",
    "TMP_PREFIX",
    "FolderLock",
    "FolderInUse",
    "check_digest",
    "claim_folder",
    "read_experiment",
    "set_aside",
    "set_aside_stale",
    "STALE",
    "PACK",
    "stored",
    "stored_results",
    "pack_folder",
]

#: Prefix of the temporary files of :func:`write_json_atomic`; never a result.
TMP_PREFIX = ".tmp-"


def write_json_atomic(path: Path | str, data: Any) -> Path:
    """Write ``data`` as JSON to ``path`` atomically: temp file, fsync, ``os.replace`` (REP-10).

    The whole text is made before the temporary file is opened, so data
    that cannot be written as JSON leaves nothing behind.
    """
    return write_text_atomic(path, json.dumps(data, indent=1, sort_keys=True) + "\n")


def write_text_atomic(path: Path | str, text: str) -> Path:
    """Write ``text`` to ``path`` atomically, UTF-8 (REP-10): :func:`write_bytes_atomic`."""
    return write_bytes_atomic(path, text.encode("utf-8"))


def write_bytes_atomic(path: Path | str, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (REP-10).

    To a temporary file in the same folder, flushed and fsynced, renamed
    over ``path`` with :func:`os.replace`; then the folder is fsynced so the
    new name survives a crash.

    Raises
    ------
    OSError
        Naming ``path`` as its ``filename`` when the system's error names
        no file (a full disk reports ``ENOSPC`` on a write or an fsync,
        with no name); the temporary file is removed (REP-10a).
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=TMP_PREFIX + path.name + ".", dir=path.parent)
    except OSError as exc:
        raise _naming(exc, path) from exc
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError):
            raise _naming(exc, path) from exc
        raise
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)
    return path


def _naming(exc: OSError, path: Path) -> OSError:
    """``exc`` itself if it names a file, else the same error naming ``path`` (REP-10a)."""
    if exc.filename is not None:
        return exc
    return type(exc)(exc.errno, exc.strerror or str(exc), str(path))


def job_path(out: Path | str, job: Job) -> Path:
    """Where the result of ``job`` lives (REP-10)."""
    return Path(out) / "jobs" / f"{job.name}.json"


def load_result(path: Path | str, job: Job) -> dict | None:
    """The result stored at ``path`` if it is a whole, valid result of ``job``; else None (REP-11).

    Valid means what :func:`check_result` checks; a missing, unreadable or
    invalid file is None, and the job is run again.
    """
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except (OSError, ValueError, RecursionError):
        return None
    return data if check_result(data, job) is None else None


#: The counts of a block: its trials, each outcome (REP-6), decisions and physics steps.
BLOCK_FIELDS = ("trials", "success", "intercept", "timeout", "short_pass", "decisions", "steps")
_OUTCOMES = ("success", "intercept", "timeout", "short_pass")


def _count(value: Any) -> bool:
    return is_whole(value) and value >= 0


def check_result(data: Any, job: Job) -> str | None:
    """Why ``data`` is not a valid result of ``job``, or None if it is (REP-11).

    The schema of a job file (``xol.reproduce.job/1``): a JSON object with
    this format tag; the job's method, gamma and seed; the digest of
    ``job.config``; ``status`` ``complete`` (one block per ``job.config.block``
    trials, all of them) or ``memory_exceeded`` (fewer); ``blocks``, a list of
    objects with exactly the ``BLOCK_FIELDS``, each a whole number >= 0;
    ``decisions`` and ``steps``, whole numbers.  Its invariants: each block
    has ``job.config.block`` trials and its four outcome counts sum to them
    (so no rate exceeds 100 % and a TimeOut count is never negative); a
    block's decisions are at least its trials (a trial takes at least one);
    the totals equal the sums over the blocks.
    """
    if not isinstance(data, dict) or data.get("format") != JOB_FORMAT:
        return "not a job file of this format"
    if (data.get("method"), data.get("gamma"), data.get("seed")) != (job.method, job.gamma, job.seed):
        return "another job's result"
    if not job.config.accepts(data.get("digest"), job.method):  # REP-3b: or a legacy digest still valid for it
        return STALE
    blocks = data.get("blocks")
    if not isinstance(blocks, list):
        return "no list of blocks"
    status = data.get("status")
    if status == "complete":
        if len(blocks) != job.config.blocks:
            return f"{len(blocks)} blocks instead of {job.config.blocks}"
    elif status == "memory_exceeded":
        if len(blocks) >= job.config.blocks:
            return "memory_exceeded with every block"
    else:
        return f"unknown status {status!r:.40}"
    for k, b in enumerate(blocks):
        if not isinstance(b, dict) or set(b) != set(BLOCK_FIELDS):
            return f"block {k} has not the fields {BLOCK_FIELDS}"
        if not all(_count(b[f]) for f in BLOCK_FIELDS):
            return f"block {k} has a count that is not a whole number >= 0"
        if b["trials"] != job.config.block:
            return f"block {k} has {b['trials']} trials instead of {job.config.block}"
        if sum(b[f] for f in _OUTCOMES) != b["trials"]:
            return f"block {k}'s outcomes do not sum to its trials"
        if b["decisions"] < b["trials"]:
            return f"block {k} has fewer decisions than trials"
    for total in ("decisions", "steps"):
        if data.get(total) != sum(b[total] for b in blocks):
            return f"{total} is not the sum over the blocks"
    return None


#: The packed results of a folder (REP-10b): gzip, one ``{"name": ..., "result": ...}`` JSON line per job.
PACK = "jobs.jsonl.gz"

#: :func:`check_result`'s reason for a result of another job configuration (REP-3, REP-3b).
STALE = "another configuration's result (digest): a run does it again, the old file kept under replaced/ (REP-3b)"

#: ``{pack path: ((mtime_ns, size), {name: result or the reason it is unreadable})}``: a pack is read once.
_PACKS: dict[str, tuple[tuple[int, int], dict[str, Any]]] = {}


class _Unreadable(str):
    """Why an entry of a pack could not be read (kept in place of its result)."""


def _pack(out: Path | str) -> dict[str, Any]:
    """The entries of ``out``'s pack by job name ({} without one); an unreadable pack is one entry, ``""``."""
    path = Path(out) / PACK
    try:
        st = path.stat()
    except OSError:
        return {}
    key = (st.st_mtime_ns, st.st_size)
    cached = _PACKS.get(str(path))
    if cached is not None and cached[0] == key:
        return cached[1]
    entries: dict[str, Any] = {}
    try:
        with gzip.open(path, "rt", encoding="utf-8") as fh:
            for n, line in enumerate(fh, 1):
                try:
                    item = json.loads(line)
                    name = item["name"]
                    if not isinstance(name, str):
                        raise TypeError(name)
                    entries[name] = item["result"]
                except (ValueError, KeyError, TypeError, RecursionError) as exc:
                    entries[f"{PACK}:{n}"] = _Unreadable(f"unreadable line {n} ({type(exc).__name__})")
    except (OSError, EOFError, ValueError) as exc:  # a damaged gzip stream
        entries[""] = _Unreadable(f"unreadable pack ({type(exc).__name__})")
    _PACKS[str(path)] = (key, entries)
    return entries


def stored(out: Path | str, job: Job) -> tuple[Any, str | None]:
    """What ``out`` holds for ``job``: ``(data, None)``, ``(None, why unreadable)``, or ``(None, None)`` (REP-10b).

    The loose file ``jobs/<name>.json`` stands before the pack's entry of the
    same name; the data is not yet checked (:func:`check_result`).
    """
    path = job_path(out, job)
    if path.exists():
        try:
            return json.loads(path.read_text(encoding="utf-8")), None
        except (OSError, ValueError, RecursionError) as exc:
            return None, f"unreadable ({type(exc).__name__})"
    data = _pack(out).get(job.name)
    if isinstance(data, _Unreadable):
        return None, str(data)
    return data, None


def stored_results(out: Path | str) -> dict[str, Any]:
    """Every result ``out`` holds, by job name, packed and loose (a loose file first), unchecked (REP-10b).

    An unreadable loose file or pack line is left out; for the docs and other
    readers that take a folder as it is.
    """
    found = {k: v for k, v in _pack(out).items() if not isinstance(v, _Unreadable)}
    jobs = Path(out) / "jobs"
    if jobs.is_dir():
        for path in sorted(jobs.glob("*.json")):
            try:
                found[path.stem] = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, ValueError, RecursionError):
                continue
    return dict(sorted(found.items()))


def is_finished(out: Path | str, job: Job) -> bool:
    """Whether ``job`` has a valid result in ``out``, loose or packed (REP-11, REP-10b)."""
    data, _ = stored(out, job)
    return data is not None and check_result(data, job) is None


def finished_jobs(out: Path | str, exp: Experiment) -> dict[Job, dict]:
    """The jobs of ``exp`` with a valid result in ``out`` (loose or packed), with their results."""
    found = {}
    for job in exp.jobs():
        data, _ = stored(out, job)
        if data is not None and check_result(data, job) is None:
            found[job] = data
    return found


def invalid_jobs(out: Path | str, exp: Experiment) -> dict[Job, str]:
    """The jobs of ``exp`` whose stored result (loose or packed) is not a valid one, with the reason (REP-11).

    They are run again; the CLI names them, so a corrupt file is reported
    and never counted.
    """
    bad = {}
    for job in exp.jobs():
        data, why = stored(out, job)
        if why is None and data is not None:
            why = check_result(data, job)
        if why is not None:
            bad[job] = why
    broken = _pack(out).get("")
    if broken is not None and exp.jobs():
        bad.setdefault(exp.jobs()[0], str(broken))
    return bad


def pack_bytes(results: dict[str, Any]) -> bytes:
    """The pack of ``results`` (job name -> result): the same bytes for the same results (REP-10b).

    Lines sorted by name, keys sorted, no gzip time stamp or file name.
    """
    buf = io.BytesIO()
    with gzip.GzipFile(fileobj=buf, mode="wb", mtime=0, filename="", compresslevel=9) as gz:
        for name in sorted(results):
            line = json.dumps({"name": name, "result": results[name]}, sort_keys=True, separators=(",", ":"))
            gz.write(line.encode("utf-8") + b"\n")
    return buf.getvalue()


def pack_folder(out: Path | str, *, lock: bool = True) -> tuple[int, int]:
    """Pack ``out``'s loose job files into ``out/jobs.jsonl.gz``; return ``(packed, loose files removed)`` (REP-10b).

    The pack is the old pack's entries with every readable loose file
    merged in (a loose file replaces the entry of its name), written
    atomically (:func:`write_bytes_atomic`); only then are the loose files
    it holds removed, so a crash at any point loses nothing.  An unreadable
    loose file is left where it is.  With ``lock`` it takes the folder's lock
    (REP-18); False if the caller holds it.
    """
    out = Path(out)
    if lock:
        with FolderLock(out):
            return pack_folder(out, lock=False)
    results = {k: v for k, v in _pack(out).items() if not isinstance(v, _Unreadable)}
    loose: list[Path] = []
    replaced: dict[str, Any] = {}
    jobs = out / "jobs"
    if jobs.is_symlink() or (out / PACK).is_symlink():  # a borrowed folder's files: never moved or replaced here
        return len(results), 0
    for path in sorted(jobs.glob("*.json")) if jobs.is_dir() else []:
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError, RecursionError):
            continue
        old = results.get(path.stem)
        if (
            isinstance(old, dict)
            and old != data
            and not (isinstance(data, dict) and old.get("digest") == data.get("digest"))
        ):
            replaced[path.stem] = old  # another configuration's result (or a non-result): kept (REP-3b), never dropped
        results[path.stem] = data
        loose.append(path)
    if not loose:
        return len(results), 0
    if replaced:
        write_bytes_atomic(_replaced_folder(out) / PACK, pack_bytes(replaced))
    write_bytes_atomic(out / PACK, pack_bytes(results))
    for path in loose:
        path.unlink()
    if jobs.is_dir() and not any(jobs.iterdir()):
        jobs.rmdir()
    return len(results), len(loose)


def remove_partial(out: Path | str) -> list[Path]:
    """Delete the temporary files a killed run left behind; return them (REP-11)."""
    removed = []
    for sub in (Path(out), Path(out) / "jobs", Path(out) / "figures"):
        if sub.is_dir():
            for p in sub.glob(TMP_PREFIX + "*"):
                p.unlink(missing_ok=True)
                removed.append(p)
    return removed


class FolderInUse(ConfigError):
    """Another live run holds the results folder (REP-18)."""


class FolderLock:
    """An exclusive lock on a results folder, held while a run writes there (REP-18).

    ``fcntl.flock`` on ``OUT/.lock``: the kernel releases it when the holder
    ends, however it ends (``kill -9`` included), so a lock is never left
    behind by a dead run and never needs breaking by hand.  The file says
    which process holds it (pid, host, start time), for the message.  The
    workers of the pool and of Ray never inherit it (``spawn`` passes no
    descriptors).

    Raises
    ------
    FolderInUse
        On ``acquire`` when a live process holds the lock.
    """

    def __init__(self, out: Path | str) -> None:
        self.path = Path(out) / ".lock"
        self._fd: int | None = None

    def acquire(self) -> FolderLock:
        """Take the lock without waiting and record this process in the lock file; return ``self``.

        Raises :class:`FolderInUse` (REP-18) if another process holds it.
        """
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            try:
                holder = os.pread(fd, 200, 0).decode("utf-8", "replace").strip() or "unknown"
            finally:
                os.close(fd)
            raise FolderInUse(
                "REP-18",
                f"{self.path.parent} is in use by another run ({holder}); wait for it to end or choose another --out",
                None,
                has_value=False,
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(
            fd,
            f"pid {os.getpid()} on {os.uname().nodename}, since "
            f"{time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}\n".encode(),
            0,
        )
        self._fd = fd
        return self

    def release(self) -> None:
        """Release the lock by closing its file; does nothing if it is not held."""
        if self._fd is not None:
            os.close(self._fd)  # closing the descriptor releases the flock
            self._fd = None

    def __enter__(self) -> FolderLock:
        return self.acquire()

    def __exit__(self, *exc: Any) -> None:
        self.release()


def read_experiment(out: Path | str) -> Experiment | None:
    """The sweep recorded in ``out/experiment.json``; None if there is none (REP-19).

    Raises
    ------
    ConfigError
        REP-19 if the file exists but is not a readable sweep.
    """
    path = Path(out) / "experiment.json"
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise ConfigError("REP-19", f"cannot read {path}: {exc.strerror}", None, has_value=False) from None
    try:
        return Experiment.from_dict(json.loads(text))
    except ConfigError as exc:
        raise ConfigError("REP-19", f"{path} records an invalid sweep ({exc})", None, has_value=False) from None
    except (ValueError, KeyError, TypeError, AttributeError, RecursionError):
        raise ConfigError(
            "REP-19",
            f"{path} is corrupt (not a sweep's JSON); move it away, or use --new to set the folder's files aside",
            None,
            has_value=False,
        ) from None


def recorded_digest(out: Path | str) -> str | None:
    """The configuration digest ``out/experiment.json`` records, or None if it records none (REP-19)."""
    try:
        data = json.loads((Path(out) / "experiment.json").read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError):
        return None  # no file, or a corrupt one: read_experiment names it
    digest = data.get("digest") if isinstance(data, dict) else None
    return digest if isinstance(digest, str) else None


def check_digest(out: Path | str, exp: Experiment) -> None:
    """Refuse a folder whose sweep was recorded under another configuration digest (REP-19).

    The job configuration's fields can be equal while the digest is not:
    a learner's or the simulator's defaults changed since the folder was
    made (REP-3a).  Its job files are then another configuration's
    results; resuming would run every job again over them and a report
    would count none, so the folder is refused and left as it is.

    Raises
    ------
    ConfigError
        REP-19, naming both digests.
    """
    digest = recorded_digest(out)
    if digest is not None and not exp.job.accepts(digest):  # REP-3b: a legacy digest, its jobs checked each
        raise ConfigError(
            "REP-19",
            f"{out} holds a sweep made under configuration digest {digest}, and this code's is "
            f"{exp.job.digest()} (a learner's or the simulator's defaults changed): its job files are "
            "another configuration's results; keep the folder as it is and choose another --out, "
            "or use --new to set its files aside and rerun",
            None,
            has_value=False,
        )


def set_aside(out: Path | str) -> Path | None:
    """Move an earlier sweep's files into ``out/replaced/<UTC time>/``; return that folder (REP-19).

    Nothing is deleted: ``experiment.json``, ``run.json``, the outputs and
    ``jobs/`` move as they are.
    """
    out = Path(out)
    names = ["experiment.json", "run.json", "summary.csv", "blocks.csv", "report.md", "jobs", PACK, "figures"]
    present = [n for n in names if (out / n).exists()]
    if not present:
        return None
    dest = _replaced_folder(out)
    for n in present:
        shutil.move(str(out / n), str(dest / n))
    return dest


def _replaced_folder(out: Path) -> Path:
    """A new folder ``out/replaced/<UTC time>[.k]/`` (REP-19)."""
    dest = out / "replaced" / time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    k = 1
    while dest.exists():
        dest = dest.with_name(dest.name.split(".")[0] + f".{k}")
        k += 1
    dest.mkdir(parents=True)
    return dest


def set_aside_stale(out: Path | str, exp: Experiment) -> Path | None:
    """Move ``exp``'s loose job files of another configuration into ``out/replaced/<UTC time>/jobs/`` (REP-3b).

    They are results of a configuration this code no longer runs (a learner's
    default changed, :data:`~xol.sim.reproduce.experiment.LEGACY_DEFAULTS`);
    their jobs run again, and the old files are kept, not written over.  A
    packed one stays in the pack until :func:`pack_folder` replaces it, which
    keeps it the same way.  Through a symlinked ``jobs/`` (REP-10b) they go
    to the ``replaced/`` beside the folder it points to, which holds them.
    Returns the folder they went to, or None if there were none.
    """
    out = Path(out)
    home = (out / "jobs").resolve().parent  # a symlinked jobs/ (REP-10b): the files live where it points
    stale = []
    for job in exp.jobs():
        path = job_path(out, job)
        if path.exists():
            data, why = stored(out, job)
            if why is None and check_result(data, job) == STALE:
                stale.append(path)
    if not stale:
        return None
    dest = _replaced_folder(home) / "jobs"
    dest.mkdir()
    for path in stale:
        shutil.move(str(path), str(dest / path.name))
    return dest.parent


def claim_folder(out: Path | str, exp: Experiment, *, new: bool = False) -> Path | None:
    """Make ``out`` the folder of ``exp``, or refuse (REP-19); call it with the folder's lock held.

    A folder holds the results of one job configuration (one digest,
    REP-3).  If ``out`` records no sweep, or one with the same job
    configuration (other methods, gammas or seeds: the finished jobs stay
    valid and are reused), nothing is moved.  If it records another job
    configuration, a ConfigError refuses.  With ``new`` whatever the folder
    holds (even a corrupt ``experiment.json``) is set aside first
    (:func:`set_aside`) and that folder returned.
    """
    if new:
        return set_aside(out)
    recorded = read_experiment(out)
    if recorded is None:
        return None
    if recorded.job == exp.job or _pins_legacy(recorded.job, exp.job):
        check_digest(out, exp)
        return None
    raise ConfigError(
        "REP-19",
        f"{out} holds another sweep ({describe(recorded)}; asked: {describe(exp)}); "
        "continue it with --resume, choose another --out, or use --new to set its files "
        "aside and start this one",
        None,
        has_value=False,
    )


def _pins_legacy(recorded: Any, asked: Any) -> bool:
    """Whether ``asked`` is ``recorded`` with some fields stated at their legacy old default (REP-3b).

    A study that pins a changed default's old value (``parp-level``) asks
    for the configuration its folder was made under, stated explicitly.
    """
    from .experiment import LEGACY_DEFAULTS

    extra = set(asked.learner) - set(recorded.learner)
    return (
        bool(extra)
        and extra <= set(LEGACY_DEFAULTS)
        and set(recorded.learner) <= set(asked.learner)
        and recorded.replace(learner=asked.learner) == asked
    )


def describe(exp: Experiment) -> str:
    """A sweep in a few words, for messages."""
    gam = ",".join(f"{g:g}" for g in exp.gammas)
    return (
        f"{exp.name}: {len(exp.seeds)} seeds, {exp.job.trials} trials in blocks of {exp.job.block}, "
        f"methods {','.join(exp.methods)}, gammas {gam}, digest {exp.job.digest()}"
    )
