"""One job of the sweep, as a pure function: :func:`run_job` (REP-1, REP-4, REP-5).

The job builds the soccer env and two learners of its method (one agent
instance per learner, paper §4.1 "two learning agents"), runs
``config.trials`` trials (:func:`run_trials`, the one learning-trial loop of
the soccer learners, which the camera rerun of :mod:`xol.sim.vision.experiment`
runs too) and counts, per block of trials, how each trial ended.  Every random
number comes from one ``numpy.random.SeedSequence`` keyed by the job, so the
result is the same bit for bit whichever process, machine or executor runs it
(REP-1).  Spec ``spec/reproduce.md``; paper §4.1, §4.2.

Glossary: ``ss`` a SeedSequence, ``obs`` the learners' flat observations,
``kind`` the outcome of a trial (success, intercept, timeout, short_pass).
"""

from __future__ import annotations

import os
import socket
import time
from collections import Counter
from collections.abc import Callable, Collection, Iterator, Sequence
from typing import Any

import numpy as np

import xol
from xol.gamma_schedule import gamma_for_trial

from .camera import camera_env
from .experiment import JOB_FORMAT, METHODS, Job, digest_fields, learner_config, learner_configs, learner_options
from .watch import WATCHED, Watched, penalty_rules

__all__ = [
    "run_job",
    "run_trials",
    "job_parts",
    "make_learner",
    "learner_config",
    "learner_configs",
    "streams",
    "OUTCOME_KINDS",
    "ENV_STREAM",
]

#: The four ways a trial ends (spec/soccer.md SOC-12); all but success are penalties.
OUTCOME_KINDS = ("success", "intercept", "timeout", "short_pass")

#: Spawn key of the environment's stream; learners use 1 + their index (REP-4).
ENV_STREAM = 0


def streams(job: Job) -> tuple[np.random.SeedSequence, np.random.SeedSequence, np.random.SeedSequence]:
    """The job's three random streams: environment, learner_0, learner_1 (REP-4).

    The root is ``SeedSequence(seed, spawn_key=(method code, round(1000 * gamma)))``
    (gamma 0 for methods without one); the env stream is its child
    ``ENV_STREAM`` and the learners' are children 1 and 2.  The env stream
    depends on the seed only (spawn key ``(0,)`` of ``SeedSequence(seed)``),
    so every method meets the same noise and the same trials with one seed
    (common random numbers across methods; the comparisons pair by seed).
    """
    env = np.random.SeedSequence(job.seed, spawn_key=(ENV_STREAM,))
    key = (METHODS[job.method], 0 if job.gamma is None else int(round(job.gamma * 1000)))
    root = np.random.SeedSequence(job.seed, spawn_key=(1,) + key)
    learner_0, learner_1 = root.spawn(2)
    return env, learner_0, learner_1


def make_learner(
    method: str,
    gamma: float | None,
    rng: np.random.Generator,
    n_actions: int,
    n_observations: int,
    overrides: tuple = (),
):
    """A learner of ``method`` (:func:`xol.make_learner`).

    Over the soccer task's actions and its declared observation space, with
    the options of ``overrides`` (``JobConfig.learner``, STU-2) that are
    ``method``'s.
    """
    config = learner_options(method, overrides)
    if gamma is not None:
        config["gamma"] = gamma
    return xol.make_learner(method, n_actions, seed=rng, observations=n_observations, **config)


def run_trials(
    env,
    learners: Sequence,
    trial_seeds: Sequence[int],
    *,
    on_step: Callable[[Any, dict], None] | None = None,
    discard: Collection[str] = (),
    gamma: Callable[..., Any] | None = None,
) -> Iterator[tuple[str, int]]:
    """The learning-trial loop of the soccer learners (REP-5): one trial per seed, yielding ``(kind, decisions)``.

    Each trial resets ``env`` with its seed and empties the learners'
    episodes; at every decision each learner acts on its own observation;
    at the outcome both end their episode, with a reward at a success and
    with a penalty of that kind otherwise (paper §4.1: the three penalties
    are "treated as the same penalty").  A trial that ends in a kind of
    ``discard`` is told to no learner: its episode is discarded (STU-3,
    AG-1).  With ``gamma``, a schedule ``f(t, outcomes)`` (:mod:`xol.gamma_schedule`),
    each learner is given its value for trial ``t`` before the trial starts
    (``set_gamma``, GAM-4; ``outcomes`` are the earlier trials' kinds).
    ``on_step(env, infos)``, if given, is called after every step.  Stop
    iterating to stop the run.
    """
    from xol.sim.soccer import LEARNERS

    outcomes: list[str] = []
    for t, trial_seed in enumerate(trial_seeds):
        if gamma is not None:
            value = gamma_for_trial(gamma, t, outcomes)
            for learner in learners:
                learner.set_gamma(value)
        obs, _ = env.reset(seed=trial_seed)
        for learner in learners:
            learner.reset_episode()
        decisions = 0
        infos: dict = {}
        while env.agents:
            actions = {name: learner.act(obs[name]) for name, learner in zip(LEARNERS, learners)}
            obs, _, _, _, infos = env.step(actions)
            decisions += 1
            if on_step is not None:
                on_step(env, infos)
        kind = infos[LEARNERS[0]]["outcome"]
        event = "reward" if kind == "success" else "penalty"
        for learner in learners:
            if kind in discard:
                learner.reset_episode()
            else:
                learner.end_episode(event, kind=None if event == "reward" else kind)
        outcomes.append(kind)
        yield kind, decisions


