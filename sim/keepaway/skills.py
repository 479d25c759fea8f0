"""The players' skills and the fixed policies around the keepers' decision (KEEP-7, KEEP-8, KEEP-9).

Pure functions over plain floats, after the framework's ``BasicPlayer`` and
``KeepawayPlayer``: the ball's path (``predictPosAfterNrCycles``), who is
fastest to it (``getFastestInSetTo``), GetOpen on the grid
(``leastCongestedPointForPassInRectangle``), HoldBall's spot (``holdBall``),
a pass's kick (``kickTo`` with ``PassEndSpeed``) and a move (``moveToPos``).
The ball slows continuously at ``decay_rate`` (the field's damping), so its
path is ``B(t) = B + v (1 - exp(-k t)) / k``.

Glossary: ``B`` ball position, ``v`` velocity (m/s), ``k`` the decay rate
(1/s), ``c`` the cycle (s).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from itertools import chain

import numpy as np

from .config import KeepawayConfig

__all__ = [
    "ball_after",
    "intercept",
    "fastest",
    "grid",
    "get_open_point",
    "lane_is_open",
    "hold_target",
    "kick_velocity",
    "pass_velocity",
    "move_velocity",
    "mark_target",
    "coast",
    "intercepts",
    "path_factors",
    "open_spots",
    "OpenSpots",
]

XY = tuple[float, float]

#: What :func:`intercepts` takes off a skip for rounding (m): far above the floats' error, far below a cycle's reach.
_SKIP_MARGIN = 1e-6


def ball_after(ball: XY, v: XY, t: float, config: KeepawayConfig) -> XY:
    """Where a free ball at ``ball`` moving at ``v`` is after ``t`` seconds."""
    k = config.decay_rate
    f = (1.0 - math.exp(-k * t)) / k
    return (ball[0] + v[0] * f, ball[1] + v[1] * f)


def intercept(player: XY, ball: XY, v: XY, config: KeepawayConfig) -> tuple[int, XY]:
    """``(cycles, point)``: the first whole cycle ``i <= intercept_horizon`` at which ``player`` can reach the
    ball's path, and the ball's position then (KEEP-8).

    The ball is within reach after ``i`` cycles when ``dist(player, B(i c)) -
    kickable_distance <= player_speed * i * c``.  If no cycle up to the
    horizon is, the horizon and the ball's position then.
    """
    px, py = player
    reach, step = config.kickable_distance, config.player_speed * config.cycle
    k, c = config.decay_rate, config.cycle
    d = math.exp(-k * c)
    f, g = 0.0, 1.0  # (1 - d^i) / k and d^i
    for i in range(config.intercept_horizon + 1):
        bx, by = ball[0] + v[0] * f, ball[1] + v[1] * f
        if math.hypot(bx - px, by - py) - reach <= step * i:
            return i, (bx, by)
        g *= d
        f = (1.0 - g) / k
    return config.intercept_horizon, (bx, by)


def fastest(players: Sequence[XY], ball: XY, v: XY, config: KeepawayConfig) -> tuple[int, int, XY]:
    """``(index, cycles, point)`` of the player of ``players`` who reaches the ball first; ties by the lower
    index (KEEP-8)."""
    best = (config.intercept_horizon + 1, 0, ball)
    for i, p in enumerate(players):
        cycles, point = intercept(p, ball, v, config)
        if cycles < best[0]:
            best = (cycles, i, point)
    return best[1], min(best[0], config.intercept_horizon), best[2]


def path_factors(config: KeepawayConfig) -> list[float]:
    """``(1 - exp(-k c i)) / k`` for ``i = 0 … intercept_horizon``: a free ball moving at ``v`` is at
    ``B + v * factors[i]`` after ``i`` cycles (for :func:`intercepts`)."""
    i = np.arange(config.intercept_horizon + 1)
    k = config.decay_rate
    return ((1.0 - np.exp(-k * config.cycle * i)) / k).tolist()


def _reach_rule(config: KeepawayConfig, factors: Sequence[float] | None) -> tuple[Sequence[float], int, float, float]:
    """``(factors, horizon, reach, step)`` of the reach test ``dist - reach <= step * i`` (KEEP-8)."""
    f = path_factors(config) if factors is None else factors
    return f, config.intercept_horizon, config.kickable_distance, config.player_speed * config.cycle


def intercepts(
    players: Sequence[XY],
    ball: XY,
    v: XY,
    config: KeepawayConfig,
    factors: Sequence[float] | None = None,
    race: int = 0,
) -> tuple[list[int | None], list[XY | None]]:
    """:func:`intercept` for every player at once: ``(cycles, points)``.

    The ball's positions come from ``factors`` (:func:`path_factors`,
    computed here if not given); the same rule and the same horizon as
    :func:`intercept` (the tests hold them equal).  Plain floats: a simulator
    calls this every cycle.

    With ``race = k`` the first ``k`` players race to the ball, as
    :func:`fastest` asks: each of them is tried only for cycles before the
    fastest so far (ties go to the lower index), and one that cannot beat it
    gets ``None`` for its cycles and point; so the winner is the last of them
    with a value, and its cycles and point are those of the full scan.

    A player's cycles are not all tried.  From a cycle ``i`` at which the ball
    is ``r`` from the player and still ``gap = r - reach - step * i`` out of
    reach, its distance at a later cycle ``l`` is at least ``r + (f[l] - f[i])
    w`` (``w`` its velocity's component away from the player: the distance is
    at least the projection on the direction from the player); ``f`` is
    concave, so ``f[l] - f[i]`` is at most ``(l - i) (f[i+1] - f[i])`` and at
    least ``(l - i) (f[h] - f[i]) / (h - i)``.  So the gap shrinks by at most
    ``rate`` a cycle and no cycle before ``i + gap / rate`` is a reach (less
    ``_SKIP_MARGIN`` for rounding): the cycles skipped are exactly ones
    at which the test would fail, and the first reach, and the ball's position
    then, are the same floats as the cycle-by-cycle scan's
    (``_intercepts_scan``, which the tests run beside this one).  About 3
    cycles are tried per player instead of 15.
    """
    f, h, reach, step = _reach_rule(config, factors)
    bx, by = ball
    vx, vy = v
    hyp = math.hypot
    margin = _SKIP_MARGIN
    cycles: list[int | None] = []
    points: list[XY | None] = []
    best = h + 1  # the racers' fastest so far
    for n, (px, py) in enumerate(players):
        last = best - 1 if n < race else h  # the last cycle worth trying
        i = 0
        while i <= last:
            fi = f[i]
            qx, qy = bx + vx * fi, by + vy * fi
            ex, ey = qx - px, qy - py
            r = hyp(ex, ey)
            d, s = r - reach, step * i
            if d <= s or i == h:  # the scan's test, ``hyp(...) - reach <= step * i``; or no reach by the horizon
                break
            w = (ex * vx + ey * vy) / r  # r > reach > 0 here
            rate = step - w * ((f[h] - fi) / (h - i) if w >= 0.0 else f[i + 1] - fi)
            skip = (d - s - margin) / rate if rate > 0.0 else h
            i += math.ceil(skip) if skip > 1.0 else 1
        if i > last:
            if last < h:
                cycles.append(None)
                points.append(None)
                continue
            i, fi = h, f[h]  # no reach by the horizon: the horizon and the ball then
            qx, qy = bx + vx * fi, by + vy * fi
        if n < race:
            best = i
        cycles.append(i)
        points.append((qx, qy))
    return cycles, points


def _intercepts_scan(
    players: Sequence[XY], ball: XY, v: XY, config: KeepawayConfig, factors: Sequence[float] | None = None
) -> tuple[list[int], list[XY]]:
    """:func:`intercepts` trying every cycle in turn: its reference form (the tests hold the two equal)."""
    f, h, reach, step = _reach_rule(config, factors)
    bx, by = ball
    vx, vy = v
    hyp = math.hypot
    path = [(bx + vx * fi, by + vy * fi) for fi in f]
    cycles: list[int] = []
    points: list[XY] = []
    for px, py in players:
        found = h
        for i, (qx, qy) in enumerate(path):
            if hyp(qx - px, qy - py) - reach <= step * i:
                found = i
                break
        cycles.append(found)
        points.append(path[found])
    return cycles, points


def open_spots(
    getting_open: Sequence[int],
    players: Sequence[XY],
    takers: Sequence[XY],
    pass_from: XY,
    config: KeepawayConfig,
    points: Sequence[XY],
) -> list[XY]:
    """:func:`get_open_point` for each player of ``getting_open`` at once, the lanes and distances shared.

    Plain floats, the congestion of a point summed over the players in their
    order and the player's own share taken off after, as numpy sums a row of
    :func:`get_open_point`'s table; only the points with an open lane are
    scored.  A simulator calls this every cycle.
    """
    hyp = math.hypot
    sx, sy = pass_from
    lanes = _lanes_from(pass_from, takers)
    w2 = config.cone_width * config.cone_width
    best = [-1] * len(getting_open)
    least = [math.inf] * len(getting_open)
    for p, (gx, gy) in enumerate(points):
        if not _lane_open_to(gx - sx, gy - sy, lanes, w2):
            continue
        row = [hyp(gx - px, gy - py) for px, py in players]
        total = 0.0
        for k, d in enumerate(row):
            row[k] = x = 1.0 / d if d > 0.0 else 0.0
            total += x
        for j, me in enumerate(getting_open):
            c = total - row[me]
            if c < least[j]:
                best[j], least[j] = p, c
    return [(0.0, 0.0) if b < 0 else (float(points[b][0]), float(points[b][1])) for b in best]


class OpenSpots:
    """:func:`open_spots` for one configuration, fast: the same points, found with the congestion in numpy.

    ``OpenSpots(config, n_players)(getting_open, players, takers, pass_from)``
    is ``open_spots(getting_open, players, takers, pass_from, config,
    points)`` with ``points`` the grid of :func:`grid`, to the last bit
    (the tests hold them equal on random and tied layouts), for
    ``n_players`` players.

    How: the congestion of every grid point for every player of
    ``getting_open`` is computed at once in numpy (``np.hypot``, a
    reciprocal, a matrix product for the sums); these differ from
    :func:`open_spots`' plain floats in the last bits only, by less than
    ``KAPPA`` times the largest total congestion (an error bound of about
    ``(8 + 2 n) 2^-53`` times it, ``n`` the players).  Each player takes
    the points in order of that congestion and tests the lanes only of
    those it reaches (the lanes cost more than the congestion, and the
    least congested point is usually open), so lanes are tested for a
    point or two instead of 25; the first open point is its spot if every
    other point within ``KAPPA`` of it is closed, so that no rounding can
    change the order.  Otherwise (a tie or a near tie) its spot is
    computed by :func:`open_spots` itself, which breaks ties in grid order,
    and so it is too when a player stands exactly on a grid point (a
    distance 0, left out of the congestion).
    """

    #: The near-tie tolerance, relative to the largest total congestion.
    KAPPA = 1e-12

    def __init__(self, config: KeepawayConfig, n_players: int) -> None:
        pts = grid(config)
        m = config.grid_points
        self.config = config
        self.points: list[XY] = [(float(x), float(y)) for x, y in pts.tolist()]
        self._xs, self._ys = set(pts[::m, 0].tolist()), set(pts[:m, 1].tolist())
        self._coords = self._xs | self._ys
        # rows x, y, x, y, ... of the grid, against a column x0, y0, x1, y1, ... of the players
        self._grid2 = np.repeat(pts.T[None, :, :], n_players, axis=0).reshape(2 * n_players, len(pts))
        self._n = n_players
        self._weights: dict[tuple[int, ...], np.ndarray] = {}
        self._w2 = config.cone_width * config.cone_width

    def _weigh(self, getting_open: Sequence[int]) -> np.ndarray:
        """The sums of the players' shares: a row per player getting open, the others' 1, then a row of 1."""
        w = np.ones((len(getting_open) + 1, self._n))
        for j, me in enumerate(getting_open):
            w[j, me] = 0.0
        return w

    def __call__(
        self, getting_open: Sequence[int], players: Sequence[XY], takers: Sequence[XY], pass_from: XY
    ) -> list[XY]:
        """The spots of the players ``getting_open``, as :func:`open_spots`."""
        points = self.points
        flat = list(chain.from_iterable(players))  # x0, y0, x1, y1, ...
        if not self._coords.isdisjoint(flat) and any(x in self._xs and y in self._ys for x, y in players):
            return open_spots(getting_open, players, takers, pass_from, self.config, points)  # a distance 0
        weights = self._weights.get(tuple(getting_open))
        if weights is None:
            weights = self._weights[tuple(getting_open)] = self._weigh(getting_open)
        z = self._grid2 - np.array(flat)[:, None]
        # each getting-open player's congestion, the others' shares summed, and last the total of all
        *congestion, totals = (weights @ (1.0 / np.hypot(z[0::2], z[1::2]))).tolist()
        tol = self.KAPPA * max(totals)
        sx, sy = pass_from
        lanes, w2, inf = _lanes_from(pass_from, takers), self._w2, math.inf
        is_open: list[bool | None] = [None] * len(points)
        spots: list[XY] = []
        for me, c in zip(getting_open, congestion):
            spot: XY | None = (0.0, 0.0)  # no lane open: the centre
            least = min(c)
            while least < inf:
                b = c.index(least)
                c[b] = inf
                if is_open[b] is None:
                    is_open[b] = _lane_open_to(points[b][0] - sx, points[b][1] - sy, lanes, w2)
                if not is_open[b]:
                    least = min(c)
                    continue
                # b is the least congested open point; is every other open point clearly more congested?
                spot = points[b]
                nxt = min(c)
                while nxt - least <= tol:
                    k = c.index(nxt)
                    if is_open[k] is None:
                        is_open[k] = _lane_open_to(points[k][0] - sx, points[k][1] - sy, lanes, w2)
                    if is_open[k]:
                        spot = None  # a near tie: open_spots decides
                        break
                    c[k] = inf
                    nxt = min(c)
                break
            if spot is None:
                spot = open_spots([me], players, takers, pass_from, self.config, points)[0]
            spots.append(spot)
        return spots


def grid(config: KeepawayConfig) -> np.ndarray:
    """GetOpen's candidate points, ``(grid_points ** 2, 2)``: x outer, y inner, both ascending (KEEP-9).

    ``grid_points`` evenly spaced values per axis from ``grid_border`` to
    ``1 - grid_border`` of the region: for 20 m and 0.15, -7, -3.5, 0, 3.5 and 7.
    """
    n, b = config.grid_points, config.grid_border
    xs = np.linspace(-config.length / 2 + b * config.length, config.length / 2 - b * config.length, n)
    ys = np.linspace(-config.width / 2 + b * config.width, config.width / 2 - b * config.width, n)
    return np.array([(x, y) for x in xs for y in ys], dtype=float)


def _lanes_from(start: XY, takers: Sequence[XY]) -> list[tuple[float, float, float]]:
    """Each taker relative to ``start``: ``(ux, uy, ux² + uy²)``, for :func:`_lane_open_to`."""
    sx, sy = start
    out = []
    for tx, ty in takers:
        ux, uy = tx - sx, ty - sy
        out.append((ux, uy, ux * ux + uy * uy))
    return out


def _lane_open_to(dx: float, dy: float, lanes: Sequence[tuple[float, float, float]], w2: float) -> bool:
    """:func:`lane_is_open` for the one point ``start + (dx, dy)``, in plain floats; ``w2`` the width squared."""
    length2 = dx * dx + dy * dy
    safe = length2 if length2 > 0.0 else 1.0
    for ux, uy, u2 in lanes:
        if u2 < length2:
            t = (ux * dx + uy * dy) / safe
            if 0.0 <= t <= 1.0:
                qx, qy = t * dx, t * dy  # the foot, relative to start
                ex, ey = ux - qx, uy - qy
                if ex * ex + ey * ey < w2 * (qx * qx + qy * qy):
                    return False
    return True


def lane_is_open(start: XY, points: Sequence[XY] | np.ndarray, takers: Sequence[XY], width: float) -> np.ndarray:
    """Whether no taker lies in the cone from ``start`` to each of ``points`` (framework ``getNrInSetInCone``).

    A taker ``T`` is in the cone to ``P`` when its foot ``Q`` on the line
    ``start``–``P`` lies between the two, ``dist(Q, T) < width * dist(Q,
    start)``, and ``dist(start, T) < dist(start, P)``.
    """
    lanes, (sx, sy) = _lanes_from(start, takers), start
    return np.array([_lane_open_to(float(x) - sx, float(y) - sy, lanes, width * width) for x, y in points], dtype=bool)


def get_open_point(
    me: int, players: Sequence[XY], takers: Sequence[XY], pass_from: XY, config: KeepawayConfig, points=None
) -> XY:
    """GetOpen's target for player ``me`` of ``players`` (KEEP-9).

    The grid point of least *congestion*, ``sum over the other players p of
    1 / dist(p, point)`` (a player exactly on the point is left out), among
    the points whose lane from ``pass_from`` is open (:func:`lane_is_open`);
    ties by grid order.  If no lane is open, the centre of the region.
    ``players`` are all players (keepers and takers); ``takers`` the takers.
    """
    pts = grid(config) if points is None else points
    congestion = np.zeros(len(pts))
    for i, (x, y) in enumerate(players):
        if i == me:
            continue
        d = np.hypot(pts[:, 0] - x, pts[:, 1] - y)
        congestion += np.divide(1.0, d, out=np.zeros_like(d), where=d > 0.0)
    congestion[~lane_is_open(pass_from, pts, takers, config.cone_width)] = np.inf
    best = int(np.argmin(congestion))
    if not math.isfinite(congestion[best]):
        return (0.0, 0.0)
    return (float(pts[best, 0]), float(pts[best, 1]))


def _normalise(a: float) -> float:
    """An angle in radians wrapped into (-pi, pi]."""
    a = math.fmod(a + math.pi, 2 * math.pi)
    if a <= 0.0:
        a += 2 * math.pi
    return a - math.pi


def hold_target(
    me: XY,
    opponents: Sequence[XY],
    opponent_v: Sequence[XY],
    ball: XY,
    distance: float,
    config: KeepawayConfig,
) -> XY:
    """Where HoldBall keeps the ball: ``distance`` from ``me`` (KEEP-7, framework ``holdBall``).

    If the opponent closest to the ball is within ``shield_range`` of it, at
    the direction from that opponent to ``me`` turned by 45° to the side the
    opponent is not heading to (its velocity's direction stands for its body
    angle; at rest, +45°); otherwise toward the centre of the region (the
    framework keeps it in front of the body, which these players do not have).
    """
    ang = math.atan2(-me[1], -me[0]) if me != (0.0, 0.0) else 0.0
    if opponents:
        dists = [math.hypot(o[0] - ball[0], o[1] - ball[1]) for o in opponents]
        j = min(range(len(opponents)), key=lambda i: (dists[i], i))
        if dists[j] < config.shield_range:
            ox, oy = opponents[j]
            ang = math.atan2(me[1] - oy, me[0] - ox)
            vx, vy = opponent_v[j]
            heading = math.atan2(vy, vx) if (vx or vy) else ang
            sign = -1.0 if _normalise(heading - ang) > 0.0 else 1.0
            ang += sign * math.pi / 4
    return (me[0] + distance * math.cos(ang), me[1] + distance * math.sin(ang))


def coast(me: XY, v: XY, config: KeepawayConfig) -> XY:
    """Where a player at ``me`` moving at ``v`` is after one cycle of braking at ``player_accel`` (the
    framework's ``predictAgentPos(1, 0)``, for where HoldBall keeps the ball)."""
    speed = math.hypot(*v)
    if speed == 0.0:
        return me
    a, c = config.player_accel, config.cycle
    s = speed * speed / (2 * a) if speed < a * c else speed * c - a * c * c / 2
    return (me[0] + v[0] / speed * s, me[1] + v[1] / speed * s)


def kick_velocity(ball: XY, target: XY, config: KeepawayConfig) -> XY:
    """The ball velocity that carries it from ``ball`` to ``target`` in one cycle (a kick close to the body)."""
    k, c = config.decay_rate, config.cycle
    s = k / (1.0 - math.exp(-k * c))
    return ((target[0] - ball[0]) * s, (target[1] - ball[1]) * s)


def pass_velocity(ball: XY, target: XY, config: KeepawayConfig) -> XY:
    """The kick of a pass to ``target``: toward it, at the speed that arrives with ``pass_end_speed``.

    A ball slowing at rate ``k`` covers ``(v0 - v1) / k`` while slowing from
    ``v0`` to ``v1``, so ``v0 = pass_end_speed + k * dist`` (framework
    ``kickTo``); the cap on a kick applies afterwards.
    """
    dx, dy = target[0] - ball[0], target[1] - ball[1]
    d = math.hypot(dx, dy)
    if d == 0.0:
        return (0.0, 0.0)
    speed = config.pass_end_speed + config.decay_rate * d
    return (dx / d * speed, dy / d * speed)


def move_velocity(me: XY, target: XY, config: KeepawayConfig) -> XY:
    """Toward ``target`` at ``player_speed``, slower on the last cycle so as not to overshoot (``moveToPos``)."""
    dx, dy = target[0] - me[0], target[1] - me[1]
    d = math.hypot(dx, dy)
    if d == 0.0:
        return (0.0, 0.0)
    speed = min(config.player_speed, d / config.cycle)
    return (dx / d * speed, dy / d * speed)


def mark_target(keeper: XY, ball: XY, config: KeepawayConfig) -> XY:
    """A marking spot: ``mark_distance`` from ``keeper`` toward the ball (framework ``MARK_BALL``)."""
    dx, dy = ball[0] - keeper[0], ball[1] - keeper[1]
    d = math.hypot(dx, dy)
    if d == 0.0:
        return keeper
    m = min(config.mark_distance, d)
    return (keeper[0] + dx / d * m, keeper[1] + dy / d * m)
