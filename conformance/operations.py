"""The operations of the core families, as JSON in and JSON out.

Each operation decodes a vector's ``input`` (``spec/conformance.md``,
*Encoding*), calls a core function and encodes the result as the vector's
``expected`` shape.  The generator uses these to compute expected outputs
from the reference, and the reference adapter uses the same code to answer
``run`` requests, so what the vectors say and what the reference does are
one thing.

Every operation takes ``core`` first: a namespace with the core functions
(the :mod:`xol` package itself, by default).  The mutants of the test suite
pass a namespace with one function replaced.

A core :class:`xol.SpecError` propagates: the adapter turns it into an
``error`` reply, which is what a rejection vector expects (VEC-6).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from typing import Any

import numpy as np

import xol
from xol.marks import check_mark

from .encoding import (
    decode_atom,
    decode_atoms,
    decode_episode,
    decode_map,
    decode_rules,
    decode_transitions,
    encode_map,
    encode_set,
    whole,
)

__all__ = ["OPERATIONS", "CORE_FAMILIES", "evaluate", "reference_core", "sample_walk"]

Op = Callable[[Any, dict], dict]


def _detours(core, x: dict) -> dict:
    episode = decode_episode(x["episode"], "$.input.episode")
    return {
        "path": list(core.detour_free_path(episode)),
        "detours": [list(d) for d in core.detours(episode)],
    }


def _rational_rules(core, x: dict) -> dict:
    episode = decode_episode(x["episode"], "$.input.episode")
    return {"rational": encode_set(core.rational_rules(episode))}


def _classify(core, x: dict) -> dict:
    # Every episode goes in with its outcome: only reward-ended ones may
    # classify (RAT-5), and that is the implementation's to get right.
    pairs = [
        (decode_episode(e["rules"], f"$.input.episodes[{i}].rules"), e["outcome"]) for i, e in enumerate(x["episodes"])
    ]
    c = core.classify_outcomes(pairs)
    return {"rational": encode_set(c.rational), "irrational": encode_set(c.irrational)}


def _mark(x: dict) -> str:
    """The input's state mark (PRJ-6): ``"s2.1"`` when absent; any other name than the three is rejected."""
    return check_mark(x.get("mark", "s2.1"))


def _prj(core, x: dict) -> dict:
    mark = _mark(x)
    T = decode_transitions(x["transitions"], "$.input.transitions")
    penalized = decode_rules(x["penalized"], "$.input.penalized")
    irrational = decode_rules(x.get("irrational", []), "$.input.irrational")
    if mark == "fig2-literal":  # PRJ-8: Fig. 2 as written reads the rational rules
        j = core.prj_literal(T, penalized, irrational, decode_rules(x.get("rational", []), "$.input.rational"))
    elif mark == "fig2-closed":  # PRJ-7: Fig. 2's second clause reads the rewarded rules
        j = core.prj_closed(T, penalized, irrational, decode_rules(x.get("rewarded", []), "$.input.rewarded"))
    else:
        j = core.prj(T, penalized, irrational)
    return {"rules": encode_set(j.rules), "states": encode_set(j.states)}


def _prj_episode(core, x: dict) -> dict:
    mark = _mark(x)
    args = (
        decode_episode(x["episode"], "$.input.episode"),
        decode_rules(x["known_rules"], "$.input.known_rules"),
        decode_rules(x.get("penalty_rules", []), "$.input.penalty_rules"),
        decode_rules(x.get("irrational", []), "$.input.irrational"),
    )
    if mark == "fig2-literal":  # PRJE-8
        judged = core.prj_episode_literal(*args, decode_rules(x.get("rational", []), "$.input.rational"))
    elif mark == "fig2-closed":  # PRJE-7
        judged = core.prj_episode_closed(*args)
    else:
        judged = core.prj_episode(*args)
    return {"judged": encode_set(judged)}


def _penalty_level(core, x: dict) -> dict:
    level = core.penalty_level(whole(x["n_penalty"]), whole(x["n_selected"]))
    return {"level": level, "penalty_rule": bool(core.is_penalty_rule(level, x["gamma"]))}


def _episode_counts(core, x: dict) -> dict:
    episode = decode_episode(x["episode"], "$.input.episode")
    judged = decode_rules(x["judged"], "$.input.judged")
    increments = core.np_increments(episode, judged, x.get("counting", "selections"))
    return {"n": encode_map(Counter(episode)), "np": encode_map(dict(increments))}


