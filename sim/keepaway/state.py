"""The keepers' state variables, in the framework's order (KEEP-6; SSK05 §3.2).

Glossary: ``K1`` the keeper with the ball, ``K2 … Kn`` the other keepers by
distance from ``K1``, ``T1 … Tm`` the takers by distance from ``K1``, ``C``
the centre of the region, ``dist`` Euclidean distance (m), ``ang(Ki, K1,
Tj)`` the angle at ``K1`` between the directions to ``Ki`` and to ``Tj``,
in degrees in [0, 180].  Ties in a sort are broken by the lower index.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["state_variables", "order_by_distance", "lane_angle", "STATE_NAMES", "state_names"]

XY = tuple[float, float]


def order_by_distance(points: Sequence[XY], origin: XY) -> list[int]:
    """Indices of ``points`` by distance from ``origin``, nearest first; ties by the lower index."""
    ox, oy = origin
    hyp = math.hypot
    dists = [hyp(x - ox, y - oy) for x, y in points]
    return sorted(range(len(points)), key=dists.__getitem__)  # a stable sort: ties by index


def lane_angle(k1: XY, k: XY, t: XY) -> float:
    """``ang(K, K1, T)``: the angle at ``k1`` between ``k`` and ``t``, degrees in [0, 180] (framework
    ``VecPosition::getAngleBetweenPoints``); 0 if either point coincides with ``k1``."""
    ax, ay = k[0] - k1[0], k[1] - k1[1]
    bx, by = t[0] - k1[0], t[1] - k1[1]
    na, nb = math.hypot(ax, ay), math.hypot(bx, by)
    if na == 0.0 or nb == 0.0:
        return 0.0
    c = max(-1.0, min(1.0, (ax * bx + ay * by) / (na * nb)))
    return math.degrees(math.acos(c))


def state_variables(
    holder: int, keepers: Sequence[XY], takers: Sequence[XY], centre: XY = (0.0, 0.0)
) -> tuple[list[float], list[int]]:
    """The state variables of the keepers when keeper ``holder`` has the ball (KEEP-6).

    Returns ``(state, order)``: ``state`` the ``4n + 2m - 3`` variables, in the
    order of the framework's ``WorldModel::keeperStateVars``,

    1. ``dist(K1, C)``;
    2. ``dist(K1, Ki)`` for ``i = 2 … n``;
    3. ``dist(K1, Tj)`` for ``j = 1 … m``;
    4. ``dist(Ki, C)`` for ``i = 2 … n``;
    5. ``dist(Tj, C)`` for ``j = 1 … m``;
    6. ``min_j dist(Ki, Tj)`` for ``i = 2 … n``;
    7. ``min_j ang(Ki, K1, Tj)`` for ``i = 2 … n``;

    and ``order`` the keepers' indices by distance from ``K1`` (``order[0]
    == holder``), so that ``PassBall(k)`` passes to ``keepers[order[k]]``.

    Examples
    --------
    >>> s, order = state_variables(0, [(0, 0), (3, 4), (-6, 0)], [(0, 1), (5, 5)], centre=(0, 0))
    >>> [round(v, 3) for v in s]
    [0.0, 5.0, 6.0, 1.0, 7.071, 5.0, 6.0, 1.0, 7.071, 2.236, 6.083, 8.13, 90.0]
    >>> order
    [0, 1, 2]
    """
    # the distances from K1 are those order_by_distance sorts by, and the ones lane_angle takes: made once
    k1x, k1y = keepers[holder]
    hyp, acos, degrees = math.hypot, math.acos, math.degrees
    dk = [hyp(x - k1x, y - k1y) for x, y in keepers]
    order = sorted(range(len(keepers)), key=dk.__getitem__)  # order_by_distance(keepers, k1)
    if order[0] != holder:  # another keeper on the very spot: the holder still comes first
        order.remove(holder)
        order.insert(0, holder)
    dt = [hyp(x - k1x, y - k1y) for x, y in takers]
    t_order = sorted(range(len(takers)), key=dt.__getitem__)  # order_by_distance(takers, k1)
    rest = order[1:]
    ts = [takers[j] for j in t_order]
    cx, cy = centre
    state = [hyp(k1x - cx, k1y - cy)]
    state += [dk[i] for i in rest]
    state += [dt[j] for j in t_order]
    state += [hyp(keepers[i][0] - cx, keepers[i][1] - cy) for i in rest]
    state += [hyp(t[0] - cx, t[1] - cy) for t in ts]
    state += [min(hyp(t[0] - keepers[i][0], t[1] - keepers[i][1]) for t in ts) for i in rest]
    for i in rest:  # min_j lane_angle(k1, Ki, Tj), its float operations in its order
        kx, ky = keepers[i]
        ax, ay, na = kx - k1x, ky - k1y, dk[i]
        angles = []
        for j in t_order:
            tx, ty = takers[j]
            bx, by, nb = tx - k1x, ty - k1y, dt[j]
            if na == 0.0 or nb == 0.0:
                angles.append(0.0)
            else:
                angles.append(degrees(acos(max(-1.0, min(1.0, (ax * bx + ay * by) / (na * nb))))))
        state.append(min(angles))
    return state, order


def state_names(n_keepers: int, n_takers: int) -> tuple[str, ...]:
    """The names of the state variables, in the order of :func:`state_variables`."""
    ks, ts = range(2, n_keepers + 1), range(1, n_takers + 1)
    return (
        ("dist(K1,C)",)
        + tuple(f"dist(K1,K{i})" for i in ks)
        + tuple(f"dist(K1,T{j})" for j in ts)
        + tuple(f"dist(K{i},C)" for i in ks)
        + tuple(f"dist(T{j},C)" for j in ts)
        + tuple(f"min_j dist(K{i},Tj)" for i in ks)
        + tuple(f"min_j ang(K{i},K1,Tj)" for i in ks)
    )


#: The 13 names of 3 vs 2.
STATE_NAMES = state_names(3, 2)
