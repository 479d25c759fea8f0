"""§3.3 measured: Improved PARP with γ = 0 against PARP, and where their penalty rules differ.

The paper: "If we set γ = 0.0, the rule that has been given a penalty even
once is regarded a penalty rule.  It is coincident to the case where we do
not introduce the parameter γ to PARP" (§3.3).  What coincides is the set of
*penalty rules* a learner avoids (I-8); how the two find them does not: PARP
runs the full PRJ over every transition it has stored (PARP-2), Improved
PARP runs PRJ[episode] on each penalty-ended episode (IPARP-2), which sees
one path at a time (PRJE-*).  Spec ``spec/worlds.md`` WLD-14.

Each learner is run with the other as a *shadow*: the shadow is given every
selection of the learner (:meth:`~xol.Agent.take`, AG-4) and every outcome,
so after each trial the two judgments are over the same experience.  Per
world, over seeds, the experiment reports

- the learning curve of each learner (success rate in ten blocks of
  trials) with 95 % intervals (Student's t over the seeds), and whether the
  two curves agree: every block's intervals overlap (:func:`xol.sim.compare.interval`);
- the fraction of known rules (the rules of ended episodes, PRJ-3) that
  each learner judges penalty rules in its own run;
- how often, on the same experience, full PRJ and PRJ[episode] find the
  same penalty rules (``same_sets``: the fraction of trial ends, over both
  runs, at which the two sets are identical) and, when they differ, the
  share of known rules in one set only;
- the share of each learner's decisions made where it has no candidate
  (no rational rule that is not a penalty rule), where PARP's penalty level
  (PARP-4) and Improved PARP's ``Np / N`` (PL-1) choose.

The verdict of a world (:func:`verdict`) is ``agree``, or the reason the
curves differ: ``penalty rules differ`` (the two judgments disagree on some
trial end) or ``penalty levels differ`` (they agree, but a share of the
decisions falls to the two different penalty levels).  A world whose curves
differ with neither reason is ``unexplained``, which WLD-14 forbids.

Run ``xol coincide`` (``--quick`` for seconds); outputs in ``--out``
(default ``results/coincide/``): ``trials.csv`` (one row per world, seed,
learner and block), ``worlds.csv`` and ``report.md`` (one row per world).
"""

from __future__ import annotations

import argparse
import csv
import os
import sys
import time
from collections.abc import Hashable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np

import xol
from xol.marks import PRJ_MARKS
from xol.sim.compare import interval, sparse_world
from xol.tables import RATIONAL

__all__ = ["Case", "CASES", "main", "run_case", "summarise", "verdict", "penalty_rules", "report", "run"]

LEARNERS = ("PARP", "Improved PARP γ=0")
BLOCKS = 10


@dataclass(frozen=True)
class Case:
    """One world of the experiment: a generated ``mdp``/``pomdp`` of ``n`` states, or a toy-text id."""

    #: ``"mdp"`` or ``"pomdp"`` for a generated world, else a Gymnasium toy-text id such as ``"FrozenLake-v1"``.
    world: str
    #: States of a generated world (``xol.sim.compare.sparse_world``); unused for a toy-text id.
    n: int = 0
    #: FrozenLake's ``is_slippery``; ignored for every other world.
    slippery: bool = True

    @property
    def name(self) -> str:
        """The label of the world in tables and figures (``MDP N=10``, ``FrozenLake 4x4``, …)."""
        if self.world in ("mdp", "pomdp"):
            return f"{self.world.upper()} N={self.n}"
        if self.world == "FrozenLake-v1":
            return "FrozenLake 4x4" + ("" if self.slippery else " (not slippery)")
        return self.world.removesuffix("-v1")


def _generated(sizes):
    return [Case(w, n) for w in ("mdp", "pomdp") for n in sizes]


_TOY = [Case("FrozenLake-v1"), Case("FrozenLake-v1", slippery=False), Case("CliffWalking-v1")]
#: preset -> (cases, seeds of generated worlds, seeds of toy-text worlds, trials, toy-text trials)
CASES = {
    "default": (_generated([10, 30, 100]) + _TOY, 10, 5, 300, 400),
    "quick": (_generated([6, 10, 20]) + _TOY, 10, 3, 60, 60),
}


def make_learner(name: str, m: int, seed: int, observations: int, mark: str = "s2.1") -> xol.PARP | xol.ImprovedPARP:
    """PARP or Improved PARP at γ = 0, with the observation space declared (so rows are observations).

    Both judge under the state mark ``mark`` (PRJ-6), the learners' default ``"s2.1"`` unless told.
    """
    if name == "PARP":
        return xol.PARP(m, xol.PARPConfig(mark=mark), seed=seed, observations=observations)
    return xol.ImprovedPARP(m, xol.ImprovedPARPConfig(gamma=0.0, mark=mark), seed=seed, observations=observations)