def _policy(core, x: dict) -> dict:
    actions = decode_atoms(x["actions"], "$.input.actions")
    dist = core.penalty_avoiding_policy(
        actions,
        set(decode_atoms(x["rational"], "$.input.rational")),
        set(decode_atoms(x["penalty"], "$.input.penalty")),
        decode_map(x.get("weights", []), "$.input.weights", key="action"),
        decode_map(x.get("levels", []), "$.input.levels", key="action"),
        mode=x.get("mode", "ps"),
    )
    return {"distribution": [dist[a] for a in xol.selection.check_actions(actions)]}


def _sample(core, x: dict) -> dict:
    actions = decode_atoms(x["actions"], "$.input.actions")
    dist = dict(zip(actions, x["distribution"], strict=True))
    return {"action": decode_atom(core.sample_walk(dist, x["u"]), "$.output.action")}


class _FixedDraw(np.random.Generator):
    """A generator whose every ``random()`` draw is one given ``u``."""

    def __init__(self, u: float) -> None:
        super().__init__(np.random.PCG64(0))
        self._u = float(u)

    # The one draw SEL-7 makes; numpy's overloads of random() (size=, out=) are not kept.
    def random(self, *args, **kwargs) -> float:  # type: ignore[override]
        return self._u


def sample_walk(distribution: dict, u: float):
    """The SEL-7 walk of :func:`xol.sample` with the draw fixed to ``u`` (PROTO-9).

    The runner samples a learner's action this way: the vector carries ``u``,
    so no language's generator is involved.
    """
    return xol.sample(distribution, _FixedDraw(u))


def _ps_credits(core, x: dict) -> dict:
    return {"credits": list(core.ps_credits(whole(x["length"]), x["reward"], x["ratio"]))}


def _satisfies_rationality(core, x: dict) -> dict:
    return {"rational": bool(core.satisfies_rationality(x["credits"], whole(x["n_competing"])))}


def _reinforce(core, x: dict) -> dict:
    weights = decode_map(x.get("weights", []), "$.input.weights", key="rule")
    episode = decode_episode(x["episode"], "$.input.episode")
    return {"weights": encode_map(core.reinforce(weights, episode, x["reward"], x["ratio"]))}


#: (family, operation) -> operation function.
OPERATIONS: dict[tuple[str, str], Op] = {
    ("detours", "detours"): _detours,
    ("rational_rules", "rational_rules"): _rational_rules,
    ("classify", "classify"): _classify,
    ("prj", "prj"): _prj,
    ("prj_episode", "prj_episode"): _prj_episode,
    ("penalty_level", "penalty_level"): _penalty_level,
    ("penalty_level", "episode_counts"): _episode_counts,
    ("selection", "policy"): _policy,
    ("selection", "sample"): _sample,
    ("ps_credits", "ps_credits"): _ps_credits,
    ("ps_credits", "satisfies_rationality"): _satisfies_rationality,
    ("ps_credits", "reinforce"): _reinforce,
}

#: The core families, in the order reports list them.
CORE_FAMILIES = (
    "detours",
    "rational_rules",
    "classify",
    "prj",
    "prj_episode",
    "penalty_level",
    "selection",
    "ps_credits",
)


def evaluate(family: str, operation: str, input_: dict, core: Any = None) -> dict:
    """Run one operation of the reference (or of ``core``) on a vector input."""
    if core is None:
        core = reference_core()
    return OPERATIONS[(family, operation)](core, input_)


def reference_core():
    """The reference namespace the operations call: :mod:`xol` plus the SEL-7 walk."""
    from types import SimpleNamespace

    names = [
        "detour_free_path",
        "detours",
        "rational_rules",
        "classify_outcomes",
        "prj",
        "prj_literal",
        "prj_closed",
        "prj_episode",
        "prj_episode_literal",
        "prj_episode_closed",
        "penalty_level",
        "is_penalty_rule",
        "np_increments",
        "penalty_avoiding_policy",
        "ps_credits",
        "satisfies_rationality",
        "reinforce",
    ]
    return SimpleNamespace(**{n: getattr(xol, n) for n in names}, sample_walk=sample_walk)
