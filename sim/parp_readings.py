"""Measure readings of PARP's penalty level and of the penalty-state mark (spec L-3, I-3).

The paper says only that "the penalty level is estimated by interval
estimation of transition probability to a penalty state of each rule"
(§2.2).  This experiment runs PARP under several readings of that sentence,
and PARP and Improved PARP under the two readings of the state mark (§2.1
against the literal Fig. 2), on Gymnasium's toy-text worlds and on a
generated world, and prints each learner's success rate and the fraction of
its known rules judged penalty rules.  Spec ``spec/learners.md``
interpretation L-3 records the numbers.

Level readings (used only where a state has no candidate, PARP-4):

``wilson-upper``
    the upper bound of the Wilson score interval, untried rules at 1 (the
    old L-3);
``point``
    the point estimate ``k/n``, untried rules at 0 (the reference's reading);
``wilson-lower``
    the lower bound of the Wilson interval, untried rules at 0 (interval
    estimation in Kaelbling's sense: the optimistic end);
``upper-untried-first``
    the Wilson upper bound, untried rules at 0;
``uniform-first``
    uniform among the rules that are not penalty rules, else the Wilson
    upper bound.

Mark readings (interpretation I-3): ``s2.1`` (the reference's PRJ, PEN-2:
a state is a penalty state when every rule known there is a penalty rule or
irrational), ``fig2-literal`` (Fig. 2 as written: when no rational rule
there is unmarked) and ``fig2-closed`` (Fig. 2's second clause alone: when
no rule known there can transit to an unmarked state, a reward counting as
an unmarked successor).  Each is the learners' own ``mark`` option (spec
``spec/core.md`` PRJ-6, PRJ-7, PRJ-8, PRJE-7, PRJE-8; :mod:`xol.marks`),
for PARP, Improved PARP and PAPS.

Run ``python -m xol.sim.parp_readings`` (about ten minutes of one core), or
``--quick``; ``--tasks``, ``--learners`` and ``--seeds`` choose a part, for
instance ``--tasks world-1000 --seeds 10``.
"""

from __future__ import annotations

import argparse
import time
from statistics import fmean
from typing import Any

import numpy as np

import xol
from xol.parp import wilson_lower, wilson_upper
from xol.selection import penalty_avoiding_policy
from xol.tables import RATIONAL

__all__ = ["READINGS", "learner", "penalty_fraction", "run", "main"]

#: reading -> level(k, n, z) for n >= 1, and the level of an untried rule.
READINGS = {
    "wilson-upper": (wilson_upper, 1.0),
    "point": (lambda k, n, z: k / n, 0.0),
    "wilson-lower": (wilson_lower, 0.0),
    "upper-untried-first": (wilson_upper, 0.0),
    "uniform-first": (wilson_upper, 1.0),
}


# --- the learners ----------------------------------------------------------------


class ReadingPARP(xol.PARP):
    """PARP with a chosen level reading (the policy in spec form); its state mark is the config's ``mark``."""

    reading = "wilson-upper"

    def _level(self, row, ai):
        fn, untried = READINGS[self.reading]
        n = int(self.n_consequences[row, ai])
        if n == 0:
            return untried
        succ = self.transitions.get((row, ai), {})
        k = int(self.n_penalized[row, ai]) + sum(c for s2, c in succ.items() if s2 in self.penalty_states)
        return fn(k, n, self.z)

    def _distribution(self, row):
        acts = self.actions
        rational = [a for a, c in zip(acts, self.cls[row].tolist()) if c == RATIONAL]
        penalty = [a for ai, a in enumerate(acts) if (row, ai) in self.penalty_rules]
        levels = {}
        if not any(a not in penalty for a in rational):
            if self.reading == "uniform-first" and len(penalty) < len(acts):
                levels = {a: float(a in penalty) for a in acts}
            else:
                levels = {a: self._level(row, ai) for ai, a in enumerate(acts)}
        return penalty_avoiding_policy(
            acts, rational, penalty, dict(zip(acts, self.weights[row].tolist())), levels, mode=self.config.selection
        )


def penalty_fraction(agent) -> float:
    """The fraction of the agent's known rules that are penalty rules now.

    For PARP its judged rules, for Improved PARP the rules of ``PL > gamma``.
    """
    if isinstance(agent, xol.PARP):
        known = len(agent.transitions)
        return len(agent.penalty_rules) / known if known else 0.0
    if isinstance(agent, xol.PAPS):
        selected = agent.known
        return float((agent.marked & selected).sum() / selected.sum()) if selected.any() else 0.0
    known_ = agent.n > 0
    if not known_.any():
        return 0.0
    levels = np.divide(agent.n_penalty, agent.n, out=np.zeros(agent.n.shape), where=known_)
    return float(((levels > agent.gamma) & known_).sum() / known_.sum())


def learner(name: str, n_actions: int, seed: int):
    """A learner by name: ``PARP/<reading>/<mark>``, ``IPARP/<gamma>/<mark>`` or ``PAPS/-/<mark>``.

    The mark is the config's ``mark`` (PRJ-6).
    """
    kind, arg, mark = name.split("/")
    if kind == "PARP":
        cls = type("P", (ReadingPARP,), {"reading": arg})
        return cls(n_actions, xol.PARPConfig(mark=mark), seed=seed)
    if kind == "PAPS":
        return xol.PAPS(n_actions, xol.PAPSConfig(mark=mark), seed=seed)
    return xol.ImprovedPARP(n_actions, xol.ImprovedPARPConfig(gamma=float(arg), mark=mark), seed=seed)


