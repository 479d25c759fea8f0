"""Saving and loading Improved PARP with penalty kinds (spec/beyond.md KIND-9, AG-12)."""

import json

import numpy as np
import pytest

import xol
from tests.learners.strategies_learners import state_of
from xol import persist

KINDS = ("intercept", "short_pass", "timeout")


def _drive(agent, seed, steps):
    """``act`` at observations 0..5 drawn from ``seed``, each followed by nothing, a reward or a penalty of a kind.

    Returns the actions taken.
    """
    rng = np.random.default_rng(seed)
    ends = [None] * 10 + ["reward"] * 3 + list(KINDS)  # 3 in 16 a reward, 3 in 16 a penalty
    script = zip(rng.integers(6, size=steps).tolist(), rng.integers(len(ends), size=steps).tolist())
    actions = []
    for s, e in script:
        actions.append(agent.act(s))
        if ends[e] == "reward":
            agent.end_episode("reward")
        elif ends[e] is not None:
            agent.end_episode("penalty", kind=ends[e])
    return actions


@pytest.mark.spec("KIND-9", "AG-12")
@pytest.mark.parametrize(
    "gamma", [0.5, {"intercept": 0.0, "short_pass": 0.5, "timeout": 0.9}], ids=["one cut", "a cut per kind"]
)
@pytest.mark.parametrize("declared", [None, 6], ids=["seen", "count"])
def test_a_learner_with_kinds_round_trips(gamma, declared, tmp_path):
    config = xol.ImprovedPARPConfig(kinds=KINDS, gamma=gamma)
    ag = xol.ImprovedPARP(["l", "r", 3], config, seed=5, observations=declared)
    _drive(ag, 1, 400)
    ag.reset_episode()
    assert all(getattr(ag, f"n_penalty_{j}").any() for j in range(3))  # every kind was met
    persist.save(ag, tmp_path / "agent.npz")
    back = persist.load(tmp_path / "agent.npz")
    assert type(back) is xol.ImprovedPARP and back.config == ag.config and back.kinds == KINDS
    assert back.gamma == ag.gamma and back.gammas == ag.gammas
    assert state_of(back) == state_of(ag)  # tables (each kind's Np among them), episode, generator
    assert back.memory() == ag.memory()
    for s in range(6):
        assert back.policy(s) == ag.policy(s)
    assert _drive(back, 2, 300) == _drive(ag, 2, 300)
    assert state_of(back) == state_of(ag)


@pytest.mark.spec("KIND-9", "AG-12")
def test_the_file_of_a_learner_with_kinds(tmp_path):
    # One Np table per kind, numbered in the order of kinds; the cut per kind as a mapping in that order.
    config = xol.ImprovedPARPConfig(kinds=("miss", "timeout"), gamma={"timeout": 0.9, "miss": 0.1})
    ag = xol.ImprovedPARP(2, config, seed=0)
    ag.take("x", 1)
    ag.end_episode("penalty", kind="timeout")
    persist.save(ag, tmp_path / "f.npz")
    with np.load(tmp_path / "f.npz", allow_pickle=False) as z:
        names = ["meta", "table/cls", "table/n", "table/n_penalty_0", "table/n_penalty_1", "table/weights"]
        assert sorted(z.files) == names
        assert z["table/n_penalty_1"][0].tolist() == [0, 1] and not z["table/n_penalty_0"].any()
        meta = json.loads(str(z["meta"][()]))
    assert meta["config"]["kinds"] == {"tuple": ["miss", "timeout"]}
    assert meta["config"]["gamma"] == {"mapping": [["miss", 0.1], ["timeout", 0.9]]}
    back = persist.load(tmp_path / "f.npz")
    assert back.penalty_level("x", 1, kind="timeout") == 1.0 and back.gammas == (0.1, 0.9)


@pytest.mark.spec("AG-12")
def test_a_file_whose_tables_are_not_the_kinds_ones_is_refused(tmp_path):
    # A one-kind learner's file relabelled as one with kinds: its n_penalty is no table of that learner.
    ag = xol.ImprovedPARP(2, seed=0)
    ag.take("x", 0)
    ag.end_episode("penalty")
    persist.save(ag, tmp_path / "a.npz")
    with np.load(tmp_path / "a.npz", allow_pickle=False) as z:
        meta = json.loads(str(z["meta"][()]))
        tables = {k: z[k] for k in z.files if k != "meta"}
    meta["config"]["kinds"] = {"tuple": ["miss"]}
    np.savez(tmp_path / "b.npz", meta=np.array(json.dumps(meta)), **tables)
    with pytest.raises(xol.SpecError) as info:
        persist.load(tmp_path / "b.npz")
    assert info.value.clause == "AG-12"
