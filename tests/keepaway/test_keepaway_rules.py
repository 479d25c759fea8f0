"""The keepaway task's rules on hand-built positions: referee, reset, state, GetOpen, hand-coded policy."""

import math

import numpy as np
import pytest

from xol.errors import ConfigError
from xol.sim.keepaway import KeepawayConfig, hand_coded, judge, make_config, skills, start_positions, state_variables
from xol.sim.keepaway.policies import hand_coded_for, hold_policy, random_policy

CFG = KeepawayConfig()


@pytest.mark.spec("KEEP-4")
def test_ball_out_ends_the_episode_even_in_possession():
    assert judge((10.0, 0.0), [(9.5, 0.0)], [(0.0, 0.0)], 0, CFG) == ("out", 0)  # on the line is out
    assert judge((0.0, -10.2), [(0.0, -9.5)], [(5.0, 5.0)], 2, CFG) == ("out", 2)
    assert judge((9.99, 9.99), [(9.5, 9.5)], [(0.0, 0.0)], 0, CFG) == (None, 0)


@pytest.mark.spec("KEEP-4")
def test_four_cycles_of_taker_possession_end_the_episode():
    ball, keepers, takers = (0.0, 0.0), [(5.0, 5.0), (-5.0, 5.0)], [(1.0, 0.0), (8.0, 8.0)]
    count, seen = 0, []
    for _ in range(6):
        outcome, count = judge(ball, keepers, takers, count, CFG)
        seen.append((outcome, count))
        if outcome:
            break
    # counted on four cycles, judged "taken" on the fifth (rcssserver checks the count before counting)
    assert seen == [(None, 1), (None, 2), (None, 3), (None, 4), ("taken", 4)]


@pytest.mark.spec("KEEP-4")
def test_a_keepers_touch_resets_the_count_and_a_taker_beside_him_does_not():
    ball = (0.0, 0.0)
    assert judge(ball, [(1.0, 0.0)], [(5.0, 0.0)], 3, CFG) == (None, 0)
    assert judge(ball, [(1.0, 0.0)], [(0.0, 1.0)], 3, CFG) == (None, 4)  # both near: the taker counts
    assert judge(ball, [(3.0, 0.0)], [(5.0, 0.0)], 3, CFG) == (None, 3)  # nobody near: unchanged
    # kickable is strict: exactly 1.085 m away is not within reach
    assert judge(ball, [(5.0, 0.0)], [(1.085, 0.0)], 0, CFG) == (None, 0)


@pytest.mark.spec("KEEP-5")
def test_reset_places_keepers_in_three_corners_takers_at_the_fourth():
    for seed in range(20):
        keepers, takers, ball = start_positions(np.random.default_rng(seed), CFG)
        assert ball == (-6.0, -6.0)
        corners = sorted((x > 0, y > 0) for x, y in keepers)
        assert corners == [(False, False), (True, False), (True, True)]
        for x, y in keepers + takers:
            assert 7.0 <= abs(x) <= 10.0 and 7.0 <= abs(y) <= 10.0
        assert all(x < 0 < y for x, y in takers)
    # the first keeper's corner is drawn first
    rng = np.random.default_rng(5)
    first = int(np.random.default_rng(5).integers(3))
    keepers, _, _ = start_positions(rng, CFG)
    corner = {0: (False, False), 1: (True, False), 2: (True, True)}[first]
    assert (keepers[0][0] > 0, keepers[0][1] > 0) == corner


@pytest.mark.spec("KEEP-5", "KEEP-1")
def test_four_against_three_puts_the_fourth_keeper_near_the_centre():
    cfg = make_config(n_keepers=4, n_takers=3)
    keepers, takers, _ = start_positions(np.random.default_rng(0), cfg)
    assert len(keepers) == 4 and len(takers) == 3
    assert sum(abs(x) <= 1 and abs(y) <= 1 for x, y in keepers) == 1
    assert cfg.n_state == 19 and KeepawayConfig().n_state == 13


@pytest.mark.spec("KEEP-6")
def test_state_variables_on_a_hand_worked_layout():
    # K1 (0,0) holds; K2 (3,4) is 5 m away, K3 (-6,0) 6 m; T1 (0,1) 1 m, T2 (5,5) 7.071 m.
    # nearest taker to K2: T2 at hypot(2, 1) = 2.236; to K3: T1 at hypot(6, 1) = 6.083.
    # lanes: K2 vs T2 is acos((15 + 20) / (5 x 7.071)) = 8.13 deg (T1: 36.87); K3 vs T1 is 90 (T2: 135).
    keepers = [(3.0, 4.0), (0.0, 0.0), (-6.0, 0.0)]  # the holder is index 1 here
    takers = [(5.0, 5.0), (0.0, 1.0)]
    state, order = state_variables(1, keepers, takers)
    want = [0.0, 5.0, 6.0, 1.0, math.sqrt(50), 5.0, 6.0, 1.0, math.sqrt(50), math.sqrt(5), math.sqrt(37)]
    want += [math.degrees(math.acos(35 / (5 * math.sqrt(50)))), 90.0]
    assert state == pytest.approx(want, abs=1e-9)
    assert order == [1, 0, 2]