# --- the tasks -------------------------------------------------------------------

#: task -> (kind, arguments, trials, window (first, last) of trials scored, seeds).  Gymnasium tasks
#: use the toy-text adapter's default mapping (a truncated episode is discarded) unless their name
#: says ``+timeout`` (a truncation is a penalty, the paper's TimeOut, §4.1).
TASKS: dict[str, tuple[Any, ...]] = {
    "CliffWalking": ("gym", ("CliffWalking-v1", {}), 600, (200, 600), 2),
    "FrozenLake": ("gym", ("FrozenLake-v1", {"map_name": "4x4", "is_slippery": False}), 400, (300, 400), 5),
    "FrozenLake-slippery": ("gym", ("FrozenLake-v1", {"map_name": "4x4", "is_slippery": True}), 1000, (800, 1000), 3),
    "FrozenLake+timeout": (
        "gym",
        ("FrozenLake-v1", {"map_name": "4x4", "is_slippery": False}, True),
        400,
        (300, 400),
        5,
    ),
    "FrozenLake-slippery+timeout": (
        "gym",
        ("FrozenLake-v1", {"map_name": "4x4", "is_slippery": True}, True),
        1000,
        (800, 1000),
        3,
    ),
    "world-100": ("world", (100,), 600, (400, 600), 3),
    "world-1000": ("world", (1000,), 600, (400, 600), 3),
}


def run(task: str, name: str, seed: int, trials: int | None = None) -> dict:
    """One learner on one task and seed: success rate and penalty fraction over the scored window."""
    kind, args, n_trials, (lo, hi), _ = TASKS[task]
    if trials is not None:
        lo, hi, n_trials = lo * trials // n_trials, hi * trials // n_trials, trials
    successes, fractions = [], []
    if kind == "gym":
        from gymnasium.spaces import Discrete

        from xol.sim.toy_text import make_env, run_episode

        env_id, kwargs, timeout_penalty = (*args, False)[:3]
        env = make_env(env_id, **kwargs)
        actions = env.action_space
        if not isinstance(actions, Discrete):  # the toy-text tasks all act in a Discrete space
            raise TypeError(f"{env_id}: a Discrete action space is needed, got {actions!r}")
        agent = learner(name, int(actions.n), seed)
        for t in range(n_trials):
            res = run_episode(
                env, env_id, agent, seed=seed * 100_003 if t == 0 else None, timeout_penalty=timeout_penalty
            )
            successes.append(res["success"])
            fractions.append(penalty_fraction(agent))
        env.close()
    else:
        from xol.sim.compare import sparse_world
        from xol.sim.worlds import run_trial

        world = sparse_world(args[0], seed)
        agent = learner(name, world.n_actions, seed)
        rng = np.random.default_rng(seed + 7)
        for _ in range(n_trials):
            successes.append(run_trial(world, agent, rng, 200)[0] == "reward")
            fractions.append(penalty_fraction(agent))
    return {
        "task": task,
        "learner": name,
        "seed": seed,
        "success": fmean(successes[lo:hi]),
        "penalty_fraction": fmean(fractions[lo:hi]),
    }


#: The marks of I-3, in the order of the tables.
MARKS = ("s2.1", "fig2-literal", "fig2-closed")

LEARNERS = (
    [f"PARP/{r}/s2.1" for r in READINGS]
    + [f"PARP/{r}/{m}" for r in ("wilson-upper", "point", "wilson-lower") for m in MARKS[1:]]
    + [f"IPARP/{g}/{m}" for g in ("0", "0.8") for m in MARKS]
    + [f"PAPS/-/{m}" for m in MARKS]
)

#: The learners of I-3's table of the marks: PARP at its chosen level, Improved PARP at two γ, PAPS.
MARK_LEARNERS = [f"{k}/{m}" for k in ("PARP/point", "IPARP/0", "IPARP/0.8", "PAPS/-") for m in MARKS]


def main(argv: list[str] | None = None) -> int:
    """``python -m xol.sim.parp_readings``: measure the readings of L-3 and print their table; 0 on success."""
    p = argparse.ArgumentParser(prog="python -m xol.sim.parp_readings", description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="a quarter of the trials, seeds 0-1")
    p.add_argument("--tasks", nargs="*", default=list(TASKS))
    p.add_argument("--learners", nargs="*", default=LEARNERS)
    p.add_argument("--marks", action="store_true", help="only the learners of I-3's table of the marks")
    p.add_argument("--seeds", type=int, help="seeds 0 .. SEEDS-1 (default: each task's own count)")
    a = p.parse_args(argv)
    if a.marks:
        a.learners = MARK_LEARNERS
    t0 = time.process_time()
    print("| task | learner | success (mean over seeds) | per seed | penalty fraction |")
    print("|---|---|---|---|---|")
    for task in a.tasks:
        seeds = a.seeds or (2 if a.quick else TASKS[task][4])
        for name in a.learners:
            rows = [run(task, name, s, TASKS[task][2] // 4 if a.quick else None) for s in range(seeds)]
            per = " ".join(f"{r['success']:.2f}" for r in rows)
            print(
                f"| {task} | {name} | {fmean(r['success'] for r in rows):.2f} | {per} | "
                f"{fmean(r['penalty_fraction'] for r in rows):.2f} |",
                flush=True,
            )
    print(f"\n{time.process_time() - t0:.0f} s of CPU")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
