"""PARP learns the toy-text tasks that issue 11 names (PARP-3, PARP-4; interpretation L-3).

Under the old reading of L-3 (the Wilson upper bound, untried rules at 1)
PARP kept re-selecting the first rule it tried where it had no candidate and
succeeded in none of these trials; under the lower bound it explores.
"""

import pytest

import xol
from xol.sim.toy_text import make_env, run_episode


def success_rate(env_id, seed, trials, first, timeout_penalty=False, **kwargs):
    """PARP's success rate over trials ``first .. trials - 1`` (0-based) of one seed."""
    env = make_env(env_id, **kwargs)
    agent = xol.PARP(int(env.action_space.n), seed=seed)
    wins = []
    for t in range(trials):
        res = run_episode(env, env_id, agent, seed=seed * 100_003 if t == 0 else None, timeout_penalty=timeout_penalty)
        wins.append(res["success"])
    env.close()
    return sum(wins[first:]) / (trials - first)


@pytest.mark.slow
@pytest.mark.spec("PARP-4")
@pytest.mark.parametrize("seed", [0, 1])
def test_parp_crosses_cliff_walking_with_the_default_mapping(seed):
    # Trials 200-600 of 600; the cliff is a penalty, a truncation is discarded.
    assert success_rate("CliffWalking-v1", seed, 600, 200) >= 0.9


@pytest.mark.slow
@pytest.mark.spec("PARP-4")
@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_parp_crosses_frozen_lake_without_slipping(seed):
    # The last 100 of 400 trials, with a truncation as a penalty (the paper's
    # TimeOut, §4.1).  With the default mapping a truncated episode is
    # discarded, and where a state's only exits are penalty rules its wall
    # rules stay untried for ever, for PARP as for Improved PARP (module
    # xol.sim.toy_text); L-3 gives those numbers too.
    assert success_rate("FrozenLake-v1", seed, 400, 300, timeout_penalty=True, map_name="4x4", is_slippery=False) >= 0.8
