"""The simulator's fast forms against their reference forms, to the last bit (KEEP-6, KEEP-8, KEEP-9).

The fast forms are what :class:`~xol.sim.keepaway.Game` runs every cycle:
:class:`~xol.sim.keepaway.skills.OpenSpots` (GetOpen's congestion in numpy,
the lanes of a point or two) beside :func:`~xol.sim.keepaway.skills.open_spots`
(plain floats, every point), and :func:`~xol.sim.keepaway.skills.intercepts`
(cycles skipped where no reach can be) beside
:func:`~xol.sim.keepaway.skills._intercepts_scan` (every cycle in turn).  The
fixed-seed replay (test_keepaway_replay.py) holds the whole simulator to its
first record; these hold each form to its reference on generated layouts,
the awkward ones (ties, a player on a grid point, every lane closed) made on
purpose.
"""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from xol.sim.keepaway import KeepawayConfig, skills
from xol.sim.keepaway.state import lane_angle, order_by_distance, state_variables

CFG = KeepawayConfig()
CFG4 = KeepawayConfig(n_keepers=4, n_takers=3)
GRID = [-7.0, -3.5, 0.0, 3.5, 7.0]  # the grid's x and y values in 20 m (KEEP-9)

# a coordinate: anywhere in (and a little beyond) the region, or exactly one of the grid's values; none so
# small (below 1e-100 m) that a distance's square or a product of two underflows
coord = st.one_of(st.floats(-11.0, 11.0).filter(lambda x: x == 0.0 or abs(x) > 1e-100), st.sampled_from(GRID))
point = st.tuples(coord, coord)


def _points(config):
    return [tuple(p) for p in skills.grid(config).tolist()]


@st.composite
def layouts(draw, config=CFG):
    """``(getting_open, players, takers, pass_from)``: players drawn anywhere, some on one another or on the
    grid, the takers the last ``n_takers`` players, the pass from anywhere (on a taker or on a grid point too)."""
    n = config.n_keepers + config.n_takers
    players = draw(st.lists(point, min_size=n, max_size=n))
    if draw(st.booleans()):  # two players on the same spot
        i, j = draw(st.integers(0, n - 1)), draw(st.integers(0, n - 1))
        players[i] = players[j]
    takers = players[config.n_keepers :]
    pass_from = draw(st.one_of(point, st.sampled_from(takers)))
    getting_open = draw(st.lists(st.integers(0, config.n_keepers - 1), min_size=1, unique=True))
    return sorted(getting_open), players, takers, pass_from


@pytest.mark.spec("KEEP-9")
@given(layouts())
def test_open_spots_fast_form_is_the_plain_float_form(layout):
    fast = skills.OpenSpots(CFG, 5)
    assert fast(*layout) == skills.open_spots(*layout, CFG, _points(CFG))


@pytest.mark.spec("KEEP-9")
@given(layouts(CFG4))
def test_open_spots_fast_form_is_the_plain_float_form_in_4v3(layout):
    fast = skills.OpenSpots(CFG4, 7)
    assert fast(*layout) == skills.open_spots(*layout, CFG4, _points(CFG4))


@pytest.mark.spec("KEEP-9")
def test_open_spots_fast_form_agrees_with_the_spec_form_on_random_layouts():
    fast, rng, moved = skills.OpenSpots(CFG, 5), np.random.default_rng(11), 0
    for _ in range(300):
        players = [tuple(p) for p in rng.uniform(-10, 10, size=(5, 2)).tolist()]
        takers, start = players[3:], tuple(rng.uniform(-10, 10, size=2).tolist())
        spots = fast([0, 1, 2], players, takers, start)
        assert spots == [skills.get_open_point(me, players, takers, start, CFG) for me in (0, 1, 2)]
        moved += len(set(spots)) > 1
    assert moved > 100  # the players' spots differ: each is its own, not one answer for all


@pytest.mark.spec("KEEP-9")
def test_an_exact_tie_goes_to_the_first_point_in_grid_order():
    # me at (0, -9), the other player at (0, 9): the least congested points are the two bottom corners,
    # (-7, -7) and (7, -7), both hypot(7, 16) from the other player, the same float: the tie goes to the
    # first in grid order (x outer, ascending), (-7, -7)
    players, fast = [(0.0, -9.0), (0.0, 9.0)], skills.OpenSpots(CFG, 2)
    assert fast([0], players, [], (0.0, 0.0)) == [(-7.0, -7.0)]
    assert skills.open_spots([0], players, [], (0.0, 0.0), CFG, _points(CFG)) == [(-7.0, -7.0)]
    # mirrored, the other way round: still (-7, -7), not the mirror image of the answer
    assert fast([0], [(0.0, -9.0), (0.0, 9.0)][::-1], [], (0.0, 0.0)) == [(-7.0, 7.0)]


@pytest.mark.spec("KEEP-9")
def test_near_ties_are_left_to_the_plain_float_form(monkeypatch):
    """Mirror-symmetric layouts: the two mirrored points' congestions are equal but for rounding, which the
    numpy sums cannot be trusted to order, so the plain-float form must decide them."""
    calls = []
    plain = skills.open_spots
    monkeypatch.setattr(skills, "open_spots", lambda *a: calls.append(1) or plain(*a))
    fast, rng = skills.OpenSpots(CFG, 5), np.random.default_rng(5)
    for _ in range(200):
        a, b, c, d, y0 = rng.uniform(-9, 9, size=5).tolist()
        players = [(0.0, y0), (a, b), (-a, b), (c, d), (-c, d)]  # mirrored about x = 0, me on the axis
        args = ([0], players, players[3:], (0.0, float(rng.uniform(-9, 9))))
        assert fast(*args) == plain(*args, CFG, _points(CFG))
    assert len(calls) > 50  # the near-tie path was taken, not skipped


