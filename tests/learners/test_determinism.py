"""The same seed gives the same actions, bit for bit, in other processes (AG-7, WLD-12)."""

import json
import os
import subprocess
import sys

import pytest

SCRIPT = r"""
import json, sys
import numpy as np
import xol
from xol.sim.worlds import generate_world, run_trial
world = generate_world(n_states=30, n_actions=3, branching=3, n_traps=2, n_observations=20, seed=5)
out = {"world": [world.P[s][a] for s in range(30) for a in range(len(world.P[s]))]}
for cls in [xol.ProfitSharing, xol.RPM, xol.PARP, xol.PAPS, xol.ImprovedPARP, xol.QLearning, xol.RandomAgent]:
    ag = cls(3, seed=42, observations=20)
    actions = []
    real_act = ag.act
    def act(o, real_act=real_act, actions=actions):
        a = real_act(o)
        actions.append(int(a))
        return a
    ag.act = act
    rng = np.random.default_rng(7)
    outcomes = [run_trial(world, ag, rng, 60) for _ in range(40)]
    out[cls.__name__] = {"actions": actions, "outcomes": outcomes, "bytes": ag.memory()["entries"]}
json.dump(out, sys.stdout)
"""


def _run(hashseed: str) -> dict:
    env = {**os.environ, "PYTHONHASHSEED": hashseed}
    done = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, env=env, check=True)
    return json.loads(done.stdout)


def first_difference(a: list, b: list):
    """The first index where two sequences differ, or None."""
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            return i
    return None if len(a) == len(b) else min(len(a), len(b))


@pytest.mark.spec("AG-7", "WLD-12")
def test_two_processes_with_different_hash_seeds_agree():
    one, two = _run("1"), _run("2")
    assert one["world"] == two["world"]
    for name in one:
        if name == "world":
            continue
        step = first_difference(one[name]["actions"], two[name]["actions"])
        assert step is None, f"{name}: the runs differ first at step {step}"
        assert one[name] == two[name]


NAMED_SCRIPT = r"""
import json, sys
import numpy as np
import xol
# str, tuple and frozenset observations and actions: their hashes change with
# PYTHONHASHSEED, so any iteration over a set of them would show here.
names = ["s%d" % i for i in range(12)] + [("t", i) for i in range(3)] + [frozenset({"u", "v"}), frozenset("vwq")]
acts = ["left", "right", ("up", 1), frozenset({"dn", "x"})]
out = {}
for cls in [xol.ProfitSharing, xol.RPM, xol.PARP, xol.PAPS, xol.ImprovedPARP, xol.QLearning, xol.RandomAgent]:
    ag = cls(acts, seed=3)
    rng = np.random.default_rng(1)
    seq = []
    for t in range(1500):
        a = ag.act(names[int(rng.integers(len(names)))])
        seq.append(acts.index(a))
        if rng.random() < 0.15:
            ag.end_episode("reward" if rng.random() < 0.3 else "penalty")
    out[cls.__name__] = [seq, [list(ag.policy(s).values()) for s in names]]
json.dump(out, sys.stdout)
"""


@pytest.mark.spec("AG-7", "SEL-1")
def test_named_observations_and_actions_agree_across_hash_seeds():
    runs = []
    for hashseed in ("0", "1"):
        env = {**os.environ, "PYTHONHASHSEED": hashseed}
        done = subprocess.run([sys.executable, "-c", NAMED_SCRIPT], capture_output=True, text=True, env=env, check=True)
        runs.append(json.loads(done.stdout))
    for name in runs[0]:
        step = first_difference(runs[0][name][0], runs[1][name][0])
        assert step is None, f"{name}: the runs differ first at step {step}"
        assert runs[0][name] == runs[1][name]
