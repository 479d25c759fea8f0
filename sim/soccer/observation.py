"""The learners' discrete observation, a pure function of the poses (SOC-10, SOC-11; paper §4.1, Fig. 5).

An observation of a learner is the 5-tuple ``(ball, opponent, mate,
destination, self_from_mate)`` of bin indices with sizes ``(9, 10, 5, 4, 5)``,
or the same tuple flattened into one integer in ``range(9000)`` (mixed radix,
``ball`` most significant).  Bins (Fig. 5 is missing from the paper, so these
are interpretations, see spec/soccer.md):

``ball`` (9)
    0 if the ball is at the learner's feet (a kick would connect, SOC-6);
    else ``1 + 2*quadrant + ring``.
``opponent`` (10)
    ``2*pentant + ring``.
``mate`` (5), ``self_from_mate`` (5)
    0 if the learners are at most ``min_pass_distance`` apart; else
    ``1 + quadrant``; ``self_from_mate`` is the same seen from the mate.
``destination`` (4)
    angle δ from the heading to the direction ball → mate: 0 aligned
    (``|δ| <= aligned_angle``), 1 left, 2 right (``|δ| <= 90°``), 3 behind.

``quadrant`` of a bearing β: 0 front ``[-45°, 45°)``, 1 left ``[45°, 135°)``,
2 back ``[135°, 225°)``, 3 right ``[225°, 315°)``.  ``pentant``: five 72°
sectors starting with front ``[-36°, 36°)`` and going counter-clockwise.
``ring``: 0 if the distance is below ``near_distance``, else 1.
"""

from __future__ import annotations

import math

import numpy as np

from xol.errors import ObservationError

from .config import SoccerConfig
from .geometry import TWO_PI, Poses, ball_at_feet, bearing, check_poses, distance

__all__ = [
    "SIZES",
    "N_OBSERVATIONS",
    "observation_from_poses",
    "learner_observation",
    "flatten",
    "unflatten",
    "quadrant",
    "pentant",
]

#: Number of bins of each component, in tuple order.
SIZES = (9, 10, 5, 4, 5)
#: Size of the flat observation space, 9*10*5*4*5.
N_OBSERVATIONS = math.prod(SIZES)

_QUARTER = math.pi / 2
_FIFTH = TWO_PI / 5


