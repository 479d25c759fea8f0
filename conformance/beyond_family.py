"""The optional family ``beyond``: Improved PARP with penalty kinds and ``set_gamma``.

``spec/beyond.md`` extends Improved PARP beyond the paper: penalty kinds in
an order of importance, each with its own count ``Np_k`` and cut ``gamma_k``
(KIND-1..KIND-7), and a cut that changes while learning, ``set_gamma``
(GAM-1..GAM-3).  This module generates the vectors of the family that tests
them, marked optional in its files (VEC-19): whole seeded runs of the
reference on the small generated worlds of the learner families, recorded as
they are (VEC-12, VEC-13), with two additions (VEC-20): a trace event may be
``{"set_gamma": g}``, and ``expected.output.rejected`` lists the events the
reference rejects (a penalty of no kind or of a kind not configured, KIND-3;
a cut the configuration would not take, GAM-1).  A vector whose
configuration the reference refuses (KIND-2) expects its ``create`` to be
rejected.

The worlds have penalty states but no kinds: a run gives each penalty state a
kind (the run's ``state_kinds`` in turn, in state order) and the step limit
its own (``timeout_kind``), and records the assignment in ``input.world``.
Spec: ``spec/conformance.md``, *Optional families*.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Hashable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import xol
from xol.agent import stated_fields
from xol.kinds import is_penalty_rule_of_kinds, lexicographic_ranks
from xol.tables import RATIONAL

from .encoding import decode_config
from .generate import GENERATOR_NAME
from .learner_families import COMMON_CLAUSES, SEED, TOLERANCE, WORLDS, record_run, record_step, world_info

__all__ = [
    "FAMILY",
    "FORMAT_VERSION",
    "OPTIONAL",
    "Run",
    "RUNS",
    "CONFIG_CASES",
    "beyond_vector_files",
    "make_agent",
    "record_beyond_run",
]

#: The family's name: the vectors of ``spec/beyond.md``.
FAMILY = "beyond"
#: The format version of the family's files: 1.1 adds the envelope's ``optional`` mark (VEC-14, VEC-19).
FORMAT_VERSION = "1.1"
#: The envelope's mark of an optional family (VEC-19).
OPTIONAL = {"spec": "spec/beyond.md"}
#: The clauses every run with kinds exercises, besides :data:`~xol.conformance.learner_families.COMMON_CLAUSES`.
KIND_CLAUSES = ["KIND-2", "KIND-3", "KIND-4", "KIND-5", "IPARP-1", "IPARP-3", "PRJE-1", "PRJE-2", "PRJE-3", "PL-6"]
#: The clauses a run with ``set_gamma`` events exercises.
GAMMA_CLAUSES = ["GAM-1", "GAM-2", "GAM-3"]
#: Seeds of the runs: ``BASE_SEED + 100 * run + world``, clear of the learner families' (4200 + ...).
BASE_SEED = 4300

#: Two kinds: a crash into a penalty state is worse than running out of steps.
TWO = ("crash", "timeout")
#: Three kinds, most important first.
THREE = ("crash", "fall", "timeout")


@dataclass(frozen=True)
class Run:
    """One run of the family, made on each of the learner families' worlds.

    A run is a configuration (``kinds``, ``gamma``, ``options``), the kinds
    the world's penalties end episodes with, and the extra events of its
    trace: ``set_gamma`` events (``schedule``) and penalty ends that KIND-3
    rejects (``bad_kinds``).
    """

    #: The run's name, the first part of its vectors' ids.
    name: str
    #: The configuration's ``kinds``, most important first, or None (the paper's one kind).
    kinds: tuple | None
    #: The configuration's ``gamma``: one cut, or a dict kind -> cut.
    gamma: Any
    #: Other configuration fields (``selection``, ``counting``).
    options: dict = field(default_factory=dict)
    #: The kinds given to the world's penalty states in turn, in state order.
    state_kinds: tuple = ("crash",)
    #: The kind of the penalty that ends an episode at the step limit.
    timeout_kind: str | None = "timeout"
    #: ``set_gamma`` events ``(episode, steps, gamma)``: ``{"set_gamma": gamma}`` after ``steps`` steps of that
    #: episode (before its end if it is shorter); the reference decides which it rejects (GAM-1).
    schedule: tuple = ()
    #: Before each penalty end, an end with each of these kinds first, which KIND-3 rejects.
    bad_kinds: tuple = ()
    #: Clauses the run's vectors cite besides the common ones.
    clauses: tuple = ()


def _tries(episode: int, steps: int, *gammas: Any) -> tuple:
    """``set_gamma`` events, one per value in turn, at one place of a run (see :attr:`Run.schedule`)."""
    return tuple((episode, steps, g) for g in gammas)


#: The runs of the family, each on every small world of the learner families (``learner_families.WORLDS``).
RUNS: tuple[Run, ...] = (
    Run("paper", None, 0.8, state_kinds=(None,), clauses=("KIND-1",)),
    Run("kinds-two", TWO, 0.5),
    Run("kinds-three", THREE, 0.8, state_kinds=("crash", "fall")),
    Run("kinds-cuts", THREE, {"crash": 0.0, "fall": 0.5, "timeout": 1.0}, state_kinds=("crash", "fall")),
    Run(
        "kinds-cuts-high-first",
        THREE,
        {"crash": 1.0, "fall": 0.2, "timeout": 0.0},
        state_kinds=("fall", "crash"),
    ),
    Run("kinds-cut-zero", ("timeout", "crash"), 0.0),
    Run("kinds-checks", TWO, {"crash": 0.3, "timeout": 0.7}, bad_kinds=("fall", None)),
    Run(
        "set-gamma",
        TWO,
        {"crash": 0.2, "timeout": 0.9},
        schedule=(
            (2, 0, 0.0),
            (4, 3, {"crash": 1.0, "timeout": 0.0}),
            (6, 1, 0.6),
            (8, 0, {"crash": 0.0, "timeout": 0.5}),
            (10, 2, 1.0),
        ),
        clauses=tuple(GAMMA_CLAUSES),
    ),
    Run(
        "set-gamma-checks",
        TWO,
        0.5,
        schedule=(
            *_tries(1, 0, {"crash": 0.5, "fall": 0.5}, {"crash": 0.0}, {"crash": 0.0, "timeout": 0.0}),
            *_tries(3, 2, {"crash": 0.5, "timeout": 0.5, "fall": 0.5}, 1.5, {"crash": 1.0, "timeout": 1.0}),
            *_tries(5, 1, -0.25, {"crash": 1.5, "timeout": 0.5}, 0.25),
        ),
        clauses=tuple(GAMMA_CLAUSES),
    ),
    Run(
        "paper-set-gamma",
        None,
        0.8,
        state_kinds=(None,),
        schedule=((2, 0, 0.0), (4, 1, {"crash": 0.5}), (5, 2, 1.0), (7, 0, 1.25), (8, 0, 0.4)),
        clauses=tuple(GAMMA_CLAUSES),
    ),
    Run("kinds-rpm", TWO, 0.5, options={"selection": "rpm"}, clauses=("SEL-4a",)),
    Run(
        "kinds-count-once",
        THREE,
        {"crash": 0.2, "fall": 0.6, "timeout": 0.9},
        options={"counting": "once"},
        state_kinds=("crash", "fall"),
        clauses=("PL-7a",),
    ),
)

#: Configurations KIND-2 refuses: (id, description, config fields over the defaults).
CONFIG_CASES: tuple[tuple[str, str, dict], ...] = (
    ("kinds-empty", "an empty tuple of kinds", {"kinds": [], "gamma": 0.5}),
    ("kinds-repeated", "a kind named twice", {"kinds": ["crash", "crash"], "gamma": 0.5}),
    ("kinds-null-name", "a kind named null", {"kinds": [None, "crash"], "gamma": 0.5}),
    ("kinds-one-string", "kinds as one string, not an array of names", {"kinds": "crash", "gamma": 0.5}),
    ("kinds-integer-names", "kind names that are not strings (VEC-18)", {"kinds": [1, 2], "gamma": 0.5}),
    ("gamma-above-one-with-kinds", "one cut above 1 for every kind", {"kinds": list(TWO), "gamma": 1.5}),
    (
        "gamma-mapping-wrong-kinds",
        "a cut per kind, for a kind not configured instead of one that is",
        {"kinds": list(TWO), "gamma": {"crash": 0.5, "fall": 0.5}},
    ),
    (
        "gamma-mapping-missing-kind",
        "a cut for one of the two kinds only",
        {"kinds": list(TWO), "gamma": {"crash": 0.5}},
    ),
    (
        "gamma-mapping-extra-kind",
        "a cut for every kind and one more",
        {"kinds": list(TWO), "gamma": {"crash": 0.5, "timeout": 0.5, "fall": 0.5}},
    ),
    (
        "gamma-mapping-cut-above-one",
        "a cut per kind, one of them above 1",
        {"kinds": list(TWO), "gamma": {"crash": 1.5, "timeout": 0.5}},
    ),
    (
        "gamma-mapping-string-cut",
        "a cut per kind, one of them the string '0.5'",
        {"kinds": list(TWO), "gamma": {"crash": "0.5", "timeout": 0.5}},
    ),
    ("gamma-mapping-without-kinds", "a cut per kind with no kinds", {"kinds": None, "gamma": {"crash": 0.5}}),
)


def config_json(kinds: Any, gamma: Any, options: dict | None = None) -> dict:
    """Every field of an Improved PARP configuration, ``kinds`` and ``gamma`` as sent (VEC-12, VEC-18)."""
    base = stated_fields(xol.ImprovedPARPConfig(**(options or {})))
    return {**base, "gamma": gamma, "kinds": kinds}


def make_agent(actions: list, config: dict) -> xol.ImprovedPARP:
    """The reference learner for a ``create`` of this family, as the reference adapter makes it."""
    from .learner_families import reference_learners

    agent = reference_learners()["ImprovedPARP"](actions, decode_config(config))
    agent.reset_episode()
    return agent


def _order_decides(agent: xol.ImprovedPARP, obs: Hashable) -> tuple[bool, bool]:
    """Whether ``obs`` has no candidate, and whether reversing the order of the kinds changes the fallback."""
    kinds = agent.kinds
    if kinds is None:
        return False, False
    acts = agent.actions
    try:
        cells = [agent.rule(obs, a) for a in acts]
    except xol.SpecError:  # an observation never acted in: every level 0, nothing to decide
        return True, False
    levels = [{a: agent.penalty_level(obs, a, kind=k) for a in acts} for k in kinds]
    cand = [
        a
        for a, cell in zip(acts, cells)
        if agent.cls[cell] == RATIONAL and not is_penalty_rule_of_kinds([lv[a] for lv in levels], agent.gammas)
    ]
    if cand:
        return False, False
    ranks, reversed_ranks = lexicographic_ranks(acts, levels), lexicographic_ranks(acts, levels[::-1])
    least = {a for a in acts if ranks[a] == 0}
    return True, least != {a for a in acts if reversed_ranks[a] == 0}


def record_beyond_run(agent, world, rng: np.random.Generator, episodes: int, max_steps: int, run: Run) -> dict:
    """Run ``agent`` in ``world`` as :func:`~xol.conformance.learner_families.record_run` does, with ``run``'s events.

    Returns ``{"trace", "steps", "rejected", "kind_of", "stats", "ends"}``:
    the events, the expected steps, the events the reference rejected (each
    ``{"event", "clause"}``), the kind of each penalty state, and counts for
    the description (of events, and of episode ends by outcome and kind).
    """
    penalty_states = [s for s in range(world.n_states) if world.kind[s] == "penalty"]
    kind_of = {s: run.state_kinds[j % len(run.state_kinds)] for j, s in enumerate(penalty_states)}
    trace: list[dict[str, Any]] = []
    steps: list[dict[str, Any]] = []
    rejected: list[dict[str, Any]] = []
    stats: Counter = Counter()
    ends: Counter = Counter()

    def attempt(event: dict, call) -> None:
        try:
            call()
        except xol.SpecError as exc:  # the reference rejects it: so must the implementation (VEC-20)
            rejected.append({"event": len(trace), "clause": exc.clause})
        trace.append(event)

    def set_gammas(t: int, done: int, at_end: bool) -> None:
        for episode, after, gamma in run.schedule:
            if episode == t and (after == done or (at_end and after > done)):
                attempt({"set_gamma": gamma}, lambda g=gamma: agent.set_gamma(g))
                stats["set_gamma"] += 1

    for t in range(episodes):
        agent.reset_episode()
        s = world.start
        end: tuple[str, Any] = ("penalty", run.timeout_kind)
        done = 0
        for done in range(max_steps):
            set_gammas(t, done, at_end=False)
            fallback, decides = _order_decides(agent, world.observation[s])
            stats["fallback"] += fallback
            stats["decides"] += decides
            s = record_step(agent, world, rng, s, trace, steps)
            outcome = world.outcome(s)
            if outcome is not None:
                end = (outcome, kind_of.get(s) if outcome == "penalty" else None)
                break
        set_gammas(t, done + 1, at_end=True)
        if end[0] == "penalty":
            for bad in run.bad_kinds:
                attempt({"outcome": "penalty", "kind": bad}, lambda b=bad: agent.end_episode("penalty", kind=b))
        ends[end] += 1
        agent.end_episode(end[0], kind=end[1])
        trace.append({"outcome": end[0], "kind": end[1]})
    return {"trace": trace, "steps": steps, "rejected": rejected, "kind_of": kind_of, "stats": stats, "ends": ends}


def _end_name(outcome: str, kind: Any) -> str:
    if outcome == "reward":
        return "reward"
    return "penalty" if kind is None else f"penalty {kind}"


def _describe(run: Run, world_name: str, episodes: int, rec: dict) -> str:
    stats = rec["stats"]
    ends = ", ".join(
        f"{n} {_end_name(outcome, kind)}"
        for (outcome, kind), n in sorted(rec["ends"].items(), key=lambda e: (e[0][0], str(e[0][1])))
    )
    text = (
        f"ImprovedPARP ({run.name}: kinds {json.dumps(run.kinds)}, gamma {json.dumps(run.gamma)}) for {episodes} "
        f"episodes on the generated world {world_name}: {len(rec['steps'])} steps; episode ends: {ends}"
    )
    if run.schedule:
        text += f"; {stats['set_gamma']} set_gamma events"
    if rec["rejected"]:
        text += f"; {len(rec['rejected'])} requests rejected"
    if run.kinds is not None:
        text += (
            f"; {stats['fallback']} steps at a state without a candidate (KIND-5), at {stats['decides']} of which "
            "the order of the kinds decides (reversed, it would choose otherwise)"
        )
    return text


def _run_vectors() -> Iterator[dict]:
    from xol.sim.worlds import generate_world

    for k, run in enumerate(RUNS):
        for w, (world_name, world_fields, world_seed, episodes, max_steps) in enumerate(WORLDS):
            world = generate_world(seed=world_seed, **world_fields)
            actions = list(range(world.n_actions))
            config = config_json(list(run.kinds) if run.kinds else None, run.gamma, run.options)
            if run.name == "paper":  # KIND-1: exactly the learner_improved_parp default run, kinds null
                seed = SEED + w
                trace, steps = record_run(
                    make_agent(actions, config), world, np.random.default_rng(seed), episodes, max_steps
                )
                rec: dict[str, Any] = {"trace": trace, "steps": steps, "rejected": [], "kind_of": {}}
                description = (
                    f"ImprovedPARP with kinds null (KIND-1) for {episodes} episodes on the generated world "
                    f"{world_name}: the run, seed and steps of learner_improved_parp/default-{world_name}, "
                    "which it must reproduce bit for bit"
                )
            else:
                seed = BASE_SEED + 100 * k + w
                rec = record_beyond_run(
                    make_agent(actions, config), world, np.random.default_rng(seed), episodes, max_steps, run
                )
                description = _describe(run, world_name, episodes, rec)
            clauses = COMMON_CLAUSES + (KIND_CLAUSES if run.kinds is not None else ["IPARP-1", "IPARP-2"])
            if rec["rejected"]:
                clauses = clauses + sorted({r["clause"] for r in rec["rejected"]})
            yield {
                "id": f"{FAMILY}/{run.name}-{world_name}",
                "family": FAMILY,
                "operation": "run",
                "clauses": list(dict.fromkeys(clauses + list(run.clauses))),
                "description": description,
                "input": {
                    "learner": "ImprovedPARP",
                    "config": config,
                    "actions": actions,
                    "world": {
                        **world_info(world_fields, world_seed, max_steps),
                        "penalty_kinds": [[s, kind] for s, kind in sorted(rec["kind_of"].items())],
                        "timeout_kind": run.timeout_kind,
                    },
                    "trace": rec["trace"],
                },
                "expected": {"output": {"steps": rec["steps"], "rejected": rec["rejected"]}},
                "compare": TOLERANCE,
                "format_version": FORMAT_VERSION,
                "generator": {"name": GENERATOR_NAME, "version": xol.__version__, "seed": seed},
            }


def _config_vectors() -> Iterator[dict]:
    for name, what, fields in CONFIG_CASES:
        config = config_json(fields["kinds"], fields["gamma"])
        actions = [0, 1]
        try:
            make_agent(actions, config)
        except xol.SpecError as exc:
            expected: dict = {"error": {"clause": exc.clause}}
        else:
            raise AssertionError(f"the reference took the configuration of {name}: {config}")
        yield {
            "id": f"{FAMILY}/{name}",
            "family": FAMILY,
            "operation": "run",
            "clauses": ["KIND-2"] + (["VEC-18"] if "VEC-18" in what else []),
            "description": f"A configuration with {what}: its create is refused (KIND-2), nothing else is sent",
            "input": {"learner": "ImprovedPARP", "config": config, "actions": actions, "trace": []},
            "expected": expected,
            "compare": TOLERANCE,
            "format_version": FORMAT_VERSION,
            "generator": {"name": GENERATOR_NAME, "version": xol.__version__, "seed": None},
        }


def vector_file(description: str, vectors: list[dict]) -> dict:
    """The envelope of one of the family's files, marked optional (VEC-2, VEC-19)."""
    return {
        "format": "xol-conformance-vectors",
        "format_version": FORMAT_VERSION,
        "family": FAMILY,
        "description": description,
        "optional": dict(OPTIONAL),
        "vectors": vectors,
    }


def beyond_vector_files() -> dict[str, dict]:
    """``{relative path: file content}`` of the family's generated file."""
    vectors = list(_run_vectors()) + list(_config_vectors())
    return {
        f"{FAMILY}/generated.json": vector_file(
            "Optional family (spec/beyond.md): whole seeded runs of Improved PARP with penalty kinds and set_gamma "
            "on small generated worlds, and configurations KIND-2 refuses; generated from the reference.",
            vectors,
        )
    }
