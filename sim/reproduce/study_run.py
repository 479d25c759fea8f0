"""Run a study into a folder: every variant a sweep of its own in ``OUT/<variant>/``, one pool for all (STU-6).

:func:`run_study` claims each variant's folder as :func:`~xol.sim.reproduce.run.run_experiment`
claims one (REP-19), skips the jobs with a valid result (REP-11), and runs
the rest on one executor, seed-major across the variants so that a study
stopped part-way covers every row with its first seeds.  Each result is
written atomically into its variant's folder as it arrives, so an
interrupted study resumes where it stopped.  Then every variant's own
outputs (REP-6, REP-15) and the study's report (STU-5) are regenerated from
the job files.
"""

from __future__ import annotations

from pathlib import Path

from xol.errors import ConfigError

from .run import progress_bar, run_jobs, write_outputs
from .store import (
    FolderLock,
    claim_folder,
    invalid_jobs,
    is_finished,
    remove_partial,
    set_aside_stale,
    write_json_atomic,
)
from .study import Study, Variant, read_study, study_jobs, variant_experiment

__all__ = ["run_study", "claim_study", "chosen_variants", "write_study_outputs", "invalid_study_jobs"]


def chosen_variants(st: Study, names: list[str] | None) -> list[Variant]:
    """The variants ``names`` asks for, in row order, with the baseline always among them (STU-6).

    The baseline runs with any row: the borrowing variants read it (STU-4)
    and every row is read beside it.
    """
    if not names:
        return list(st.variants)
    wanted = {st.variant(n).name for n in names} | {"default"}
    return [v for v in st.variants if v.name in wanted]


def claim_study(out: Path | str, st: Study) -> None:
    """Make ``out`` the folder of study ``st``, or refuse: a folder holds one study (STU-6).

    The seeds may differ from the recorded ones (finished jobs stay valid);
    another study's name, or another baseline job configuration, is refused.
    """
    recorded = read_study(out)
    if recorded is None:
        return
    if recorded["name"] != st.name or not st.base.job.accepts(recorded.get("base", {}).get("digest")):  # REP-3b
        raise ConfigError(
            "STU-6",
            f"{out} holds another study ({recorded['name']}, baseline digest {recorded.get('base', {}).get('digest')}; "
            f"asked: {st.name}, {st.base.job.digest()}); choose another --out",
            None,
            has_value=False,
        )


def run_study(
    st: Study,
    out: Path | str,
    *,
    variants: list[str] | None = None,
    executor: str = "pool",
    workers: int | None = None,
    ray_address: str | None = None,
    progress: bool = True,
    outputs: bool = True,
) -> dict:
    """Run every unfinished job of the study's chosen variants into ``out`` (STU-6).

    Parameters
    ----------
    st : Study
    out : path
        The study's folder: ``study.json``, ``study.md``, ``study.csv``,
        ``figures/`` and one sweep folder per variant.
    variants : list of str, optional
        Names of the rows to run (the baseline always runs); default all.
    executor, workers, ray_address, progress
        As :func:`~xol.sim.reproduce.run.run_experiment`.
    outputs : bool
        Regenerate every variant's outputs and the study's report at the end.

    Returns
    -------
    dict
        The ``run.json`` record of the study: executor, workers, jobs ran and
        skipped, wall seconds.

    Raises
    ------
    ConfigError
        STU-6 if ``out`` holds another study; REP-18 if another live run
        holds it; REP-19 if a variant's folder records another sweep.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with FolderLock(out):
        claim_study(out, st)
        chosen = chosen_variants(st, variants)
        folders = {}
        done = 0
        for v in chosen:
            exp = variant_experiment(st, v)
            folder = out / v.name
            folder.mkdir(exist_ok=True)
            claim_folder(folder, exp)
            remove_partial(folder)
            set_aside_stale(folder, exp)  # REP-3b: results of a changed default are kept, not written over
            write_json_atomic(folder / "experiment.json", exp.as_dict())
            folders[v.name] = folder
        write_json_atomic(out / "study.json", st.as_dict())
        todo = []
        for v, job in study_jobs(st, chosen):
            if is_finished(folders[v.name], job):
                done += 1
            else:
                todo.append((v, job))
        where = {job: folders[v.name] for v, job in todo}
        bar = lambda: progress_bar(len(todo) + done, done, progress, f"--study {st.name}")  # noqa: E731
        jobs = [job for _, job in todo]
        run = run_jobs(
            jobs, where.__getitem__, executor=executor, workers=workers, ray_address=ray_address, bar=bar, skipped=done
        )
        write_json_atomic(out / "run.json", run)
        if outputs:
            write_study_outputs(st, out, lock=False)
        return run


def write_study_outputs(st: Study, out: Path | str, *, lock: bool = True) -> dict:
    """Regenerate every variant's outputs that has a folder, and the study's report (STU-5), from the job files.

    With ``lock`` (the default) it holds the study folder's lock while it
    writes, as a sweep's ``--report-only`` does (REP-18, STU-6a); False if
    the caller holds it.

    Raises
    ------
    FolderInUse
        REP-18 if another live run holds the folder.
    """
    from .study_report import write_study_report

    out = Path(out)
    if lock:
        with FolderLock(out):
            return write_study_outputs(st, out, lock=False)
    for v in st.variants:
        folder = out / v.name
        if (folder / "experiment.json").exists():
            write_outputs(variant_experiment(st, v), folder)
    return write_study_report(st, out)


def invalid_study_jobs(st: Study, out: Path | str) -> dict[str, str]:
    """``variant/job`` -> reason, for every job file of the study that exists but is not a valid result (REP-11a).

    As for a sweep, such a file does not count and its job runs again; the
    CLI names them (STU-6a).
    """
    out = Path(out)
    bad = {}
    for v in st.variants:
        folder = out / v.name
        if folder.is_dir():
            for job, why in invalid_jobs(folder, variant_experiment(st, v)).items():
                bad[f"{v.name}/{job.name}"] = why
    return bad