def penalty_rules(agent: xol.PARP | xol.ImprovedPARP, known: set) -> frozenset:
    """The learner's current penalty rules, as ``(observation, action)``: PARP's judgment (PARP-2), or
    the known rules with ``PL > γ`` (PL-3, I-8)."""
    if isinstance(agent, xol.ImprovedPARP):
        return frozenset(r for r in known if agent.penalty_level(*r) > agent.gamma)
    return frozenset(agent.judgment()[0])


class _Tee:
    """Drive ``main``; give its every selection and outcome to ``shadow`` too (AG-4, AG-5).

    Duck-types the part of :class:`xol.Agent` that the runners use.  Keeps
    the known rules (those of ended episodes, PRJ-3), both learners' penalty
    rules after every episode, and counts the decisions made with no
    candidate (judgments change only at an episode's end, so they are cached).
    """

    def __init__(self, main: xol.PARP | xol.ImprovedPARP, shadow: xol.PARP | xol.ImprovedPARP):
        self.main, self.shadow = main, shadow
        self.known: set = set()
        self._pending: list = []
        self.main_rules: frozenset = frozenset()
        self.shadow_rules: frozenset = frozenset()
        self._by_state: tuple[dict, dict] = ({}, {})
        self.decisions = self.fallbacks = self.state_agree = 0
        self.policy_checks = self.policy_mismatches = 0

    @property
    def episode(self) -> tuple:
        """The driving learner's unfinished episode."""
        return self.main.episode

    @property
    def actions(self) -> tuple:
        """The driving learner's action set (both learners share it)."""
        return self.main.actions

    def reset_episode(self) -> None:
        self.main.reset_episode()
        self.shadow.reset_episode()
        self._pending = []

    def act(self, observation: Hashable) -> Hashable:
        self.decisions += 1
        acts = self.main.actions
        cls = self.main.cls[cast(int, observation)].tolist()  # rows are observations (declared space)
        here = self._by_state[0].get(observation, frozenset())
        candidate = any(c == RATIONAL and a not in here for a, c in zip(acts, cls))
        if not candidate:
            self.fallbacks += 1
        if here == self._by_state[1].get(observation, frozenset()):
            self.state_agree += 1
            if candidate:  # same penalty rules here, same experience: SEL-3 on the same inputs
                self.policy_checks += 1
                self.policy_mismatches += self.main.policy(observation) != self.shadow.policy(observation)
        a = self.main.act(observation)
        self.shadow.take(observation, a)
        self._pending.append((observation, a))
        return a

    def end_episode(self, outcome, kind=None) -> None:
        self.main.end_episode(outcome, kind=kind)
        self.shadow.end_episode(outcome, kind=kind)
        self.known.update(self._pending)
        self._pending = []
        self.main_rules = penalty_rules(self.main, self.known)
        self.shadow_rules = penalty_rules(self.shadow, self.known)
        self._by_state = (_by_state(self.main_rules), _by_state(self.shadow_rules))


def _by_state(rules: frozenset) -> dict:
    out: dict = {}
    for s, a in rules:
        out.setdefault(s, set()).add(a)
    return {s: frozenset(v) for s, v in out.items()}


def _trials(case: Case, tee: _Tee, seed: int, trials: int):
    """Yield each trial's success, for a generated world (WLD-9) or a toy-text one (WLD-10, WLD-11)."""
    if case.world in ("mdp", "pomdp"):
        from xol.sim.worlds import run_trial

        world = sparse_world(case.n, seed, pomdp=case.world == "pomdp")
        rng = np.random.default_rng([seed, 1])
        for _ in range(trials):
            yield run_trial(world, tee, rng, 10 * case.n)[0] == "reward"  # type: ignore[arg-type]
        return
    from xol.sim.toy_text import make_env, run_episode

    kwargs = {"is_slippery": case.slippery} if case.world == "FrozenLake-v1" else {}
    env = make_env(case.world, **kwargs)
    for t in range(trials):
        yield run_episode(env, case.world, tee, seed=seed if t == 0 else None)["success"]  # type: ignore[arg-type]


def _space(case: Case, seed: int) -> tuple[int, int]:
    """``(M, K)`` of a case's world."""
    if case.world in ("mdp", "pomdp"):
        w = sparse_world(case.n, seed, pomdp=case.world == "pomdp")
        return w.n_actions, w.n_observations
    from xol.sim.toy_text import make_env

    env = make_env(case.world)
    return int(env.action_space.n), int(env.observation_space.n)  # type: ignore[attr-defined]


