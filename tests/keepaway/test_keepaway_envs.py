"""The keepaway envs as the ecosystems expect them, determinism, physics, and the learner (KEEP-3, 7, 10, 12-14)."""

import math
import os

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test
from pettingzoo.utils.conversions import parallel_to_aec

from xol.errors import ObservationError, SpecError
from xol.sim.keepaway import GYM_ID, POLICIES, Game, KeepawayConfig, parallel_env
from xol.sim.keepaway.sarsa import SarsaConfig, TileCoder, TileSarsa, keepaway_widths

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")


@pytest.mark.spec("KEEP-12")
@pytest.mark.parametrize("counts", [(3, 2), (4, 3)])
def test_parallel_api_and_aec_api(counts):
    k, t = counts
    parallel_api_test(parallel_env(n_keepers=k, n_takers=t), num_cycles=200)
    api_test(parallel_to_aec(parallel_env(n_keepers=k, n_takers=t)), num_cycles=200)
    parallel_seed_test(lambda: parallel_env(n_keepers=k, n_takers=t))
    env = parallel_env(n_keepers=k, n_takers=t)
    obs, infos = env.reset(seed=0)
    assert env.observation_space("keeper_0") is env.observation_space("keeper_1")
    assert obs["keeper_0"].shape == (6 * k - 5,) and obs["keeper_0"].dtype == np.float32
    assert sum(i["acting"] for i in infos.values()) == 1


@pytest.mark.spec("KEEP-13")
def test_gymnasium_checker_and_errors():
    env = gym.make(GYM_ID).unwrapped
    check_env(env)
    fresh = gym.make(GYM_ID).unwrapped
    with pytest.raises(SpecError, match="KEEP-13"):
        fresh.step(0)
    obs, info = fresh.reset(seed=3)
    done, total = False, info["seconds"]  # the cycles before the first decision belong to no step
    while not done:
        obs, r, done, trunc, info = fresh.step(0)
        total += r
        assert not trunc and r > 0
    assert total == pytest.approx(info["seconds"]) and info["outcome"] in ("taken", "out")
    with pytest.raises(SpecError, match="KEEP-13"):
        fresh.step(0)
    fresh.reset(seed=0)
    with pytest.raises(ObservationError, match="KEEP-7"):
        fresh.step(3)


@pytest.mark.spec("KEEP-12", "KEEP-7")
def test_parallel_env_errors():
    env = parallel_env()
    with pytest.raises(SpecError, match="KEEP-12"):
        env.step({"keeper_0": 0})
    obs, infos = env.reset(seed=1)
    holder = next(a for a, i in infos.items() if i["acting"])
    other = next(a for a in env.agents if a != holder)
    with pytest.raises(ObservationError, match="KEEP-12"):
        env.step({other: 0})
    for bad in (3, -1, True, 1.0):
        with pytest.raises(ObservationError, match="KEEP-7"):
            env.step({holder: bad})