@pytest.mark.spec("KEEP-9")
def test_get_open_on_a_hand_worked_grid():
    # a 2 x 2 grid with a 25 % border: (-5,-5), (-5,5), (5,-5), (5,5) in that order
    cfg = make_config(grid_points=2, grid_border=0.25)
    points = skills.grid(cfg)
    assert points.tolist() == [[-5, -5], [-5, 5], [5, -5], [5, 5]]
    me, keeper, taker = (5.5, 5.0), (-5.0, -4.0), (-7.0, 2.5)
    # the taker lies on the lane from (-9, 0) to (-5, 5): that point is closed.
    # congestion (me left out): (-5,-5) 1/1 + 1/7.76 = 1.129; (5,-5) 1/10.05 + 1/14.15 = 0.170;
    # (5,5) 1/13.45 + 1/12.26 = 0.156 -> (5, 5), which me's own 0.5 m would spoil if counted.
    spot = skills.get_open_point(0, [me, keeper, taker], [taker], (-9.0, 0.0), cfg)
    assert spot == (5.0, 5.0)
    assert skills.lane_is_open((-9.0, 0.0), points, [taker], cfg.cone_width).tolist() == [True, False, True, True]
    # every lane closed: the centre
    walls = [(-7.0, -2.5), (-7.0, 2.5), (-2.0, -2.5), (-2.0, 2.5)]
    assert skills.get_open_point(0, [me] + walls, walls, (-9.0, 0.0), cfg) == (0.0, 0.0)
    # the batched form agrees
    P = np.array([me, keeper, taker])
    assert skills.open_spots([0], P, [taker], (-9.0, 0.0), cfg, points) == [(5.0, 5.0)]


@pytest.mark.spec("KEEP-8")
def test_intercept_of_a_ball_at_rest_and_the_batched_form():
    # a ball at rest 6.085 m away: 5 m beyond reach at 1 m a cycle -> 5 cycles
    assert skills.intercept((0.0, 0.0), (6.085, 0.0), (0.0, 0.0), CFG)[0] == 5
    rng = np.random.default_rng(1)
    P = rng.uniform(-10, 10, size=(5, 2))
    for ball, v in (((0.0, 0.0), (15.0, -4.0)), ((3.0, 2.0), (0.0, 0.0)), ((-8.0, 1.0), (25.0, 10.0))):
        cycles, points = skills.intercepts(P, ball, v, CFG)
        for i, p in enumerate(P):
            c, pt = skills.intercept(tuple(p), ball, v, CFG)
            assert cycles[i] == c and points[i] == pytest.approx(pt)


@pytest.mark.spec("KEEP-11")
def test_hand_coded_on_two_hand_worked_positions():
    # 1. the nearest taker 6 m away: hold, whatever the lanes
    s, _ = state_variables(0, [(0, 0), (5, 0), (0, 5)], [(6, 0), (0, -8)])
    assert s[3] == 6.0 and hand_coded(s, None) == 0
    # 2. T1 1 m away; K2 scores 4 x 2.236 + 8.13 = 17.1, K3 4 x 6.083 + 90 = 114.3 > 90: pass to K3
    s, _ = state_variables(0, [(0, 0), (3, 4), (-6, 0)], [(0, 1), (5, 5)])
    assert hand_coded(s, None) == 2
    # 2'. move K3 so its score is 4 x 6.083 + 0 < 90 (T1 right in its lane): hold
    s, _ = state_variables(0, [(0, 0), (3, 4), (0, 6.083 + 1)], [(0, 1), (5, 5)])
    assert 4 * s[10] + s[12] < 90 and hand_coded(s, None) == 0
    assert hand_coded_for(3, 2)(s, None) == 0


@pytest.mark.spec("KEEP-11")
def test_random_and_hold_policies():
    rng = np.random.default_rng(0)
    s = [1.0] * 13
    draws = {random_policy(s, rng) for _ in range(200)}
    assert draws == {0, 1, 2}
    assert hold_policy(s, rng) == 0
    assert {random_policy([1.0] * 19, rng) for _ in range(200)} == {0, 1, 2, 3}


@pytest.mark.spec("KEEP-2")
@pytest.mark.parametrize(
    "bad",
    [
        {"lenght": 20},
        {"n_keepers": 2},
        {"n_takers": 3},
        {"cycle": 0.0},
        {"ball_decay": 1.0},
        {"player_rand": -0.1},
        {"substeps": 0},
        {"substeps": 1.5},
    ],
)
def test_bad_config_is_rejected(bad):
    with pytest.raises(ConfigError, match="KEEP-2"):
        make_config(**bad)
