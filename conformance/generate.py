"""Generate the core families' vectors from the reference, deterministically.

Inputs are drawn from one seeded :class:`numpy.random.Generator` per family
(the seed is recorded in each vector's ``generator``); expected outputs are
computed by :mod:`xol.conformance.operations` on the reference.  The same
seed and the same reference give byte-identical files, so CI can regenerate
and compare (VEC-11).  Spec: ``spec/conformance.md`` section *Vectors*.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from fractions import Fraction

import numpy as np

import xol

from .encoding import encode_map, encode_rule, encode_set
from .operations import evaluate

__all__ = ["GENERATOR_NAME", "FORMAT_VERSION", "CORE_GENERATORS", "make_vector", "core_vector_files"]

#: The ``generator`` name recorded in every vector generated from the reference (VEC-1).
GENERATOR_NAME = "xol.conformance.generate"
#: The ``format_version`` written in generated vector files and their vectors (VEC-1, VEC-2); 1.2 added the
#: state marks' inputs of ``prj`` and ``prj_episode`` (``mark``, ``rational``, ``rewarded``, VEC-14); 1.3 reads
#: a PARP ``config`` without ``level`` as ``"wilson-lower"`` (PARP-4b, L-3), and every generated one states it.
FORMAT_VERSION = "1.3"
#: One seed per family; changing one changes that family's file only.
SEEDS = {
    "detours": 4101,
    "rational_rules": 4102,
    "classify": 4103,
    "prj": 4104,
    "prj_episode": 4105,
    "penalty_level": 4106,
    "selection": 4107,
    "ps_credits": 4108,
}
EXACT = {"mode": "exact"}
#: Float outputs: |got - want| <= abs + rel * |want| (VEC-5).
TOLERANCE = {"mode": "tolerance", "abs": 1e-12, "rel": 1e-12}


def generator_info(family: str) -> dict:
    """The ``generator`` field of a generated vector (VEC-1)."""
    return {"name": GENERATOR_NAME, "version": xol.__version__, "seed": SEEDS.get(family)}


def make_vector(
    family: str,
    operation: str,
    vid: str,
    clauses: list[str],
    description: str,
    input_: dict,
    compare: dict,
    generator: dict,
    core=None,
) -> dict:
    """One vector, its expected output computed by the reference (or ``core``)."""
    try:
        expected = {"output": evaluate(family, operation, input_, core)}
    except xol.SpecError as exc:  # a rejection vector (VEC-6)
        expected = {"error": {"clause": exc.clause}}
    return {
        "id": f"{family}/{vid}",
        "family": family,
        "operation": operation,
        "clauses": clauses,
        "description": description,
        "input": input_,
        "expected": expected,
        "compare": compare,
        "format_version": FORMAT_VERSION,
        "generator": generator,
    }


# --- random inputs -------------------------------------------------------------

LETTER_STATES = ("x", "y", "z", "w", "v")
LETTER_ACTIONS = ("a", "b", "c")


def _pools(rng: np.random.Generator, n_states=(1, 5), n_actions=(1, 3)) -> tuple[list, list]:
    """A few states and actions (counts in the given ranges): letters, or (one draw in four) integers."""
    n_s = int(rng.integers(n_states[0], n_states[1] + 1))
    n_a = int(rng.integers(n_actions[0], n_actions[1] + 1))
    if rng.random() < 0.25:
        return list(range(n_s)), list(range(10, 10 + n_a))
    return list(LETTER_STATES[:n_s]), list(LETTER_ACTIONS[:n_a])


def _episode(rng: np.random.Generator, states: list, actions: list, max_len: int = 10) -> list:
    n = int(rng.integers(1, max_len + 1))
    return [(states[rng.integers(len(states))], actions[rng.integers(len(actions))]) for _ in range(n)]


def _subset(rng: np.random.Generator, items, p: float) -> list:
    items = sorted(set(items), key=lambda r: repr(r))
    return [x for x in items if rng.random() < p]


def _ep_json(episode: list) -> list:
    return [encode_rule(r) for r in episode]


def _all_rules(states: list, actions: list) -> list:
    return [(s, a) for s in states for a in actions]


def _detours(rng) -> Iterator[tuple]:
    for k in range(40):
        states, actions = _pools(rng)
        ep = _episode(rng, states, actions, 12)
        yield (
            f"random-{k:03d}",
            ["EPI-1", "DET-1", "DET-2", "DET-3", "DET-4", "DET-5"],
            f"random episode of {len(ep)} rules over {len(states)} states",
            {"episode": _ep_json(ep)},
        )


def _rational_rules(rng) -> Iterator[tuple]:
    for k in range(40):
        states, actions = _pools(rng)
        ep = _episode(rng, states, actions, 12)
        yield (f"random-{k:03d}", ["RAT-1"], f"random episode of {len(ep)} rules", {"episode": _ep_json(ep)})


def _classify(rng) -> Iterator[tuple]:
    for k in range(40):
        states, actions = _pools(rng)
        n = int(rng.integers(1, 5))
        with_penalty = k % 3 == 2
        episodes = []
        for _ in range(n):
            outcome = "penalty" if with_penalty and rng.random() < 0.5 else "reward"
            episodes.append({"rules": _ep_json(_episode(rng, states, actions, 8)), "outcome": outcome})
        clauses = ["RAT-2", "RAT-3", "RAT-4"]
        if any(e["outcome"] == "penalty" for e in episodes):
            clauses.append("RAT-5")
        yield (f"random-{k:03d}", clauses, f"{n} episodes in a row, classified together", {"episodes": episodes})


def _transitions_json(T: dict) -> list:
    return [[k, encode_set(v)] for k, v in encode_map(T)]


def _prj_input(rng, k: int) -> tuple[list, dict, list, list]:
    """Known rules, transitions, penalised and irrational rules of one random PRJ input."""
    states, actions = _pools(rng, (3, 5), (1, 2))
    extra = ["t"] if isinstance(states[0], str) else [99]  # a state with no known rule (PEN-3)
    rules = _subset(rng, _all_rules(states, actions), 0.6) or [(states[0], actions[0])]
    # One or two successors per rule, mostly known states, so that penalties propagate.
    T = {}
    for r in rules:
        if rng.random() < 0.9:
            pool = states + extra
            T[r] = {pool[rng.integers(len(pool))] for _ in range(int(rng.integers(1, 3)))}
    n_pen = int(rng.integers(1, 3)) if k % 5 else 0
    penalized = sorted({rules[rng.integers(len(rules))] for _ in range(n_pen)}, key=repr)
    irrational = [r for r in _subset(rng, rules, 0.25) if r not in penalized]
    return rules, T, penalized, irrational


#: The marks of Fig. 2 (PRJ-6) the generated mark vectors take in turn, with the clauses each tests.
FIG2_MARKS = (("fig2-literal", "PRJ-8", "PRJE-8"), ("fig2-closed", "PRJ-7", "PRJE-7"))


def _prj(rng) -> Iterator[tuple]:
    for k in range(40):
        rules, T, penalized, irrational = _prj_input(rng, k)
        yield (
            f"random-{k:03d}",
            ["PRJ-1", "PRJ-2", "PRJ-3", "PEN-1", "PEN-2", "PEN-3", "PEN-4"],
            f"{len(rules)} known rules, {len(penalized)} penalised, {len(irrational)} irrational",
            {
                "transitions": _transitions_json(T),
                "penalized": encode_set(penalized),
                "irrational": encode_set(irrational),
            },
        )
    # Drawn after the default mark's, so that those stay as they were (format 1.2 added the marks).
    for k in range(24):
        mark, clause, _ = FIG2_MARKS[k % 2]
        rules, T, penalized, irrational = _prj_input(rng, k + 1)
        others = [r for r in rules if r not in irrational]
        chosen = _subset(rng, others, 0.5)
        field, what = ("rational", "rational") if mark == "fig2-literal" else ("rewarded", "rewarded")
        yield (
            f"{mark}-{k:03d}",
            ["PRJ-1", "PRJ-3", "PRJ-6", clause, "PEN-1", "PEN-3"],
            f"mark {mark}: {len(rules)} known rules, {len(penalized)} penalised, {len(irrational)} irrational, "
            f"{len(chosen)} {what}",
            {
                "mark": mark,
                "transitions": _transitions_json(T),
                "penalized": encode_set(penalized),
                "irrational": encode_set(irrational),
                field: encode_set(chosen),
            },
        )


def _prj_episode_input(rng) -> tuple[list, list, list, list]:
    """Episode, known, prior penalty and irrational rules of one random PRJ[episode] input."""
    states, actions = _pools(rng)
    ep = _episode(rng, states, actions, 10)
    others = _subset(rng, _all_rules(states, actions), 0.4)
    known = sorted(set(ep) | set(others), key=repr)
    penalty = _subset(rng, known, 0.2)
    irrational = [r for r in _subset(rng, known, 0.2) if r not in penalty]
    return ep, known, penalty, irrational


def _prj_episode(rng) -> Iterator[tuple]:
    for k in range(40):
        ep, known, penalty, irrational = _prj_episode_input(rng)
        yield (
            f"random-{k:03d}",
            ["PRJE-1", "PRJE-2", "PRJE-3", "PRJE-4", "PRJE-5"],
            f"penalty-ended episode of {len(ep)} rules, {len(known)} known rules",
            {
                "episode": _ep_json(ep),
                "known_rules": encode_set(known),
                "penalty_rules": encode_set(penalty),
                "irrational": encode_set(irrational),
            },
        )
    for k in range(24):  # drawn after the default mark's (format 1.2)
        mark, _, clause = FIG2_MARKS[k % 2]
        ep, known, penalty, irrational = _prj_episode_input(rng)
        extra: dict = {}
        if mark == "fig2-literal":
            extra["rational"] = encode_set(_subset(rng, [r for r in known if r not in irrational], 0.5))
        yield (
            f"{mark}-{k:03d}",
            ["PRJE-1", "PRJE-2", "PRJE-4", "PRJ-6", clause],
            f"mark {mark}: penalty-ended episode of {len(ep)} rules, {len(known)} known rules",
            {
                "mark": mark,
                "episode": _ep_json(ep),
                "known_rules": encode_set(known),
                "penalty_rules": encode_set(penalty),
                "irrational": encode_set(irrational),
                **extra,
            },
        )


GAMMAS = (0.0, 0.25, 0.5, 0.6, 0.75, 0.8, 0.9, 1.0)


def _penalty_level(rng) -> Iterator[tuple]:
    k = 0
    for n in (0, 1, 2, 4, 5, 10):
        for np_ in sorted({0, n // 2, n * 4 // 5, n}):
            for gamma in GAMMAS[k % 3 :: 3]:
                clauses = ["PL-1", "PL-3"]
                yield (
                    f"level-{k:03d}",
                    clauses,
                    f"PL = {np_}/{n}, gamma = {gamma}",
                    {"operation": "penalty_level", "n_penalty": np_, "n_selected": n, "gamma": gamma},
                )
                k += 1
    for j in range(20):
        states, actions = _pools(rng)
        ep = _episode(rng, states, actions, 10)
        judged = _subset(rng, set(ep), 0.5)
        counting = "once" if j % 5 == 4 else "selections"
        clauses = ["PL-5", "PL-6", "PL-7"] if counting == "selections" else ["PL-5", "PL-7", "PL-7a"]
        yield (
            f"counts-{j:03d}",
            clauses,
            f"N and Np increments of an episode of {len(ep)} rules, counting {counting}",
            {
                "operation": "episode_counts",
                "episode": _ep_json(ep),
                "judged": encode_set(judged),
                "counting": counting,
            },
        )


def _selection(rng) -> Iterator[tuple]:
    for k in range(40):
        n_a = int(rng.integers(1, 5))
        actions = list(LETTER_ACTIONS + ("d",))[:n_a] if k % 4 else list(range(n_a))
        rational = _subset(rng, actions, 0.5)
        penalty = _subset(rng, actions, 0.3)
        weights = {
            a: float(rng.choice([0.0, 0.5, 1.0, 2.0, float(rng.random())])) for a in actions if rng.random() < 0.8
        }
        denom = int(rng.integers(1, 6))
        levels = {a: int(rng.integers(0, denom + 1)) / denom for a in actions if rng.random() < 0.7}
        mode = "rpm" if k % 8 == 7 else "ps"
        candidates = [a for a in rational if a not in penalty]
        clauses = ["SEL-1", "SEL-6"] + (["SEL-2", "SEL-3"] if candidates else ["SEL-2", "SEL-5", "PL-1"])
        if mode == "rpm":
            clauses.append("SEL-4a")
        yield (
            f"policy-{k:03d}",
            clauses,
            f"{n_a} actions, {len(candidates)} candidates, mode {mode}",
            {
                "operation": "policy",
                "actions": actions,
                "rational": encode_set(rational),
                "penalty": encode_set(penalty),
                "weights": encode_map(weights),
                "levels": encode_map(levels),
                "mode": mode,
            },
        )
    for k in range(20):
        n_a = int(rng.integers(1, 5))
        actions = list(LETTER_ACTIONS + ("d",))[:n_a]
        raw = [float(rng.choice([0.0, 1.0, 2.0, 3.0])) for _ in actions]
        if sum(raw) == 0:
            raw[-1] = 1.0
        dist = [w / sum(raw) for w in raw]
        u = float(rng.random())
        yield (
            f"sample-{k:03d}",
            ["SEL-7"],
            f"the SEL-7 walk over {n_a} actions at u = {u:.6f}",
            {"operation": "sample", "actions": actions, "distribution": dist, "u": u},
        )


def _ps_credits(rng) -> Iterator[tuple]:
    k = 0
    for length in (1, 2, 3, 5, 8, 12):
        for reward, ratio in ((1.0, 0.5), (10.0, 1 / 3), (0.5, 1 / 7), (3.0, 1.0), (2.0, 0.9)):
            if (k % 2) == 0 or length in (1, 12):
                yield (
                    f"credits-{k:03d}",
                    ["PS-1"],
                    f"W = {length}, R = {reward}, ratio = {ratio}",
                    {"operation": "ps_credits", "length": length, "reward": reward, "ratio": ratio},
                )
            k += 1
    for j in range(24):
        L = int(rng.integers(0, 5))
        W = int(rng.integers(1, 10))
        bound = Fraction(1, L + 1)
        ratio = float(rng.choice([float(bound), min(1.0, float(bound) * 1.01), float(bound) * 0.5, 0.9]))
        credits = xol.ps_credits(W, 1.0, ratio)
        clauses = ["PS-3", "PS-4"] if ratio <= float(bound) else ["PS-3"]
        yield (
            f"rationality-{j:03d}",
            clauses,
            f"W = {W} geometric credits, ratio = {ratio}, L = {L}",
            {"operation": "satisfies_rationality", "credits": credits, "n_competing": L},
        )
    for j in range(12):
        states, actions = _pools(rng)
        ep = _episode(rng, states, actions, 8)
        weights = {r: float(rng.choice([0.5, 1.0, 0.25])) for r in _subset(rng, _all_rules(states, actions), 0.3)}
        yield (
            f"reinforce-{j:03d}",
            ["PS-1", "PS-5"],
            f"reinforce an episode of {len(ep)} rules",
            {
                "operation": "reinforce",
                "weights": encode_map(weights),
                "episode": _ep_json(ep),
                "reward": 1.0,
                "ratio": 0.5,
            },
        )


#: family -> (input generator, comparison mode of its outputs)
CORE_GENERATORS: dict[str, tuple[Callable, dict]] = {
    "detours": (_detours, EXACT),
    "rational_rules": (_rational_rules, {"mode": "exact", "sets": ["rational"]}),
    "classify": (_classify, {"mode": "exact", "sets": ["rational", "irrational"]}),
    "prj": (_prj, {"mode": "exact", "sets": ["rules", "states"]}),
    "prj_episode": (_prj_episode, {"mode": "exact", "sets": ["judged"]}),
    "penalty_level": (_penalty_level, {"mode": "exact", "maps": ["n", "np"]}),  # episode_counts
    "selection": (_selection, TOLERANCE),
    "ps_credits": (_ps_credits, TOLERANCE),
}


def _compare_for(family: str, operation: str) -> dict:
    if family == "ps_credits":
        by_operation: dict[str, dict] = {"satisfies_rationality": EXACT, "reinforce": dict(TOLERANCE, maps=["weights"])}
        return by_operation.get(operation, TOLERANCE)
    if (family, operation) in (("selection", "sample"), ("penalty_level", "penalty_level")):
        return EXACT
    return CORE_GENERATORS[family][1]


def core_vector_files() -> dict[str, dict]:
    """``{relative path: file content}`` for every generated core family file."""
    files = {}
    for family, (gen, _) in CORE_GENERATORS.items():
        rng = np.random.default_rng(SEEDS[family])
        info = generator_info(family)
        vectors = []
        for vid, clauses, description, input_ in gen(rng):
            operation = input_.pop("operation", family)
            compare = _compare_for(family, operation)
            vectors.append(make_vector(family, operation, vid, clauses, description, input_, compare, info))
        files[f"{family}/generated.json"] = vector_file(
            family, f"Vectors of {family} generated from the reference.", vectors
        )
    return files


def vector_file(family: str, description: str, vectors: list[dict]) -> dict:
    """The envelope of a vector file (VEC-2)."""
    return {
        "format": "xol-conformance-vectors",
        "format_version": FORMAT_VERSION,
        "family": family,
        "description": description,
        "vectors": vectors,
    }