@pytest.mark.spec("KEEP-12")
def test_render_modes():
    env = parallel_env(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.shape == (384, 384, 3)
    assert (frame == (40, 90, 220)).all(axis=2).sum() > 0 and (frame == (210, 50, 50)).all(axis=2).sum() > 0
    pytest.importorskip("pygame")
    human = parallel_env(render_mode="human")
    human.reset(seed=0)
    assert human.render() is None
    human.close()


def _episodes(seed, n, policy="hand"):
    env = parallel_env()
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        obs, infos = env.reset(seed=seed * 1000 + k)
        trace = []
        while env.agents:
            holder = next(a for a, i in infos.items() if i["acting"])
            a = POLICIES[policy](obs[holder].tolist(), rng)
            obs, rewards, terms, truncs, infos = env.step({holder: a})
            trace.append((holder, a, rewards[holder], obs[holder].tobytes()))
        out.append((trace, infos[holder]["outcome"]))
    return out


@pytest.mark.spec("KEEP-10")
def test_same_seed_same_episodes_and_other_seed_other_episodes():
    a, b = _episodes(7, 3, "random"), _episodes(7, 3, "random")
    assert a == b
    c = _episodes(8, 3, "random")
    assert a != c


@pytest.mark.spec("KEEP-3")
def test_players_do_not_pass_through_each_other_and_the_space_is_new():
    cfg = KeepawayConfig()
    game = Game(cfg)
    rng = np.random.default_rng(0)
    spaces, worst = set(), 0.0
    for _ in range(20):
        game.reset(rng)
        spaces.add(id(game.field.space))
        assert game.field.space.solver_mode is not None
        while game.outcome is None:
            pos = game.pos
            for i in range(len(pos)):
                for j in range(i + 1, len(pos)):
                    gap = 2 * cfg.player_radius - math.dist(pos[i], pos[j])
                    worst = max(worst, gap)
            s, _ = game.state()
            game.advance(POLICIES["hand"](s, None))
    # an overlap never exceeds one physics step of the closing speed (2 x 10 m/s x 25 ms) plus the slop
    assert worst < 2 * cfg.player_speed * cfg.cycle / cfg.substeps + cfg.collision_slop
    assert len(spaces) > 1


@pytest.mark.slow
@pytest.mark.spec("KEEP-11", "KEEP-8", "KEEP-9")
def test_hand_coded_keepers_hold_the_ball_longer_than_random_and_always_hold():
    cfg = KeepawayConfig()
    game = Game(cfg)
    means = {}
    for name in ("hand", "random", "hold"):
        rng, prng = np.random.default_rng(11), np.random.default_rng(12)
        d = []
        for _ in range(80):
            game.reset(rng)
            while game.outcome is None:
                s, _ = game.state()
                game.advance(POLICIES[name](s, prng))
            d.append(game.cycles * cfg.cycle)
        means[name] = (np.mean(d), 1.96 * np.std(d, ddof=1) / math.sqrt(len(d)))
    (h, eh), (r, er), (o, eo) = means["hand"], means["random"], means["hold"]
    assert h - eh > r + er and h - eh > o + eo, means  # the 95 % intervals do not overlap
    assert r - er > o + eo, means  # random passes sometimes, and a pass outlasts a hold's taker


@pytest.mark.spec("KEEP-14")
def test_tile_coder_on_a_hand_worked_value():
    # width 3, high 10: floor(10/3) + 2 = 5 tiles a tiling; x = 4 is 1.333 widths: tilings offset by
    # 0, 1/4, 1/2, 3/4 give tiles 1, 1, 1, 2, at 0 x 5 + 1, 1 x 5 + 1, 2 x 5 + 1, 3 x 5 + 2
    coder = TileCoder([3.0], [10.0], 4)
    assert coder.n_features == 20
    assert coder.tiles([4.0]).tolist() == [1, 6, 11, 17]
    assert len(TileCoder(keepaway_widths(3), [30.0] * 11 + [180.0] * 2, 32).tiles([1.0] * 13)) == 13 * 32


@pytest.mark.spec("KEEP-14")
def test_sarsa_update_on_a_hand_worked_case():
    coder = TileCoder([3.0], [10.0], 2)
    agent = TileSarsa(2, coder, SarsaConfig(alpha=0.5, epsilon=0.0, tilings=2), seed=0)
    a0 = agent.start_episode([1.0])
    # Q is 0 everywhere; the step's reward 2.0: δ = 2 + Q(s', a') - Q(s, a0) = 2, each of the 2 tiles of
    # (s, a0) moves by 0.5 x 2 / 2 = 0.5, so Q(s, a0) = 1.0 and the other action stays 0
    a1 = agent.step(2.0, [7.0])  # tiles of 7.0 share none with those of 1.0
    q = agent.q(coder.tiles([1.0]))
    assert q[a0] == pytest.approx(1.0) and q[1 - a0] == 0.0
    # the end: δ = 0.5 - Q(s', a1) = 0.5 -> Q(s', a1) = 0.25
    agent.end_episode(0.5)
    assert agent.q(coder.tiles([7.0]))[a1] == pytest.approx(0.25)
    assert SarsaConfig() == SarsaConfig(alpha=0.125, epsilon=0.01, lam=0.0, gamma=1.0, tilings=32)