def quadrant(beta: float) -> int:
    """0 front, 1 left, 2 back, 3 right: 90° sectors centred on the heading."""
    return int(((beta + math.pi / 4) % TWO_PI) // _QUARTER) % 4


def pentant(beta: float) -> int:
    """Five 72° sectors, 0 centred on the heading, counting counter-clockwise."""
    return int(((beta + math.pi / 5) % TWO_PI) // _FIFTH) % 5


def _mate_bin(me, mate, config: SoccerConfig) -> int:
    if distance(me, mate) <= config.min_pass_distance:
        return 0
    return 1 + quadrant(bearing(me, mate[0], mate[1]))


def _observe(me, mate, opponent, ball, config: SoccerConfig) -> tuple[int, int, int, int, int]:
    # ball (9)
    if ball_at_feet(me, ball, config):
        b = 0
    else:
        ring = 0 if distance(me, ball) < config.near_distance else 1
        b = 1 + 2 * quadrant(bearing(me, ball[0], ball[1])) + ring
    # opponent (10)
    ring = 0 if distance(me, opponent) < config.near_distance else 1
    o = 2 * pentant(bearing(me, opponent[0], opponent[1])) + ring
    # destination (4): where a kick along the heading goes relative to the mate
    delta = math.atan2(mate[1] - ball[1], mate[0] - ball[0]) - me[2]
    delta = (delta + math.pi) % TWO_PI - math.pi
    if abs(delta) <= config.aligned_angle:
        d = 0
    elif abs(delta) <= _QUARTER:
        d = 1 if delta > 0 else 2
    else:
        d = 3
    return (b, o, _mate_bin(me, mate, config), d, _mate_bin(mate, me, config))


def learner_observation(poses: Poses, config: SoccerConfig, learner: int) -> tuple[int, int, int, int, int]:
    """The 5-tuple observation of learner ``learner`` (0 or 1) from ``poses`` (SOC-10).

    Parameters
    ----------
    poses : Poses
        True or measured poses; not validated here (see
        :func:`observation_from_poses`).
    config : SoccerConfig
    learner : int
        0 or 1.
    """
    me, mate = (poses.learner_0, poses.learner_1) if learner == 0 else (poses.learner_1, poses.learner_0)
    return _observe(me, mate, poses.opponent, poses.ball, config)


def observation_from_poses(poses, config: SoccerConfig) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """The observations of ``(learner_0, learner_1)`` from the poses alone (SOC-10, SOC-11).

    A pure function: the simulator uses it on its true poses, and the camera
    pipeline of paper §5 can use it on measured ones.

    Parameters
    ----------
    poses : Poses or sequence
        ``(learner_0, learner_1, opponent, ball)``; robots ``(x, y, θ)``,
        ball ``(x, y)``, SI units.
    config : SoccerConfig

    Returns
    -------
    tuple
        Two 5-tuples of bin indices, one per learner.

    Raises
    ------
    ObservationError
        ``SOC-11`` if ``poses`` is malformed.

    Examples
    --------
    >>> from xol.sim.soccer.config import SoccerConfig
    >>> cfg = SoccerConfig()
    >>> p = Poses((0, 0, 0), (1, 0, math.pi), (0, 1, 0), (0.12, 0.0))
    >>> observation_from_poses(p, cfg)
    ((0, 3, 1, 0, 1), (2, 9, 1, 0, 1))
    """
    poses = check_poses(poses)
    return learner_observation(poses, config, 0), learner_observation(poses, config, 1)


def flatten(observation: tuple[int, ...]) -> int:
    """The flat index in ``range(9000)`` of a 5-tuple observation (SOC-10).

    Raises
    ------
    ObservationError
        ``SOC-10`` if ``observation`` is not five integers within ``SIZES``.

    Examples
    --------
    >>> flatten((0, 0, 0, 0, 1)), flatten((8, 9, 4, 3, 4))
    (1, 8999)
    """
    try:
        values = tuple(observation)
    except TypeError:
        values = ()
    if len(values) != len(SIZES) or not all(_is_index(v) and 0 <= v < n for v, n in zip(values, SIZES)):
        raise ObservationError("SOC-10", f"an observation is five bin indices below {SIZES}", observation)
    return _flatten(tuple(int(v) for v in values))


def _is_index(value: object) -> bool:
    """An ``int`` or a numpy integer, not a ``bool`` (numpy integers come from spaces and vector envs)."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def _flatten(observation: tuple[int, ...]) -> int:
    b, o, m, d, s = observation
    return (((b * 10 + o) * 5 + m) * 4 + d) * 5 + s


def unflatten(index: int) -> tuple[int, int, int, int, int]:
    """The 5-tuple observation of a flat index; inverse of :func:`flatten`.

    Raises
    ------
    ObservationError
        ``SOC-10`` if ``index`` is not an integer (``int`` or numpy integer,
    not ``bool``) in ``range(9000)``.
    """
    if not _is_index(index) or not 0 <= index < N_OBSERVATIONS:
        raise ObservationError("SOC-10", f"a flat observation lies in range({N_OBSERVATIONS})", index)
    index = int(index)
    out = []
    for n in reversed(SIZES):
        index, v = divmod(index, n)
        out.append(v)
    return out[4], out[3], out[2], out[1], out[0]


# --- the fast twin -------------------------------------------------------------
# The env computes both learners' observations at every decision.  The
# readable form above (``learner_observation`` through ``_observe``, ``bearing``,
# ``quadrant``, ...) calls a dozen small functions per learner; the twin below
# is the same arithmetic, expression for expression and in the same order of
# floating-point operations, written out in one function over plain floats and
# sharing what the two learners have in common (their distance).  The property
# tests in tests/sim/test_soccer_fast.py hold the two equal bit for bit.

_PI = math.pi
_EIGHTH = math.pi / 4
_TENTH = math.pi / 5
# ``int(x // width) % n`` of quadrant and pentant, looked up: ``x`` lies in [0, 2π] (Python's float
# ``%`` by 2π), so ``x // width`` is one of the floats 0.0 … n (n when x rounds to 2π itself).
_SECTOR4 = {float(k): k % 4 for k in range(5)}
_SECTOR5 = {float(k): k % 5 for k in range(6)}


def observation_constants(config: SoccerConfig) -> tuple[float, ...]:
    """The config values :func:`observe_pair` reads, in its argument order."""
    return (
        config.robot_radius,
        config.ball_radius,
        config.kick_reach,
        config.kick_half_angle,
        config.near_distance,
        config.min_pass_distance,
        config.aligned_angle,
    )


def observe_pair(
    ax: float,
    ay: float,
    at: float,
    bx: float,
    by: float,
    bt: float,
    ox: float,
    oy: float,
    qx: float,
    qy: float,
    consts: tuple[float, ...],
):
    """The observations of both learners, as :func:`learner_observation` gives them (SOC-10).

    Parameters
    ----------
    ax, ay, at, bx, by, bt : float
        Poses of ``learner_0`` and ``learner_1``.
    ox, oy : float
        Position of the opponent (its heading plays no part).
    qx, qy : float
        Position of the ball.
    consts : tuple
        :func:`observation_constants` of the config.

    Returns
    -------
    tuple
        ``(tuple_0, tuple_1, flat_0, flat_1)``.
    """
    rr, rb, reach, half, near, min_pass, aligned = consts
    atan2, hypot, pi, two_pi, q, e, f, t = math.atan2, math.hypot, _PI, TWO_PI, _QUARTER, _EIGHTH, _FIFTH, _TENTH
    sector4, sector5 = _SECTOR4, _SECTOR5
    # the learners' distance and the direction of each from the other: mate and self_from_mate
    if hypot(ax - bx, ay - by) <= min_pass:
        ma = mb = 0
    else:
        ma = 1 + sector4[(((atan2(by - ay, bx - ax) - at + pi) % two_pi - pi + e) % two_pi) // q]
        mb = 1 + sector4[(((atan2(ay - by, ax - bx) - bt + pi) % two_pi - pi + e) % two_pi) // q]
    # learner_0: ball (9), opponent (10), destination (4)
    d = hypot(ax - qx, ay - qy)
    beta = (atan2(qy - ay, qx - ax) - at + pi) % two_pi - pi
    if d - rr - rb <= reach and abs(beta) <= half:
        b0 = 0
    else:
        b0 = 1 + 2 * sector4[((beta + e) % two_pi) // q] + (0 if d < near else 1)
    beta = (atan2(oy - ay, ox - ax) - at + pi) % two_pi - pi
    o0 = 2 * sector5[((beta + t) % two_pi) // f] + (0 if hypot(ax - ox, ay - oy) < near else 1)
    delta = (atan2(by - qy, bx - qx) - at + pi) % two_pi - pi
    if abs(delta) <= aligned:
        d0 = 0
    elif abs(delta) <= q:
        d0 = 1 if delta > 0 else 2
    else:
        d0 = 3
    # learner_1, the same with the learners swapped
    d = hypot(bx - qx, by - qy)
    beta = (atan2(qy - by, qx - bx) - bt + pi) % two_pi - pi
    if d - rr - rb <= reach and abs(beta) <= half:
        b1 = 0
    else:
        b1 = 1 + 2 * sector4[((beta + e) % two_pi) // q] + (0 if d < near else 1)
    beta = (atan2(oy - by, ox - bx) - bt + pi) % two_pi - pi
    o1 = 2 * sector5[((beta + t) % two_pi) // f] + (0 if hypot(bx - ox, by - oy) < near else 1)
    delta = (atan2(ay - qy, ax - qx) - bt + pi) % two_pi - pi
    if abs(delta) <= aligned:
        d1 = 0
    elif abs(delta) <= q:
        d1 = 1 if delta > 0 else 2
    else:
        d1 = 3
    return (
        (b0, o0, ma, d0, mb),
        (b1, o1, mb, d1, ma),
        (((b0 * 10 + o0) * 5 + ma) * 4 + d0) * 5 + mb,
        (((b1 * 10 + o1) * 5 + mb) * 4 + d1) * 5 + ma,
    )
