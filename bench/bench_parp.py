"""PARP's decisions per second, and the incremental judgment's speed-up over full recomputation.

On a 10,000-state world of the ``xol compare`` learning family with M = 7
(branching 3, 2 % reward, 5 % penalty, 2 % trap states; target: at least
20,000 decisions per CPU second, learning and world included), PARP runs
the same trials twice from the same seeds: with its incremental judgment
(PARP-6, the default) and with the private ``_full_recompute`` flag, which
runs :func:`xol.prj` over the whole store whenever a mark could be removed.
Both make the same decisions (PARP-2 makes the judgments equal), so the
ratio of their CPU times is the speed-up of the judgment alone.  The same
pair again under Fig. 2 as written (``mark="fig2-literal"``, PRJ-8), where
the flag runs :func:`xol.marks.prj_literal` over the whole store after every
episode, for LITERAL_DECISIONS decisions (most states are penalty states
there, episodes are short and the full run is slow).
"""

from __future__ import annotations

import time

import numpy as np

import xol
from xol.sim.worlds import generate_world, run_trial

N, M = 10_000, 7
DECISIONS = 20_000
LITERAL_DECISIONS = 5_000


def world():
    """The 10,000-state, M = 7 world of the benchmark."""
    return generate_world(
        n_states=N, n_actions=M, branching=3, n_reward=N // 50, n_penalty=N // 20, n_traps=N // 50, seed=0
    )


def run(w, decisions: int, full: bool, mark: str = "s2.1") -> tuple[float, int, xol.PARP]:
    """CPU seconds for ``decisions`` decisions (whole trials), the trials run, and the agent."""
    agent = xol.PARP(M, xol.PARPConfig(mark=mark), seed=0, observations=w.n_observations)
    agent._full_recompute = full
    rng = np.random.default_rng(1)
    done = trials = 0
    t0 = time.process_time()
    while done < decisions:
        done += run_trial(w, agent, rng, 200)[1]
        trials += 1
    return time.process_time() - t0, done, agent


def main() -> None:
    w = world()
    compare(w, "s2.1", DECISIONS)
    compare(w, "fig2-literal", LITERAL_DECISIONS)


def compare(w, mark: str, decisions: int) -> None:
    """The incremental judgment against full recomputation under ``mark``, on the same trials."""
    inc_s, inc_n, inc = run(w, decisions, full=False, mark=mark)
    full_s, full_n, full = run(w, decisions, full=True, mark=mark)
    same = (inc.penalty_rules, inc.penalty_states) == (full.penalty_rules, full.penalty_states)
    print(
        f"PARP (mark {mark!r}) on a {N:,}-state world, M = {M}, {inc_n:,} decisions, "
        "learning and world included, one process:"
    )
    print(f"  incremental judgment (PARP-6): {inc_n / inc_s:10,.0f} decisions/s ({inc.revisited:,} states revisited)")
    print(
        f"  full PRJ recomputation:        {full_n / full_s:10,.0f} decisions/s "
        f"({full.recomputations:,} recomputations)"
    )
    print(
        f"  speed-up {full_s / inc_s:.1f}x; same final judgment: {same}; "
        f"{len(inc.penalty_rules):,} penalty rules of {len(inc.transitions):,} known"
    )


if __name__ == "__main__":
    main()