@pytest.mark.spec("KEEP-9")
def test_every_lane_closed_is_the_centre_in_both_forms():
    # 24 takers 0.2 m around the pass's start, 15 degrees apart: every direction within 7.5 degrees of one,
    # inside its cone of half-angle atan(0.3) = 16.7 degrees, so no lane open (the start off the grid: a point
    # on the start itself would be open)
    sx, sy = start = (0.3, 0.2)
    angles = np.linspace(0, 2 * math.pi, 24, endpoint=False).tolist()
    takers = [(sx + 0.2 * math.cos(t), sy + 0.2 * math.sin(t)) for t in angles]
    players = [(1.0, 1.0), (-2.0, 3.0), (4.0, -1.0)] + takers
    fast = skills.OpenSpots(CFG, len(players))
    assert not skills.lane_is_open(start, _points(CFG), takers, CFG.cone_width).any()
    assert fast([0, 1], players, takers, start) == [(0.0, 0.0), (0.0, 0.0)]
    assert skills.open_spots([0, 1], players, takers, start, CFG, _points(CFG)) == [(0.0, 0.0), (0.0, 0.0)]


velocity = st.one_of(st.just((0.0, 0.0)), st.tuples(st.floats(-40, 40), st.floats(-40, 40)))


@pytest.mark.spec("KEEP-8")
@given(st.lists(point, min_size=1, max_size=8), point, velocity, st.integers(0, 8))
def test_intercepts_skipping_is_the_scan_of_every_cycle(players, ball, v, race):
    f = skills.path_factors(CFG)
    scan_cycles, scan_points = skills._intercepts_scan(players, ball, v, CFG, f)
    assert skills.intercepts(players, ball, v, CFG, f) == (scan_cycles, scan_points)
    # racing: the fastest of the first `race` players, ties by index, is the last with a value, as the scan's
    cycles, points = skills.intercepts(players, ball, v, CFG, f, race=race)
    k = min(race, len(players))
    if k:
        first = scan_cycles[:k].index(min(scan_cycles[:k]))
        assert max(i for i in range(k) if cycles[i] is not None) == first
        assert (cycles[first], points[first]) == (scan_cycles[first], scan_points[first])
    assert (cycles[k:], points[k:]) == (scan_cycles[k:], scan_points[k:])


@pytest.mark.spec("KEEP-8")
def test_intercepts_of_hand_worked_balls():
    f = skills.path_factors(CFG)
    # at rest 6.085 m away: 5 m beyond reach at 1 m a cycle -> 5 cycles, wherever the skip lands
    assert skills.intercepts([(0.0, 0.0)], (6.085, 0.0), (0.0, 0.0), CFG, f) == ([5], [(6.085, 0.0)])
    # running away at 30 m/s from 2 m: after 30 cycles the ball is 2 + 30 (1 - 0.94^30) / 0.619 = 42.9 m out,
    # 41.8 m beyond reach against the player's 30 m: no reach by the horizon, so the horizon and the ball then
    cycles, points = skills.intercepts([(0.0, 0.0)], (2.0, 0.0), (30.0, 0.0), CFG, f)
    assert f[30] == pytest.approx((1 - 0.94**30) / 0.6188, rel=1e-3)
    assert cycles == [30] and points == [(2.0 + 30.0 * f[30], 0.0)]
    # racing: the player on the ball reaches it at 0; nobody after it is even tried
    cycles, points = skills.intercepts([(0.0, 0.0), (0.5, 0.0), (9.0, 9.0)], (0.0, 0.0), (3.0, 0.0), CFG, f, race=3)
    assert cycles == [0, None, None] and points[0] == (0.0, 0.0)


def _state_variables_literal(holder, keepers, takers, centre=(0.0, 0.0)):
    """KEEP-6 read literally: the form state_variables had before its distances were shared."""
    k1 = keepers[holder]
    order = order_by_distance(keepers, k1)
    if order[0] != holder:
        order.remove(holder)
        order.insert(0, holder)
    ks, ts = [keepers[i] for i in order], [takers[j] for j in order_by_distance(takers, k1)]
    cx, cy = centre
    hyp = math.hypot
    state = [hyp(k1[0] - cx, k1[1] - cy)]
    state += [hyp(k[0] - k1[0], k[1] - k1[1]) for k in ks[1:]]
    state += [hyp(t[0] - k1[0], t[1] - k1[1]) for t in ts]
    state += [hyp(k[0] - cx, k[1] - cy) for k in ks[1:]]
    state += [hyp(t[0] - cx, t[1] - cy) for t in ts]
    state += [min(hyp(t[0] - k[0], t[1] - k[1]) for t in ts) for k in ks[1:]]
    state += [min(lane_angle(k1, k, t) for t in ts) for k in ks[1:]]
    return state, order


@pytest.mark.spec("KEEP-6")
@given(st.lists(point, min_size=3, max_size=5), st.lists(point, min_size=2, max_size=4), st.data())
def test_state_variables_are_the_literal_form(keepers, takers, data):
    holder = data.draw(st.integers(0, len(keepers) - 1))
    if data.draw(st.booleans()):  # a keeper or a taker on the holder's very spot
        keepers[data.draw(st.integers(0, len(keepers) - 1))] = keepers[holder]
        takers[0] = keepers[holder]
    assert state_variables(holder, keepers, takers) == _state_variables_literal(holder, keepers, takers)
