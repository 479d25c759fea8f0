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
]

XY = tuple[float, float]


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


def intercepts(
    players: Sequence[XY], ball: XY, v: XY, config: KeepawayConfig, factors: Sequence[float] | None = None
) -> tuple[list[int], list[XY]]:
    """:func:`intercept` for every player at once: ``(cycles, points)``.

    The ball's path is computed once, as far as the players need it, from
    ``factors`` (:func:`path_factors`, computed here if not given); the same
    rule and the same horizon as :func:`intercept` (the tests hold them equal).
    Plain floats: a simulator calls this every cycle.
    """
    f = path_factors(config) if factors is None else factors
    h = config.intercept_horizon
    reach, step = config.kickable_distance, config.player_speed * config.cycle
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
