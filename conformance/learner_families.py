"""Learner families: whole seeded runs of each learner on small generated worlds.

A learner vector is one run, recorded as events (``input.trace``): a
*step* carries the observation and the uniform ``u`` the runner samples
with; an *end* carries the episode's outcome.  ``expected.output.steps``
holds, for each step in order, the distribution the learner must report and
the action the SEL-7 walk then takes.  The runner needs no world: the
observations are recorded, and they follow from the recorded actions (a
conforming learner reproduces them).  Spec: ``spec/conformance.md``,
*Learner vectors* (VEC-12, VEC-13, PROTO-8, PROTO-9).

Generation: the world comes from :func:`xol.sim.worlds.generate_world` with
a recorded seed; ``u`` is drawn from a seeded generator and redrawn while it
lies within :data:`MARGIN` of a cumulative boundary of the distribution, so
that any distribution within the vector's tolerance samples the same action.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

import xol
from xol.agent import stated_fields
from xol.registry import check_config_fields

from .generate import FORMAT_VERSION, GENERATOR_NAME, vector_file
from .operations import sample_walk

__all__ = [
    "learner_families",
    "RUNS",
    "reference_learners",
    "learner_vector_files",
    "record_run",
    "record_step",
    "world_info",
    "MARGIN",
]


def learner_families() -> dict[str, xol.LearnerEntry]:
    """Family -> registry entry: ``learner_<key>`` for every learner of :data:`xol.registry.LEARNERS` (REG-1).

    The learner's name in ``create`` requests is its class's name.
    """
    return {f"learner_{e.key}": e for e in xol.LEARNERS.values()}


#: The core clauses every learner run exercises: episodes end at an outcome
#: and restart empty, the policy is the exact distribution, the runner's walk.
COMMON_CLAUSES = ["EPI-3", "SEL-1", "SEL-6", "SEL-7", "AG-2", "AG-4", "AG-5"]
#: Clauses a learner's runs exercise besides the common ones.
LEARNER_CLAUSES = {
    "ProfitSharing": ["PSL-1", "PSL-2", "PSL-3", "PS-1", "PS-4", "PS-5"],
    "RPM": ["RPM-1", "RPM-2", "RPM-3", "RAT-2", "RAT-3", "RAT-5"],
    # Every generated PARP run states its level, the default "wilson-lower" (PARP-4b; format 1.3); only a
    # hand-worked vector leaves it out, to test the default itself.
    "PARP": ["PARP-1", "PARP-2", "PARP-3", "PARP-4", "PARP-4b", "PARP-5", "PRJ-2", "PEN-1", "PEN-2", "RAT-5", "KNOW-1"],
    "PAPS": ["PAPS-1", "PAPS-2", "PAPS-3", "PAPS-4", "PRJE-1", "PRJE-2", "PRJE-3", "PS-5", "RAT-5", "KNOW-1"],
    "ImprovedPARP": [
        "KNOW-1",
        "IPARP-1",
        "IPARP-2",
        "IPARP-3",
        "IPARP-4",
        "PRJE-1",
        "PRJE-2",
        "PRJE-3",
        "PRJE-4",
        "PL-1",
        "PL-3",
        "PL-5",
        "PL-6",
        "SEL-2",
        "SEL-3",
        "SEL-5",
        "RAT-5",
    ],
    "QLearning": ["QL-2", "QL-3", "QL-4"],
    "RandomAgent": ["RND-1"],
}
#: Distance a recorded u keeps from every cumulative boundary.
MARGIN = 1e-9
TOLERANCE = {"mode": "tolerance", "abs": 1e-12, "rel": 1e-12}
SEED = 4200

#: Small worlds: (name, WorldConfig fields, world seed, episodes, max steps).
WORLDS: tuple[tuple[str, dict[str, Any], int, int, int], ...] = (
    ("mdp-6x2", {"n_states": 6, "n_actions": 2, "branching": 2, "n_reward": 1, "n_penalty": 2}, 29, 14, 12),
    (
        "mdp-8x3-trap",
        {"n_states": 8, "n_actions": 3, "branching": 2, "n_reward": 1, "n_penalty": 1, "n_traps": 1},
        12,
        12,
        16,
    ),
    (
        "pomdp-8x2",
        {
            "n_states": 8,
            "n_actions": 2,
            "branching": 2,
            "n_reward": 1,
            "n_penalty": 2,
            "n_traps": 1,
            "n_observations": 5,
        },
        13,
        12,
        16,
    ),
)

#: The runs under the two Fig. 2 marks (PRJ-6), after the others so that their seeds stay as they were:
#: PARP's PRJ (PRJ-7, PRJ-8), and PAPS's and Improved PARP's PRJ[episode] (PRJE-7, PRJE-8).
FIG2_RUNS = {
    kind: [
        ("fig2-literal", {"mark": "fig2-literal"}, ["PRJ-6", f"{kind}-8", "KNOW-2"]),
        ("fig2-closed", {"mark": "fig2-closed"}, ["PRJ-6", f"{kind}-7", "KNOW-2"]),
    ]
    for kind in ("PRJ", "PRJE")
}

#: family -> [(run name, config overrides, clauses added)], one run per world each.
RUNS: dict[str, list[tuple[str, dict, list[str]]]] = {
    "learner_profit_sharing": [("default", {}, [])],
    "learner_rpm": [("default", {}, [])],
    "learner_parp": [
        ("default", {}, []),
        ("rpm-selection", {"selection": "rpm"}, ["SEL-4a"]),
        ("known-selected", {"known": "selected"}, ["KNOW-3a"]),
        *FIG2_RUNS["PRJ"],
        # after the others, so that their seeds stay as they were: the level named, as the default is since
        # format 1.3 (PARP-4b); a variant reading while "point" was the default, kept as runs of their own seeds
        ("level-wilson-lower", {"level": "wilson-lower"}, ["PARP-4b"]),
    ],
    "learner_paps": [
        ("default", {}, []),
        ("known-selected", {"known": "selected"}, ["KNOW-3a"]),
        *FIG2_RUNS["PRJE"],
    ],
    "learner_improved_parp": [
        ("default", {}, []),
        ("gamma-0", {"gamma": 0.0}, []),
        ("gamma-0.5", {"gamma": 0.5}, []),
        ("gamma-1", {"gamma": 1.0}, []),
        ("rpm-selection", {"selection": "rpm"}, ["SEL-4a"]),
        ("count-once", {"counting": "once"}, ["PL-7a"]),
        ("known-selected", {"known": "selected"}, ["KNOW-3a"]),
        *FIG2_RUNS["PRJE"],
    ],
    "learner_q_learning": [("default", {}, []), ("step-reward", {"step_reward": -0.1}, ["QL-2"])],
    "learner_random": [("default", {}, [])],
}


def run_clauses(name: str, extra: list[str]) -> list[str]:
    """The clauses a run of learner ``name`` cites: the common ones, the learner's, and ``extra``.

    A run under the variant ``known="selected"`` (KNOW-3a) does not test the default reading, KNOW-1.
    """
    clauses = COMMON_CLAUSES + LEARNER_CLAUSES[name] + extra
    if "KNOW-3a" in extra:
        clauses = [c for c in clauses if c != "KNOW-1"]
    return list(dict.fromkeys(clauses))


def reference_learners() -> dict[str, Callable]:
    """Learner name -> ``(actions, config dict) -> agent`` for every learner of :data:`xol.registry.LEARNERS`.

    The registry is read at each call.
    """
    return {e.cls.__name__: _maker(e.cls) for e in xol.LEARNERS.values()}


def _maker(cls) -> Callable:
    def make(actions, config: dict):
        check_config_fields(cls, config)
        return cls(list(actions), cls.Config(**config))

    return make


def _safe_u(rng: np.random.Generator, distribution: dict) -> float:
    """A uniform draw at least :data:`MARGIN` away from every cumulative boundary."""
    bounds, total = [], 0.0
    for p in distribution.values():
        if p > 0.0:
            total += p
            bounds.append(total)
    while True:
        u = float(rng.random())
        if all(abs(u - b) > MARGIN for b in bounds):
            return u


def record_run(agent, world, rng: np.random.Generator, episodes: int, max_steps: int) -> tuple[list, list]:
    """Run ``agent`` in ``world`` sampling with the SEL-7 walk; return ``(trace, steps)``.

    ``rng`` draws both the ``u`` of each step and the world's transitions;
    a step that reaches neither outcome within ``max_steps`` ends the
    episode with a penalty of kind ``"timeout"``.
    """
    trace: list[dict[str, Any]] = []
    steps: list[dict[str, Any]] = []
    for _ in range(episodes):
        agent.reset_episode()
        s = world.start
        end: dict[str, str | None] = {"outcome": "penalty", "kind": "timeout"}
        for _ in range(max_steps):
            s = record_step(agent, world, rng, s, trace, steps)
            outcome = world.outcome(s)
            if outcome is not None:
                end = {"outcome": outcome, "kind": None}
                break
        agent.end_episode(end["outcome"], kind=end["kind"])
        trace.append(end)
    return trace, steps


def record_step(agent, world, rng: np.random.Generator, s: int, trace: list, steps: list) -> int:
    """One step of a recorded run from state ``s``: the policy, a safe ``u``, the SEL-7 walk, the world's move.

    Appends the step event to ``trace`` and the expected step to ``steps``;
    returns the successor state.
    """
    obs = world.observation[s]
    dist = agent.policy(obs)
    u = _safe_u(rng, dist)
    action = sample_walk(dist, u)
    agent.take(obs, action)
    trace.append({"observation": int(obs), "u": u})
    steps.append({"distribution": [float(p) for p in dist.values()], "action": action})
    return world.step(s, action, float(rng.random()))


def world_info(fields: dict, seed: int, max_steps: int) -> dict:
    """A learner vector's ``input.world``: how the run's world was generated (informational, C-2)."""
    return {"generator": "xol.sim.worlds.generate_world", "config": fields, "seed": seed, "max_steps": max_steps}


def _config_json(cls, overrides: dict) -> dict:
    return stated_fields(cls.Config(**overrides))  # an option added later is absent at its default (KIND-1)


def learner_vector_files(learners: dict | None = None) -> dict[str, dict]:
    """``{relative path: file content}`` for every learner family of :data:`RUNS` that is registered."""
    from xol.sim.worlds import generate_world

    files = {}
    families = learner_families()
    for family in RUNS:
        if family not in families:
            continue
        cls = families[family].cls
        name = cls.__name__
        vectors = []
        for k, (run_name, overrides, extra) in enumerate(RUNS[family]):
            for w, (world_name, world_fields, world_seed, episodes, max_steps) in enumerate(WORLDS):
                world = generate_world(seed=world_seed, **world_fields)
                config = _config_json(cls, overrides)
                actions = list(range(world.n_actions))
                seed = SEED + 100 * k + w
                trace, steps = record_run(
                    cls(actions, cls.Config(**config)), world, np.random.default_rng(seed), episodes, max_steps
                )
                ends = [e["outcome"] for e in trace if "outcome" in e]
                vectors.append(
                    {
                        "id": f"{family}/{run_name}-{world_name}",
                        "family": family,
                        "operation": "run",
                        "clauses": run_clauses(name, extra),
                        "description": (
                            f"{name} ({run_name}) for {episodes} episodes on the generated world {world_name}: "
                            f"{len(steps)} steps, {ends.count('reward')} rewards, {ends.count('penalty')} penalties"
                        ),
                        "input": {
                            "learner": name,
                            "config": config,
                            "actions": actions,
                            "world": world_info(world_fields, world_seed, max_steps),
                            "trace": trace,
                        },
                        "expected": {"output": {"steps": steps}},
                        "compare": TOLERANCE,
                        "format_version": FORMAT_VERSION,
                        "generator": {"name": GENERATOR_NAME, "version": xol.__version__, "seed": seed},
                    }
                )
        files[f"{family}/generated.json"] = vector_file(
            family, f"Whole seeded runs of {name} on small generated worlds, recorded as steps and outcomes.", vectors
        )
    return files