def job_env(job: Job, ss_env: np.random.SeedSequence):
    """The job's soccer env: the simulator of ``job.config``, through the camera if it says so (REP-4, REP-14)."""
    from xol.sim.soccer import SoccerPassEnv

    env = SoccerPassEnv(job.config.soccer_config())
    if job.config.camera:
        env = camera_env(env, np.random.default_rng(ss_env.spawn(1)[0]))
    return env


def job_parts(job: Job) -> tuple[Any, list, list[int]]:
    """The job's env, its two learners and its trial seeds, all from the job's streams (REP-4).

    One env seed per trial, so any single trial can be replayed on its own.
    """
    from xol.sim.soccer import LEARNERS, n_observations

    ss_env, ss_0, ss_1 = streams(job)
    env = job_env(job, ss_env)
    n_actions = env.action_space(LEARNERS[0]).n
    overrides = job.config.learner
    n_obs = n_observations(job.config.soccer_config())
    learners = [
        make_learner(job.method, job.gamma, np.random.default_rng(ss), n_actions, n_obs, overrides)
        for ss in (ss_0, ss_1)
    ]
    return env, learners, ss_env.generate_state(job.config.trials, dtype=np.uint32).tolist()


def run_job(
    job: Job, *, on_step: Callable[[Any, dict], None] | None = None, on_trial: Callable[[str], None] | None = None
) -> dict:
    """Run one job and return its result as plain data (REP-1, REP-5, REP-6, REP-9).

    Parameters
    ----------
    job : Job

    Returns
    -------
    dict
        ``format``, ``method``, ``gamma``, ``seed``, ``digest``, ``config``
        (``job.config.as_dict()``), ``learner_config``; ``blocks``, one dict
        per block of ``config.block`` trials with the count of each outcome
        kind, ``trials``, ``decisions`` and ``steps``; totals ``decisions``
        and ``steps``; ``memory``, each learner's :meth:`~xol.Agent.memory`
        at the end (without the per-table breakdown of the index); ``status``
        ``"complete"`` or ``"memory_exceeded"`` (REP-9); with
        ``config.diagnostics``, for Improved PARP and PAPS, ``diagnostics``
        (STU-5): per learner the count of each selection branch over the
        decisions of the last block (:mod:`~xol.sim.reproduce.watch`) and the
        rules known and judged penalty rules at the end; and ``timing``
        (wall and CPU seconds, host, pid), the only part that is not a
        function of the job.

    ``on_step(env, infos)`` is called after every step and ``on_trial(kind)``
    after every trial, for callers that look closer (the camera rerun); they
    do not change the result.

    Notes
    -----
    The trials are :func:`run_trials`.
    """
    from xol.sim.soccer import LEARNERS

    wall0, cpu0 = time.perf_counter(), time.process_time()
    cfg = job.config
    env, learners, trial_seeds = job_parts(job)
    # the branches are read for one kind of penalty only (with kinds there is no single PL to cut)
    watching = cfg.diagnostics and job.method in WATCHED and getattr(learners[0], "kinds", None) is None
    watched = [Watched(le, job.method) for le in learners] if watching else []
    branches: list[Counter] = [Counter() for _ in watched]
    actors = watched or learners
    discard = ("timeout",) if cfg.timeouts == "discard" else ()
    blocks: list[dict] = []
    status = "complete"
    block = _empty_block()
    last = cfg.trials - cfg.block
    for w in watched:
        w.on = last == 0
    schedule = cfg.schedule() if job.gamma is not None else None
    trials = run_trials(env, actors, trial_seeds, on_step=on_step, discard=discard, gamma=schedule)
    for t, (kind, decisions) in enumerate(trials):
        for w, counts in zip(watched, branches):
            counts.update(b for _, b in w.trial)
            w.trial = []
            w.on = t + 1 >= last
        if on_trial is not None:
            on_trial(kind)
        block[kind] += 1
        block["trials"] += 1
        block["decisions"] += decisions
        block["steps"] += env.steps
        if block["trials"] == cfg.block:
            blocks.append(block)
            block = _empty_block()
            if job.method == "parp" and t + 1 < cfg.trials and _too_big(learners, cfg.parp_memory_limit):
                status = "memory_exceeded"
                break
    result: dict[str, Any] = {
        "format": JOB_FORMAT,
        "method": job.method,
        "gamma": job.gamma,
        "seed": job.seed,
        "digest": cfg.digest(),
        "config": cfg.as_dict(),
        # stated_fields: an option added later is absent at its default, so the file is what it was (REP-3a).
        "learner_config": {k: repr(v) for k, v in digest_fields(learners[0].config).items()},
        "status": status,
        "blocks": blocks,
        "decisions": sum(b["decisions"] for b in blocks),
        "steps": sum(b["steps"] for b in blocks),
        "memory": {name: _memory(learner) for name, learner in zip(LEARNERS, learners)},
    }
    if watched:
        result["diagnostics"] = {
            name: {"branches": dict(sorted(counts.items())), "rules": penalty_rules(learner, job.method)}
            for name, learner, counts in zip(LEARNERS, learners, branches)
        }
    result["timing"] = {
        "wall_s": time.perf_counter() - wall0,
        "cpu_s": time.process_time() - cpu0,
        "host": socket.gethostname(),
        "pid": os.getpid(),
    }
    return result


def _empty_block() -> dict:
    return {"trials": 0, **{k: 0 for k in OUTCOME_KINDS}, "decisions": 0, "steps": 0}


def _memory(learner) -> dict:
    m = learner.memory()
    return {
        "entries": m["entries"],
        "bytes": m["bytes"],
        "rules": m["rules"],
        "tables": {k: v["entries"] for k, v in m["tables"].items()},
    }


def _too_big(learners, limit: int) -> bool:
    return any(learner.memory()["bytes"] > limit for learner in learners)
