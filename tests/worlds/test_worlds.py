"""Generated worlds (WLD-1..WLD-9, WLD-12)."""

import networkx as nx
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import given, settings
from hypothesis import strategies as st

import xol
from xol.sim.worlds import PENALTY, REWARD, TRAP, WorldConfig, WorldEnv, generate_world, ps_minus_world, run_trial

configs = st.builds(
    lambda n, m, b, r, p, t, k: dict(
        n_states=n,
        n_actions=m,
        branching=min(b, n),
        n_reward=r,
        n_penalty=p,
        n_traps=t,
        n_observations=(None if k is None else min(k, n - 1)),
    ),
    st.integers(8, 40),
    st.integers(1, 4),
    st.integers(1, 6),
    st.integers(1, 2),
    st.integers(1, 2),
    st.integers(0, 3),
    st.none() | st.integers(1, 10),
)


@pytest.mark.spec("WLD-1")
@pytest.mark.parametrize(
    "bad",
    [
        dict(n_states=2),
        dict(n_actions=0),
        dict(branching=0),
        dict(branching=21),
        dict(n_reward=0),
        dict(n_penalty=0),
        dict(n_traps=-1),
        dict(n_traps=18),
        dict(n_observations=20),
        dict(n_observations=0),
        dict(n_states=5.0),
    ],
)
def test_bad_configurations(bad):
    with pytest.raises(xol.ConfigError, match="WLD-1"):
        WorldConfig(**bad)


@pytest.mark.spec("WLD-2", "WLD-3", "WLD-5", "WLD-6", "WLD-7")
@settings(max_examples=30)
@given(configs, st.integers(0, 1000))
def test_structure(fields, seed):
    w = generate_world(seed=seed, **fields)
    n, m = w.n_states, w.n_actions
    assert w.kind[w.start] == "free" and w.start == 0
    assert w.kind.count(REWARD) == fields["n_reward"] and w.kind.count(TRAP) == fields["n_traps"]
    g = w.graph
    assert isinstance(g, nx.MultiDiGraph) and g.number_of_nodes() == n
    for s in range(n):
        assert g.nodes[s]["kind"] == w.kind[s] and g.nodes[s]["observation"] == w.observation[s]
        if w.kind[s] in (REWARD, PENALTY):
            assert w.P[s] == () and g.out_degree(s) == 0 and w.outcome(s) == w.kind[s]  # WLD-3
            continue
        assert w.outcome(s) is None and len(w.P[s]) == m
        for a in range(m):
            probs = [p for p, _ in w.P[s][a]]
            assert all(p > 0 for p in probs) and abs(sum(probs) - 1) < 1e-9
            assert {s2 for _, s2 in w.P[s][a]} == {v for _, v, k in g.out_edges(s, keys=True) if k == a}
            if w.kind[s] == TRAP:  # WLD-6
                assert all(w.kind[s2] in (TRAP, PENALTY) for _, s2 in w.P[s][a])
                assert any(w.kind[s2] == PENALTY for _, s2 in w.P[s][a])
    rewards = {s for s in range(n) if w.kind[s] == REWARD}
    for s in range(n):  # WLD-5
        if w.kind[s] == "free":
            assert nx.descendants(g, s) & rewards
        if w.kind[s] == TRAP:
            assert not nx.descendants(g, s) & rewards
    k = fields["n_observations"]
    if k is None:
        assert w.observation == tuple(range(n))
    else:
        assert set(w.observation) == set(range(k))


@pytest.mark.spec("WLD-4")
def test_step_is_the_inverse_cdf():
    w = generate_world(n_states=10, n_actions=2, branching=3, seed=0)
    (p0, s0), (p1, s1), (p2, s2) = w.P[0][1]
    assert w.step(0, 1, 0.0) == s0 and w.step(0, 1, p0 - 1e-12) == s0
    assert w.step(0, 1, p0 + 1e-12) == s1 and w.step(0, 1, p0 + p1 + 1e-12) == s2
    assert w.step(0, 1, 0.999999999999) == s2


@pytest.mark.spec("WLD-12")
def test_same_seed_same_world():
    a, b = generate_world(seed=3, n_states=50, n_traps=4), generate_world(seed=3, n_states=50, n_traps=4)
    assert (a.P, a.kind, a.observation) == (b.P, b.kind, b.observation)
    assert generate_world(seed=4, n_states=50).P != a.P
    assert generate_world(WorldConfig(n_states=50, n_traps=4), seed=3).P == a.P
    with pytest.raises(xol.ConfigError):
        generate_world(WorldConfig(), n_states=5)


@pytest.mark.spec("WLD-8")
@pytest.mark.parametrize("k", [None, 6])
def test_gymnasium_env_passes_check_env(k):
    w = generate_world(n_states=15, n_actions=3, n_traps=2, n_observations=k, seed=1)
    env = WorldEnv(w, max_steps=20)
    check_env(env, skip_render_check=True)
    obs, info = env.reset(seed=0)
    assert obs == w.observation[w.start] and env.observation_space.n == (k or 15)
    total = 0
    while True:
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        total += 1
        assert r == {"reward": 1.0, "penalty": -1.0, None: 0.0}[info["outcome"]]
        assert term == (info["outcome"] is not None)
        if term or trunc:
            break
    assert trunc == (total == 20 and not term)
    with pytest.raises(xol.ConfigError, match="WLD-8"):
        env.step(7)


@pytest.mark.spec("WLD-9")
def test_run_trial_outcomes_and_timeout():
    w = generate_world(n_states=12, n_actions=2, seed=2)
    ag = xol.RandomAgent(2, seed=0, observations=12)
    rng = np.random.default_rng(0)
    seen = {run_trial(w, ag, rng, 3)[0] for _ in range(200)}
    assert seen <= {"reward", "penalty", "timeout"} and "timeout" in seen
    assert ag.last_kind in (None, "timeout")
    # a timeout ends the agent's episode with a penalty of kind "timeout"
    ip = xol.ImprovedPARP(2, seed=0, observations=12)
    while run_trial(w, ip, rng, 1)[0] != "timeout":
        pass
    assert ip.last_kind == "timeout" and ip.episode == () and ip.n_penalty.sum() >= 1


@pytest.mark.spec("WLD-13")
def test_ps_minus_world():
    w = ps_minus_world(chain=4, short_risk=0.2, long_risk=0.7)
    reward, penalty = 5, 6
    assert w.kind[reward] == REWARD and w.kind[penalty] == PENALTY and w.start == 0
    assert dict((s2, p) for p, s2 in w.P[0][0]) == {reward: 0.8, penalty: 0.2}
    assert w.P[0][1] == ((1.0, 1),)
    for i in range(1, 4):
        assert w.P[i][0] == w.P[i][1] == ((1.0, i + 1),)
    assert dict((s2, round(p, 12)) for p, s2 in w.P[4][1]) == {reward: 0.3, penalty: 0.7}
    check_env(WorldEnv(w), skip_render_check=True)
