"""Saving and loading a learner's learned state (AG-12)."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest

import xol
from xol import persist

LEARNERS = [xol.ImprovedPARP, xol.PAPS, xol.ProfitSharing, xol.RPM, xol.QLearning, xol.RandomAgent]


def _drive(agent, rng, steps, observations):
    """Random observations and outcomes from ``rng``; returns the actions taken."""
    actions = []
    for _ in range(steps):
        actions.append(agent.act(observations[int(rng.integers(len(observations)))]))
        u = rng.random()
        if u < 0.15:
            agent.end_episode("reward")
        elif u < 0.3:
            agent.end_episode("penalty", kind="k")
    return actions


def _same_tables(a, b):
    assert [n for n, _ in a._tables()] == [n for n, _ in b._tables()]
    for (name, x), (_, y) in zip(a._tables(), b._tables()):
        assert x.dtype == y.dtype and np.array_equal(x, y), name


SPACES = {
    "seen tuples": (None, [(i, i % 3) for i in range(7)]),
    "count": (9, list(range(9))),
    "declared strings": (["s", "t", "u"], ["s", "t", "u"]),
}


@pytest.mark.spec("AG-12", "AG-7")
@pytest.mark.parametrize("learner", LEARNERS, ids=lambda c: c.__name__)
@pytest.mark.parametrize("space", list(SPACES))
def test_a_reloaded_agent_acts_identically(learner, space, tmp_path):
    declared, observations = SPACES[space]
    ag = learner(["l", "r", 3], seed=5, observations=declared)
    _drive(ag, np.random.default_rng(1), 300, observations)
    ag.reset_episode()
    path = tmp_path / "agent.npz"
    persist.save(ag, path)
    back = persist.load(path)
    assert type(back) is learner and back.actions == ag.actions and back.config == ag.config
    _same_tables(ag, back)
    assert back.memory() == ag.memory()
    for s in observations:
        assert back.policy(s) == ag.policy(s)
    # From the saved generator state, the same observations and outcomes give the same actions.
    assert _drive(back, np.random.default_rng(2), 300, observations) == _drive(
        ag, np.random.default_rng(2), 300, observations
    )
    _same_tables(ag, back)


@pytest.mark.spec("AG-12")
def test_the_generator_can_be_left_out_or_replaced():
    ag = xol.ImprovedPARP(4, seed=3, observations=5)
    _drive(ag, np.random.default_rng(0), 100, list(range(5)))
    ag.reset_episode()
    buf = io.BytesIO()
    persist.save(ag, buf, rng=False)
    buf.seek(0)
    assert persist.state(ag, rng=False)[0]["rng"] is None
    back = persist.load(buf, seed=42)
    fresh = xol.ImprovedPARP(4, seed=42)
    assert [back.rng.random() for _ in range(3)] == [fresh.rng.random() for _ in range(3)]


@pytest.mark.spec("AG-12")
def test_the_file_is_the_documented_format(tmp_path):
    ag = xol.ImprovedPARP(2, seed=0)
    ag.take(("a", 1), 0)
    ag.end_episode("penalty")
    persist.save(ag, tmp_path / "f.npz")
    with np.load(tmp_path / "f.npz", allow_pickle=False) as z:
        assert sorted(z.files) == ["meta", "table/cls", "table/n", "table/n_penalty", "table/weights"]
        meta = json.loads(str(z["meta"][()]))
        assert z["table/n"][0].tolist() == [1, 0] and z["table/n_penalty"][0].tolist() == [1, 0]
    assert (meta["format"], meta["version"], meta["learner"]) == ("xol-agent", 1, "ImprovedPARP")
    assert meta["observations"] == {"kind": "seen", "values": [{"tuple": ["a", 1]}]}
    assert meta["config"]["gamma"] == 0.8 and meta["actions"] == [0, 1]


def _rewrite(src, dst, meta_change=None, table_change=None):
    with np.load(src, allow_pickle=False) as z:
        meta = json.loads(str(z["meta"][()]))
        tables = {k: z[k] for k in z.files if k != "meta"}
    if meta_change:
        meta_change(meta)
    if table_change:
        table_change(tables)
    np.savez(dst, meta=np.array(json.dumps(meta)), **tables)
    return dst


@pytest.mark.spec("AG-12")
def test_tables_are_cast_to_the_current_layout_when_exact(tmp_path):
    # A file whose N and Np were written as int32 (another table layout) loads
    # into today's dtypes; a value that does not survive the cast is refused.
    ag = xol.ImprovedPARP(3, seed=0, observations=4)
    _drive(ag, np.random.default_rng(0), 80, list(range(4)))
    ag.reset_episode()
    persist.save(ag, tmp_path / "a.npz")

    def narrow(t):
        t["table/n"] = t["table/n"].astype(np.int32)
        t["table/n_penalty"] = t["table/n_penalty"].astype(np.int32)

    back = persist.load(_rewrite(tmp_path / "a.npz", tmp_path / "b.npz", table_change=narrow))
    _same_tables(ag, back)

    def fractional(t):
        t["table/n"] = t["table/n"].astype(np.float64) + 0.5

    with pytest.raises(xol.SpecError, match="AG-12"):
        persist.load(_rewrite(tmp_path / "a.npz", tmp_path / "c.npz", table_change=fractional))


@pytest.mark.spec("AG-12")
def test_what_is_refused(tmp_path):
    parp = xol.PARP(2, seed=0)
    parp.take("x", 0)
    parp.end_episode("penalty")
    with pytest.raises(xol.SpecError, match=r"AG-12.*transitions"):
        persist.save(parp, tmp_path / "p.npz")
    ag = xol.PAPS(2, seed=0)
    ag.take("x", 0)
    ag.end_episode("reward")
    persist.save(ag, tmp_path / "a.npz")
    for change in (
        lambda m: m.update(version=2),
        lambda m: m.update(format="other"),
        lambda m: m.update(learner="Agentx"),
        lambda m: m.update(learner="SpecError"),
    ):
        with pytest.raises(xol.SpecError, match="AG-12"):
            persist.load(_rewrite(tmp_path / "a.npz", tmp_path / "b.npz", meta_change=change))
    with pytest.raises(xol.SpecError, match="AG-12"):
        persist.load(_rewrite(tmp_path / "a.npz", tmp_path / "c.npz", table_change=lambda t: t.pop("table/marked")))
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(xol.SpecError, match="AG-12"):
        persist.load(tmp_path / "junk.npz")
    odd = xol.RandomAgent(2, seed=0)
    odd.take(frozenset({1}), 0)
    with pytest.raises(xol.SpecError, match="AG-12"):
        persist.save(odd, tmp_path / "odd.npz")
