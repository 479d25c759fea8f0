"""What holds a stuck seed: the learner's tables and branches in its last block of trials (REP-17b).

A seed is *stuck* when its late success is at most 10 % (REP-17a).  For
such a job :func:`diagnose_job` reruns it (the job is a pure function of its
configuration, REP-1, so the rerun is the job: its block counts are checked
against the job file) and watches each learner's decisions in the last block
of trials without changing them.  At every decision it notes which branch of
the learner's selection decided (:mod:`xol.sim.reproduce.watch`: Improved
PARP ``clean``, ``lax_cut``, ``strict_cut`` or ``no_rational``; PAPS
``unmarked`` or ``all_marked``).

The *cause* of the failures is the branch that decided most of the
decisions made in the failed trials of that block (:data:`CAUSES`):
``lax_cut`` and ``strict_cut`` -> the γ cut (a smaller, or a larger, γ would
decide otherwise), ``no_rational`` and ``all_marked`` -> the learner (it
found no way to the reward from where it is, or judged every rule there a
penalty rule), ``clean`` and ``unmarked`` -> the task (the learner follows
rules that never led to a penalty, and the trials still fail: the
opponent, the noise, or states the observation does not tell apart).  The
observations where most failed-trial decisions were made are listed with
their table rows and :meth:`~xol.Agent.policy`.

Glossary: ``obs`` a learner's observation, ``branch`` as above.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Hashable
from pathlib import Path
from typing import Any

import numpy as np

from xol.errors import ConfigError, SpecError

from .experiment import Experiment, Job
from .jobs import OUTCOME_KINDS, job_parts, run_trials
from .watch import WATCHED, Watched, branch

__all__ = ["DIAGNOSED", "CAUSES", "branch", "diagnose_job", "stuck_jobs", "diagnose_folder", "STUCK"]

#: The methods diagnosed: those whose selection branches are read (:data:`~xol.sim.reproduce.watch.WATCHED`).
DIAGNOSED = WATCHED

#: Branch that decided most failed-trial decisions -> the cause reported.
CAUSES = {
    "lax_cut": "the γ cut, too lax: it keeps a rational rule that has led to penalties",
    "strict_cut": "the γ cut, too strict: it removed every rational rule",
    "no_rational": "the learner: no rule here has led to a reward",
    "all_marked": "the learner: every rule here is marked a penalty rule",
    "clean": "the task: the rules followed never led to a penalty",
    "unmarked": "the task: the rules followed are not marked",
}

#: A seed whose late success is at most this (%) is stuck (REP-17a).
STUCK = 10.0

#: Observations listed per learner.
TOP = 3


def _row(learner: Any, method: str, obs: Hashable) -> dict:
    row = learner.index.row(obs, create=False)
    out: dict[str, Any] = {"policy": [round(p, 4) for p in learner.policy(obs).values()]}
    if row is None:
        return out
    if method == "paps":
        out.update(
            marked=learner.marked[row].astype(int).tolist(),
            cls=learner.cls[row].tolist(),
            ps_plus=np.round(learner.weights[row], 4).tolist(),
            ps_minus=np.round(learner.weights_minus[row], 4).tolist(),
        )
    else:
        out.update(
            n=learner.n[row].tolist(),
            n_penalty=learner.n_penalty[row].tolist(),
            cls=learner.cls[row].tolist(),
            ps_plus=np.round(learner.weights[row], 4).tolist(),
        )
    return out


def diagnose_job(job: Job, committed: dict | None = None) -> dict:
    """Rerun ``job`` and read its learners' branches in the last block of trials (REP-17b).

    Parameters
    ----------
    job : Job
        A job of a method in :data:`DIAGNOSED`.
    committed : dict, optional
        The job's result file; its block counts must equal the rerun's.

    Returns
    -------
    dict
        ``job`` (method, gamma, seed), ``late_success`` (%, the last
        block), ``outcomes`` of the last block, and per learner ``branches``
        (share of failed-trial decisions per branch), ``cause``, and ``top``
        (the observations of most failed-trial decisions, with their rows).
    """
    from xol.sim.soccer import LEARNERS

    if job.method not in DIAGNOSED:
        raise ConfigError("REP-17b", f"only {DIAGNOSED} are diagnosed", job.method)
    cfg = job.config
    env, learners, trial_seeds = job_parts(job)
    watched = [Watched(le, job.method) for le in learners]
    start = cfg.trials - cfg.block
    blocks: list[Counter] = [Counter() for _ in range(cfg.blocks)]
    failed_at: list[Counter] = [Counter() for _ in watched]
    failed_branch: list[Counter] = [Counter() for _ in watched]
    for t, (kind, _) in enumerate(run_trials(env, watched, trial_seeds)):
        blocks[t // cfg.block][kind] += 1
        for i, w in enumerate(watched):
            if w.on and kind != "success":
                failed_at[i].update(o for o, _ in w.trial)
                failed_branch[i].update(b for _, b in w.trial)
            w.trial = []
            w.on = t + 1 >= start
    if committed is not None:
        for b, (got, want) in enumerate(zip(blocks, committed["blocks"])):
            if any(got[k] != want.get(k, 0) for k in OUTCOME_KINDS):
                raise SpecError(
                    "REP-17b",
                    f"the rerun of {job.name} differs from its job file in block {b} ({dict(got)}); the job file says",
                    want,
                )
    last = blocks[-1]
    out: dict[str, Any] = {
        "job": {"method": job.method, "gamma": job.gamma, "seed": job.seed},
        "late_success": 100.0 * last["success"] / cfg.block,
        "outcomes": dict(last),
        "learners": {},
    }
    for name, learner, at, br in zip(LEARNERS, learners, failed_at, failed_branch):
        total = sum(br.values())
        shares = {b: round(c / total, 4) for b, c in br.most_common()} if total else {}
        cause = CAUSES[max(br, key=lambda b: (br[b], b))] if total else "no failed trial"
        top = [
            {
                "observation": int(o) if isinstance(o, (int, np.integer)) else repr(o),
                "decisions": c,
                **_row(learner, job.method, o),
            }
            for o, c in at.most_common(TOP)
        ]
        out["learners"][name] = {"decisions_in_failed_trials": total, "branches": shares, "cause": cause, "top": top}
    return out


def stuck_jobs(exp: Experiment, results: dict, per_arm: int = 2) -> list[Job]:
    """Up to ``per_arm`` stuck jobs (late success <= :data:`STUCK` %) of each diagnosed arm, lowest seeds first."""
    from .analysis import collect, seed_spread

    rates = collect(exp, results)
    chosen = []
    for arm in exp.arms():
        if arm[0] not in DIAGNOSED or arm not in rates.values:
            continue
        stuck = [seed for seed, v in seed_spread(rates, arm).values if v <= STUCK]
        chosen += [Job(arm[0], arm[1], s, exp.job) for s in sorted(stuck)[:per_arm]]
    return chosen


def diagnose_folder(out: Path, exp: Experiment, results: dict, per_arm: int = 2, progress: bool = False) -> list[dict]:
    """Diagnose the stuck jobs of a results folder into ``OUT/diagnosis/`` (kept: a rerun skips them)."""
    folder = Path(out) / "diagnosis"
    folder.mkdir(exist_ok=True)
    by_job = {(j.method, j.gamma, j.seed): r for j, r in results.items()}
    done = []
    jobs = stuck_jobs(exp, results, per_arm)
    if progress:
        from tqdm.auto import tqdm

        jobs = tqdm(jobs, desc="diagnosing stuck seeds", unit="job")
    for job in jobs:
        path = folder / f"{job.name}.json"
        if path.exists():
            data = json.loads(path.read_text(encoding="utf-8"))
            if exp.job.accepts(data.get("digest"), job.method):  # REP-3b
                done.append(data)
                continue
        data = {**diagnose_job(job, by_job.get((job.method, job.gamma, job.seed))), "digest": exp.job.digest()}
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n", encoding="utf-8")
        tmp.replace(path)
        done.append(data)
    return done
