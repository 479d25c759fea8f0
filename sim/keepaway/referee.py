"""The keepaway referee: when an episode ends (KEEP-4), and where the next one starts (KEEP-5).

Both follow rcssserver's ``KeepawayRef`` (``src/referee.cpp``): ``judge`` is
its ``analyse`` for one cycle, ``start_positions`` its ``resetField``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .config import KeepawayConfig

__all__ = ["OUTCOMES", "TAKEN", "OUT", "judge", "start_positions"]

#: The two ways an episode ends: a taker kept the ball (``"taken"``) or the ball left the region (``"out"``).
TAKEN, OUT = "taken", "out"
#: Both, in that order: the penalty kinds of the XoL learners (KEEP-16).
OUTCOMES = (TAKEN, OUT)

XY = tuple[float, float]


def judge(
    ball: XY, keepers: Sequence[XY], takers: Sequence[XY], count: int, config: KeepawayConfig
) -> tuple[str | None, int]:
    """One cycle of the referee: ``(outcome, count)`` (KEEP-4).

    In this order: ``"out"`` if the ball is not strictly inside the region;
    ``"taken"`` if ``count`` (cycles of taker possession so far) has reached
    ``turnover_cycles``; otherwise the count goes up by one if any taker is
    within ``kickable_distance`` of the ball (strictly), else drops to 0 if a
    keeper is, else stays.  A taker's possession counts even when a keeper is
    near the ball too, as rcssserver's loop does (a taker found ends it).

    Examples
    --------
    >>> from xol.sim.keepaway.config import KeepawayConfig
    >>> cfg = KeepawayConfig()
    >>> judge((0.0, 0.0), [(5.0, 0.0)], [(1.0, 0.0)], 0, cfg)
    (None, 1)
    >>> judge((10.0, 0.0), [(5.0, 0.0)], [(1.0, 0.0)], 0, cfg)
    ('out', 0)
    """
    bx, by = ball
    if not (abs(bx) < config.length / 2 and abs(by) < config.width / 2):
        return OUT, count
    if count >= config.turnover_cycles:
        return TAKEN, count
    reach2 = config.kickable_distance**2
    for x, y in takers:
        if (x - bx) ** 2 + (y - by) ** 2 < reach2:
            return None, count + 1
    for x, y in keepers:
        if (x - bx) ** 2 + (y - by) ** 2 < reach2:
            return None, 0
    return None, count


def start_positions(rng: np.random.Generator, config: KeepawayConfig) -> tuple[list[XY], list[XY], XY]:
    """The referee's reset: ``(keepers, takers, ball)`` (KEEP-5).

    A uniformly drawn first corner ``c`` (``rng.integers(n_keepers)``);
    keeper ``i`` goes to corner ``(c + i) mod n_keepers``, where corner 0 is
    ``(-L/2, -W/2)``, 1 ``(+L/2, -W/2)``, 2 ``(+L/2, +W/2)``, each moved
    inward by ``uniform(0, start_jitter)`` along each axis, and any further
    corner (the fourth keeper of 4 vs 3) is ``uniform(-1, 1)`` about the
    centre.  Every taker is at the fourth corner ``(-L/2, +W/2)`` moved
    inward likewise.  The ball is at ``(-L/2 + ball_inset, -W/2 +
    ball_inset)``, at rest.  The draws are made in that order (the corner,
    then each keeper's x and y, then each taker's).
    """
    hl, hw, j = config.length / 2, config.width / 2, config.start_jitter
    first = int(rng.integers(config.n_keepers))
    keepers: list[XY] = []
    for i in range(config.n_keepers):
        corner = (first + i) % config.n_keepers
        if corner == 0:
            xy = (-hl + rng.uniform(0, j), -hw + rng.uniform(0, j))
        elif corner == 1:
            xy = (hl - rng.uniform(0, j), -hw + rng.uniform(0, j))
        elif corner == 2:
            xy = (hl - rng.uniform(0, j), hw - rng.uniform(0, j))
        else:
            xy = (rng.uniform(-1, 1), rng.uniform(-1, 1))
        keepers.append((float(xy[0]), float(xy[1])))
    takers = [(float(-hl + rng.uniform(0, j)), float(hw - rng.uniform(0, j))) for _ in range(config.n_takers)]
    ball = (-hl + config.ball_inset, -hw + config.ball_inset)
    return keepers, takers, ball