def run_case(args: tuple) -> list[dict]:
    """Both learners, each with the other as shadow, on one world and seed: one row per learner and block."""
    case, seed, trials, *rest = args
    mark = rest[0] if rest else "s2.1"
    m, k = _space(case, seed)
    rows = []
    for main_name in LEARNERS:
        shadow_name = LEARNERS[1 - LEARNERS.index(main_name)]
        tee = _Tee(make_learner(main_name, m, seed, k, mark), make_learner(shadow_name, m, seed, k, mark))
        block = max(1, trials // BLOCKS)
        acc: dict = {"success": 0, "n": 0, "own": 0.0, "same": 0, "diff": 0.0}
        for t, success in enumerate(_trials(case, tee, seed, trials), 1):
            known = max(1, len(tee.known))
            acc["success"] += success
            acc["n"] += 1
            acc["own"] += len(tee.main_rules) / known
            acc["same"] += tee.main_rules == tee.shadow_rules
            acc["diff"] += len(tee.main_rules ^ tee.shadow_rules) / known
            if t % block == 0 or t == trials:
                rows.append(
                    {
                        "world": case.name,
                        "seed": seed,
                        "learner": main_name,
                        "trial": t,
                        "success_rate": acc["success"] / acc["n"],
                        "penalty_fraction": acc["own"] / acc["n"],
                        "same_sets": acc["same"] / acc["n"],
                        "set_difference": acc["diff"] / acc["n"],
                        "fallback_share": tee.fallbacks / max(1, tee.decisions),
                        "state_agreement": tee.state_agree / max(1, tee.decisions),
                        "policy_checks": tee.policy_checks,
                        "policy_mismatches": tee.policy_mismatches,
                    }
                )
                acc = dict.fromkeys(acc, 0)
                tee.decisions = tee.fallbacks = tee.state_agree = tee.policy_checks = tee.policy_mismatches = 0
    return rows


def summarise(rows: list[dict]) -> list[dict]:
    """One row per world: the curves' agreement, the rule measures, and the :func:`verdict`."""
    out = []
    for world in dict.fromkeys(r["world"] for r in rows):
        rs = [r for r in rows if r["world"] == world]
        curves = {}
        for name in LEARNERS:
            mine = [r for r in rs if r["learner"] == name]
            curves[name] = [
                interval([r["success_rate"] for r in mine if r["trial"] == t])
                for t in sorted({r["trial"] for r in mine})
            ]
        overlap = [max(a[1], b[1]) <= min(a[2], b[2]) + 1e-12 for a, b in zip(*curves.values())]
        row = {
            "world": world,
            "seeds": len({r["seed"] for r in rs}),
            "blocks_agreeing": sum(overlap),
            "blocks": len(overlap),
            "curves_agree": all(overlap),
            "same_sets": float(np.mean([r["same_sets"] for r in rs])),
            "set_difference": float(np.mean([r["set_difference"] for r in rs])),
            "state_agreement": float(np.mean([r["state_agreement"] for r in rs])),
            "policy_checks": sum(r["policy_checks"] for r in rs),
            "policy_mismatches": sum(r["policy_mismatches"] for r in rs),
        }
        for name, key in zip(LEARNERS, ("parp", "iparp0")):
            mine = [r for r in rs if r["learner"] == name]
            row[f"{key}_success"] = curves[name][-1][0]
            row[f"{key}_success_low"], row[f"{key}_success_high"] = curves[name][-1][1:]
            row[f"{key}_penalty_fraction"] = float(np.mean([r["penalty_fraction"] for r in mine]))
            row[f"{key}_fallback_share"] = float(np.mean([r["fallback_share"] for r in mine]))
        row["verdict"] = verdict(row)
        out.append(row)
    return out


def verdict(row: dict) -> str:
    """``agree``, or why the curves of a world differ (WLD-14).

    The reasons, joined by ``" and "``: ``penalty rules differ`` when, on
    the same experience, full PRJ and PRJ[episode] disagreed at the state of
    some decision; ``penalty levels differ`` when some decisions were made
    with no candidate, where PARP-4's level and PL-1's ``Np / N`` choose.
    With neither, ``unexplained``.
    """
    if row["curves_agree"]:
        return "agree"
    reasons = []
    if row["state_agreement"] < 1.0:
        reasons.append("penalty rules differ")
    if row["parp_fallback_share"] > 0 or row["iparp0_fallback_share"] > 0:
        reasons.append("penalty levels differ")
    return " and ".join(reasons) or "unexplained"


def _reason(r: dict) -> str:
    parts = []
    if "penalty rules differ" in r["verdict"]:
        parts.append(
            f"full PRJ judges {r['parp_penalty_fraction']:.0%} of known rules, PRJ[episode] "
            f"{r['iparp0_penalty_fraction']:.0%}; on the same experience the two judgments differ at the "
            f"state of {1 - r['state_agreement']:.0%} of decisions and somewhere at "
            f"{1 - r['same_sets']:.0%} of trial ends, by {r['set_difference']:.0%} of known rules"
        )
    if "penalty levels differ" in r["verdict"]:
        parts.append(
            f"{r['parp_fallback_share']:.0%} of PARP's and {r['iparp0_fallback_share']:.0%} of "
            f"Improved PARP's decisions have no candidate, so the penalty level (PARP-4, PL-1) chooses"
        )
    return "; ".join(parts)


def report(worlds: list[dict], config: dict) -> str:
    """The Markdown table of :func:`summarise`'s rows."""
    head = (
        "| world | seeds | PARP success (95 % CI) | Improved PARP γ=0 (95 % CI) | blocks agreeing | "
        "penalty rules / known: PARP, γ=0 | judgments agree at state | no-candidate decisions: PARP, γ=0 | "
        "verdict |"
    )
    lines = [
        "# §3.3: Improved PARP at γ = 0 against PARP",
        "",
        f"Trials: {config['trials']} (generated), {config['toy_trials']} (toy text); success rate over "
        f"the last tenth; blocks of a tenth agree when their 95 % intervals overlap.",
        "",
        head,
        "|" + "---|" * (head.count("|") - 1),
    ]
    for r in worlds:
        lines.append(
            f"| {r['world']} | {r['seeds']} | {r['parp_success']:.2f} ({r['parp_success_low']:.2f}–"
            f"{r['parp_success_high']:.2f}) | {r['iparp0_success']:.2f} ({r['iparp0_success_low']:.2f}–"
            f"{r['iparp0_success_high']:.2f}) | {r['blocks_agreeing']}/{r['blocks']} | "
            f"{r['parp_penalty_fraction']:.2f}, {r['iparp0_penalty_fraction']:.2f} | {r['state_agreement']:.2f} | "
            f"{r['parp_fallback_share']:.2f}, {r['iparp0_fallback_share']:.2f} | {r['verdict']} |"
        )
    reasons = [f"- **{r['world']}**: {_reason(r)}" for r in worlds if r["verdict"] != "agree"]
    if reasons:
        lines += ["", "Where the curves differ:", "", *reasons]
    return "\n".join(lines) + "\n"


def run(
    preset: str = "default", jobs: int = 1, worlds: list[str] | None = None, mark: str = "s2.1"
) -> tuple[list[dict], list[dict]]:
    """Every case of a preset (or those named), both learners under ``mark``: ``(trial rows, world rows)``."""
    cases, seeds, toy_seeds, trials, toy_trials = CASES[preset]
    cases = [c for c in cases if worlds is None or c.name in worlds]
    tasks = [
        (c, s, trials if c.world in ("mdp", "pomdp") else toy_trials, mark)
        for c in cases
        for s in range(seeds if c.world in ("mdp", "pomdp") else toy_seeds)
    ]
    rows: list[dict] = []
    if jobs <= 1:
        for t in tasks:
            rows += run_case(t)
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            for result in pool.map(run_case, tasks):
                rows += result
    return rows, summarise(rows)


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``xol coincide``; returns the exit status."""
    p = argparse.ArgumentParser(prog="xol coincide", description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="the short preset (seconds)")
    p.add_argument("--out", default="results/coincide", help="output folder (default results/coincide)")
    p.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="worker processes")
    p.add_argument(
        "--mark", choices=PRJ_MARKS, default="s2.1", help="PRJ's state mark for both learners (PRJ-6; default s2.1)"
    )
    a = p.parse_args(argv)
    if a.jobs < 1:
        print(f"xol coincide: --jobs must be at least 1, got {a.jobs}", file=sys.stderr)
        return 2
    preset = "quick" if a.quick else "default"
    t0 = time.perf_counter()
    rows, worlds = run(preset, a.jobs, mark=a.mark)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    for name, data in (("trials.csv", rows), ("worlds.csv", worlds)):
        with (out / name).open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(data[0]))
            w.writeheader()
            w.writerows(data)
    _, _, _, trials, toy_trials = CASES[preset]
    text = report(worlds, {"trials": trials, "toy_trials": toy_trials})
    (out / "report.md").write_text(text)
    print(text)
    print(f"wrote {out}/ in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
