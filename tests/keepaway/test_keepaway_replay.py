"""Fixed-seed episodes replayed exactly: the record the simulator's speed work must keep (KEEP-10).

The values below are the record of the implementation of commit 3fccaa5 (the
first keepaway simulator, numpy in its hot paths), taken before those paths
were rewritten as plain-float loops: the cycles of each episode and a digest
of every player's and the ball's position, the cycle and the state variables
at every decision, to the last bit.  A rewrite that changes one bit of one
position or one tie anywhere changes the digest.  They are not derived from
reasoning; what reasoning gives is that any change of behaviour shows here.
"""

import hashlib

import numpy as np
import pytest

from xol.sim.keepaway import POLICIES, Game, KeepawayConfig, skills


def _record(config: KeepawayConfig, policy: str, seed: int, episodes: int) -> tuple[list[int], str]:
    game = Game(config)
    rng, prng = np.random.default_rng(seed), np.random.default_rng(seed + 100)
    digest, cycles = hashlib.sha256(), []
    for _ in range(episodes):
        game.reset(rng)
        while game.outcome is None:
            s, _ = game.state()
            digest.update(repr((game.cycles, game.pos, game.ball, s)).encode())
            game.advance(POLICIES[policy](s, prng))
        digest.update(repr((game.cycles, game.outcome, game.pos, game.ball)).encode())
        cycles.append(game.cycles)
    return cycles, digest.hexdigest()[:16]


RECORD = {
    ("3v2", "hand"): ([39, 281, 127, 95, 55, 52, 133, 49], "eec2cf270377842d"),
    ("3v2", "random"): ([37, 30, 45, 44, 31, 29, 31, 45], "87d1dbe0ccb69a6e"),
    ("3v2", "hold"): ([20, 23, 21, 21, 19, 20, 20, 20], "723c1a2cf430223b"),
    ("4v3", "hand"): ([38, 36, 28, 28, 27, 29], "04c3441b9c77bdff"),
}
CONFIGS = {"3v2": KeepawayConfig(), "4v3": KeepawayConfig(n_keepers=4, n_takers=3)}


@pytest.mark.spec("KEEP-10")
@pytest.mark.parametrize("task, policy", sorted(RECORD))
def test_fixed_seed_episodes_replay_the_record(task, policy):
    cycles, digest = RECORD[task, policy]
    assert _record(CONFIGS[task], policy, 3, len(cycles)) == (cycles, digest)


@pytest.mark.spec("KEEP-9")
def test_plain_float_get_open_agrees_with_the_numpy_form_on_random_layouts():
    cfg = KeepawayConfig()
    points = [tuple(p) for p in skills.grid(cfg).tolist()]
    rng = np.random.default_rng(4)
    closed_somewhere = 0
    for _ in range(300):
        players = [tuple(p) for p in rng.uniform(-10, 10, size=(5, 2)).tolist()]
        takers, start = players[3:], tuple(rng.uniform(-10, 10, size=2).tolist())
        spots = skills.open_spots([0, 1, 2], players, takers, start, cfg, points)
        assert spots == [skills.get_open_point(me, players, takers, start, cfg) for me in (0, 1, 2)]
        closed_somewhere += not skills.lane_is_open(start, points, takers, cfg.cone_width).all()
    assert closed_somewhere > 30  # the lanes' test was exercised, not only the congestion
