"""One job of the sweep, as a pure function: :func:`run_job` (REP-1, REP-4, REP-5).

The job builds the soccer env and two learners of its method (one agent
instance per learner, paper §4.1 "two learning agents"), runs
``config.trials`` trials and counts, per block of trials, how each trial
ended.  Every random number comes from one ``numpy.random.SeedSequence``
keyed by the job, so the result is the same bit for bit whichever process,
machine or executor runs it (REP-1).  Spec ``spec/reproduce.md``; paper
§4.1, §4.2.

Glossary: ``ss`` a SeedSequence, ``obs`` the learners' flat observations,
``kind`` the outcome of a trial (success, intercept, timeout, short_pass).
"""

from __future__ import annotations

import dataclasses
import os
import socket
import time
from typing import Any

import numpy as np

from xol import (
    PAPS, PARP, ImprovedPARP, ImprovedPARPConfig, PAPSConfig, PARPConfig, QLearning, QLearningConfig,
    RandomAgent, RandomConfig,
)
from xol.errors import ConfigError

from .experiment import JOB_FORMAT, METHODS, Job

__all__ = ["run_job", "make_learner", "learner_configs", "streams", "OUTCOME_KINDS", "ENV_STREAM"]

#: The four ways a trial ends (spec/soccer.md SOC-12); all but success are penalties.
OUTCOME_KINDS = ("success", "intercept", "timeout", "short_pass")

#: Spawn key of the environment's stream; learners use 1 + their index (REP-4).
ENV_STREAM = 0

_CLASSES = {
    "improved_parp": (ImprovedPARP, ImprovedPARPConfig),
    "paps": (PAPS, PAPSConfig),
    "parp": (PARP, PARPConfig),
    "q_learning": (QLearning, QLearningConfig),
    "random": (RandomAgent, RandomConfig),
}


def learner_configs() -> dict:
    """The default configuration of every method's learner, as plain data (part of the digest, REP-3).

    The sweep uses the learners' defaults and nothing else (REP-12): no
    parameter is chosen per claim.
    """
    return {m: {k: repr(v) for k, v in dataclasses.asdict(cfg()).items()} for m, (_, cfg) in _CLASSES.items()}


def learner_config(method: str, gamma: float | None):
    """The frozen config of ``method``'s learner: its defaults, with ``gamma`` for Improved PARP."""
    _, Config = _CLASSES[method]
    return Config(gamma=gamma) if gamma is not None else Config()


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


def make_learner(method: str, gamma: float | None, rng: np.random.Generator, n_actions: int, n_observations: int):
    """A learner of ``method`` over the soccer task's actions and declared observation space."""
    Cls, _ = _CLASSES[method]
    return Cls(n_actions, learner_config(method, gamma), seed=rng, observations=n_observations)


def _camera(env, ss: np.random.SeedSequence):
    """The env with observations through the simulated camera (REP-14), or ConfigError if absent."""
    from .camera import camera_hook

    hook = camera_hook()
    if hook is None:
        raise ConfigError("REP-14", "the camera pipeline (xol.sim.vision) is not available", None, has_value=False)
    return hook(env, np.random.default_rng(ss))


def run_job(job: Job) -> dict:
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
        ``"complete"`` or ``"memory_exceeded"`` (REP-9); and ``timing``
        (wall and CPU seconds, host, pid), the only part that is not a
        function of the job.

    Notes
    -----
    A success ends the learners' episode with a reward, every penalty with a
    penalty whose kind is passed as ``kind`` (paper §4.1: the three
    penalties are "treated as the same penalty").
    """
    from xol.sim.soccer import LEARNERS, N_OBSERVATIONS, SoccerPassEnv

    wall0, cpu0 = time.perf_counter(), time.process_time()
    cfg = job.config
    ss_env, ss_0, ss_1 = streams(job)
    env = SoccerPassEnv(cfg.soccer_config())
    if cfg.camera:
        env = _camera(env, ss_env.spawn(1)[0])
    n_actions = env.action_space(LEARNERS[0]).n
    learners = [make_learner(job.method, job.gamma, np.random.default_rng(ss), n_actions, N_OBSERVATIONS)
                for ss in (ss_0, ss_1)]
    # One env seed per trial, so any single trial can be replayed on its own.
    trial_seeds = ss_env.generate_state(cfg.trials, dtype=np.uint32).tolist()
    blocks: list[dict] = []
    status = "complete"
    block = _empty_block()
    for t, trial_seed in enumerate(trial_seeds):
        obs, _ = env.reset(seed=trial_seed)
        for learner in learners:
            learner.reset_episode()
        decisions = 0
        infos: dict = {}
        while env.agents:
            actions = {name: learner.act(obs[name]) for name, learner in zip(LEARNERS, learners)}
            obs, _, _, _, infos = env.step(actions)
            decisions += 1
        kind = infos[LEARNERS[0]]["outcome"]
        event = "reward" if kind == "success" else "penalty"
        for learner in learners:
            learner.end_episode(event, kind=None if event == "reward" else kind)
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
        "learner_config": {k: repr(v) for k, v in dataclasses.asdict(learners[0].config).items()},
        "status": status,
        "blocks": blocks,
        "decisions": sum(b["decisions"] for b in blocks),
        "steps": sum(b["steps"] for b in blocks),
        "memory": {name: _memory(learner) for name, learner in zip(LEARNERS, learners)},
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
    return {"entries": m["entries"], "bytes": m["bytes"], "rules": m["rules"],
            "tables": {k: v["entries"] for k, v in m["tables"].items()}}


def _too_big(learners, limit: int) -> bool:
    return any(learner.memory()["bytes"] > limit for learner in learners)
