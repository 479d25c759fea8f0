"""The learners' discrete observation, a pure function of the poses (SOC-10, SOC-10a, SOC-11; paper §4.1, Fig. 5).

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

That is the reading ``"fig5"``, the default of
``SoccerConfig.observation_bins``.  Two others serve a sensitivity study
(SOC-10a, interpretation SI-15), with the same components in the same order:

``"coarse"``, sizes ``(5, 5, 5, 4, 5)``, 2500 observations
    the distance rings dropped: ``ball`` 0 at the feet else ``1 + quadrant``,
    ``opponent`` = ``pentant``; the rest as ``"fig5"``.  A function of the
    fig5 tuple (:func:`coarse_from_fig5`).
``"fine"``, sizes ``(17, 20, 9, 4, 9)``, 110,160 observations
    twice the angular resolution: ``ball`` 0 at the feet else
    ``1 + 2*octant + ring``, ``opponent`` = ``2*decant + ring``, ``mate`` and
    ``self_from_mate`` 0 within ``min_pass_distance`` else ``1 + octant``;
    ``destination`` as ``"fig5"``.  ``octant``: eight 45° sectors, ``decant``:
    ten 36° sectors, each starting with one centred on the heading.

:func:`sizes` and :func:`n_observations` give a config's sizes and their
product; :func:`flatten` and :func:`unflatten` take the sizes of the reading
(``SIZES``, fig5's, by default).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np

from xol.errors import ObservationError

from .config import SoccerConfig
from .geometry import TWO_PI, Poses, ball_at_feet, bearing, check_poses, distance

__all__ = [
    "SIZES",
    "N_OBSERVATIONS",
    "READING_SIZES",
    "sizes",
    "n_observations",
    "observation_from_poses",
    "learner_observation",
    "flatten",
    "unflatten",
    "coarse_from_fig5",
    "quadrant",
    "pentant",
    "octant",
    "decant",
]

#: Number of bins of each component, in tuple order (the reading ``"fig5"``, SOC-10).
SIZES = (9, 10, 5, 4, 5)
#: Size of the flat observation space, 9*10*5*4*5 (the reading ``"fig5"``).
N_OBSERVATIONS = math.prod(SIZES)
#: Number of bins of each component under each reading of ``observation_bins`` (SOC-10a).
READING_SIZES = {"coarse": (5, 5, 5, 4, 5), "fig5": SIZES, "fine": (17, 20, 9, 4, 9)}

_QUARTER = math.pi / 2
_FIFTH = TWO_PI / 5
_EIGHTH_TURN = TWO_PI / 8
_TENTH_TURN = TWO_PI / 10


def sizes(config: SoccerConfig) -> tuple[int, ...]:
    """The number of bins of each component under ``config.observation_bins`` (SOC-10a).

    Examples
    --------
    >>> from xol.sim.soccer.config import make_config
    >>> sizes(make_config()), sizes(make_config(observation_bins="fine"))
    ((9, 10, 5, 4, 5), (17, 20, 9, 4, 9))
    """
    return READING_SIZES[config.observation_bins]


def n_observations(config: SoccerConfig) -> int:
    """The number of flat observations under ``config.observation_bins``: the product of :func:`sizes` (SOC-10a).

    Examples
    --------
    >>> from xol.sim.soccer.config import make_config
    >>> [n_observations(make_config(observation_bins=b)) for b in ("coarse", "fig5", "fine")]
    [2500, 9000, 110160]
    """
    return math.prod(sizes(config))


def quadrant(beta: float) -> int:
    """0 front, 1 left, 2 back, 3 right: 90° sectors centred on the heading."""
    return int(((beta + math.pi / 4) % TWO_PI) // _QUARTER) % 4


def pentant(beta: float) -> int:
    """Five 72° sectors, 0 centred on the heading, counting counter-clockwise."""
    return int(((beta + math.pi / 5) % TWO_PI) // _FIFTH) % 5


def octant(beta: float) -> int:
    """Eight 45° sectors, 0 centred on the heading, counting counter-clockwise (SOC-10a, ``"fine"``)."""
    return int(((beta + math.pi / 8) % TWO_PI) // _EIGHTH_TURN) % 8


def decant(beta: float) -> int:
    """Ten 36° sectors, 0 centred on the heading, counting counter-clockwise (SOC-10a, ``"fine"``)."""
    return int(((beta + math.pi / 10) % TWO_PI) // _TENTH_TURN) % 10


#: Per reading: the sectors of the ball and the mate, the sectors of the opponent, and whether the
#: ball and the opponent have distance rings (SOC-10, SOC-10a).
_READINGS: dict[str, tuple[Callable[[float], int], Callable[[float], int], bool]] = {
    "fig5": (quadrant, pentant, True),
    "coarse": (quadrant, pentant, False),
    "fine": (octant, decant, True),
}


def _mate_bin(me, mate, config: SoccerConfig, sector: Callable[[float], int]) -> int:
    if distance(me, mate) <= config.min_pass_distance:
        return 0
    return 1 + sector(bearing(me, mate[0], mate[1]))


def _observe(me, mate, opponent, ball, config: SoccerConfig) -> tuple[int, int, int, int, int]:
    sector, opponent_sector, rings = _READINGS[config.observation_bins]
    # ball (9; coarse 5, fine 17)
    if ball_at_feet(me, ball, config):
        b = 0
    elif rings:
        ring = 0 if distance(me, ball) < config.near_distance else 1
        b = 1 + 2 * sector(bearing(me, ball[0], ball[1])) + ring
    else:
        b = 1 + sector(bearing(me, ball[0], ball[1]))
    # opponent (10; coarse 5, fine 20)
    o = opponent_sector(bearing(me, opponent[0], opponent[1]))
    if rings:
        o = 2 * o + (0 if distance(me, opponent) < config.near_distance else 1)
    # destination (4): where a kick along the heading goes relative to the mate
    delta = math.atan2(mate[1] - ball[1], mate[0] - ball[0]) - me[2]
    delta = (delta + math.pi) % TWO_PI - math.pi
    if abs(delta) <= config.aligned_angle:
        d = 0
    elif abs(delta) <= _QUARTER:
        d = 1 if delta > 0 else 2
    else:
        d = 3
    return (b, o, _mate_bin(me, mate, config, sector), d, _mate_bin(mate, me, config, sector))


def learner_observation(poses: Poses, config: SoccerConfig, learner: int) -> tuple[int, int, int, int, int]:
    """The 5-tuple observation of learner ``learner`` (0 or 1) from ``poses`` (SOC-10, SOC-10a).

    In the reading ``config.observation_bins``.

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
    """The observations of ``(learner_0, learner_1)`` from the poses alone (SOC-10, SOC-10a, SOC-11).

    A pure function: the simulator uses it on its true poses, and the camera
    pipeline of paper §5 can use it on measured ones.

    Parameters
    ----------
    poses : Poses or sequence
        ``(learner_0, learner_1, opponent, ball)``; robots ``(x, y, θ)``,
        ball ``(x, y)``, SI units.
    config : SoccerConfig
        Its ``observation_bins`` is the reading of the bins.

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
    >>> from xol.sim.soccer.config import SoccerConfig, make_config
    >>> cfg = SoccerConfig()
    >>> p = Poses((0, 0, 0), (1, 0, math.pi), (0, 1, 0), (0.12, 0.0))
    >>> observation_from_poses(p, cfg)
    ((0, 3, 1, 0, 1), (2, 9, 1, 0, 1))
    >>> observation_from_poses(p, make_config(observation_bins="coarse"))
    ((0, 1, 1, 0, 1), (1, 4, 1, 0, 1))
    """
    poses = check_poses(poses)
    return learner_observation(poses, config, 0), learner_observation(poses, config, 1)


def coarse_from_fig5(observation: tuple[int, ...]) -> tuple[int, int, int, int, int]:
    """The ``"coarse"`` tuple of a ``"fig5"`` tuple: the distance rings dropped (SOC-10a).

    ``ball' = 0 if ball == 0 else 1 + (ball - 1) // 2``, ``opponent' = opponent // 2``;
    ``mate``, ``destination`` and ``self_from_mate`` kept.  Not validated.

    Examples
    --------
    >>> coarse_from_fig5((1, 3, 4, 2, 1)), coarse_from_fig5((8, 9, 0, 3, 4))
    ((1, 1, 4, 2, 1), (4, 4, 0, 3, 4))
    """
    b, o, m, d, s = observation
    return (0 if b == 0 else 1 + (b - 1) // 2, o // 2, m, d, s)


def _check_sizes(given: object) -> tuple[int, ...]:
    """The reading's sizes ``given`` is (a tuple or list equal to one of :data:`READING_SIZES`), or raise (SOC-10a)."""
    if given is SIZES:
        return SIZES
    if isinstance(given, (tuple, list)):
        for known in READING_SIZES.values():
            if tuple(given) == known:
                return known
    raise ObservationError("SOC-10a", f"sizes are those of a reading, one of {list(READING_SIZES.values())}", given)


def flatten(observation: tuple[int, ...], sizes: tuple[int, ...] = SIZES) -> int:
    """The flat index of a 5-tuple observation over the reading's ``sizes`` (SOC-10, SOC-10a).

    Mixed radix, ``ball`` most significant; in ``range(9000)`` for the
    default ``SIZES`` (the reading ``"fig5"``).

    Raises
    ------
    ObservationError
        ``SOC-10`` if ``observation`` is not five integers within ``sizes``;
        ``SOC-10a`` if ``sizes`` are not those of a reading.

    Examples
    --------
    >>> flatten((0, 0, 0, 0, 1)), flatten((8, 9, 4, 3, 4))
    (1, 8999)
    >>> flatten((3, 7, 8, 2, 2), (17, 20, 9, 4, 9))
    22016
    """
    radix = _check_sizes(sizes)
    try:
        values = tuple(observation)
    except TypeError:
        values = ()
    if len(values) != len(radix) or not all(_is_index(v) and 0 <= v < n for v, n in zip(values, radix)):
        raise ObservationError("SOC-10", f"an observation is five bin indices below {radix}", observation)
    return _flatten_over(tuple(int(v) for v in values), radix)


def _is_index(value: object) -> bool:
    """An ``int`` or a numpy integer, not a ``bool`` (numpy integers come from spaces and vector envs)."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def _flatten_over(observation: tuple[int, ...], sizes: tuple[int, ...]) -> int:
    """:func:`flatten` over ``sizes``, unchecked."""
    b, o, m, d, s = observation
    _, n_o, n_m, n_d, n_s = sizes
    return (((b * n_o + o) * n_m + m) * n_d + d) * n_s + s


def unflatten(index: int, sizes: tuple[int, ...] = SIZES) -> tuple[int, int, int, int, int]:
    """The 5-tuple observation of a flat index over the reading's ``sizes``; inverse of :func:`flatten`.

    Raises
    ------
    ObservationError
        ``SOC-10`` if ``index`` is not an integer (``int`` or numpy integer,
        not ``bool``) in ``range(prod(sizes))`` (``range(9000)`` for the
        default ``SIZES``); ``SOC-10a`` if ``sizes`` are not those of a
        reading.

    Examples
    --------
    >>> unflatten(8999), unflatten(691, (5, 5, 5, 4, 5))
    ((8, 9, 4, 3, 4), (1, 1, 4, 2, 1))
    """
    radix = _check_sizes(sizes)
    n_flat = math.prod(radix)
    if not _is_index(index) or not 0 <= index < n_flat:
        raise ObservationError("SOC-10", f"a flat observation lies in range({n_flat})", index)
    index = int(index)
    out = []
    for n in reversed(radix):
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


# --- the other readings in the fast env ------------------------------------------
# ``observe_pair`` gives the reading "fig5".  The env calls ``pair_observer(config)`` instead,
# which is ``observe_pair`` itself for "fig5" (so that reading costs nothing more), a lookup of
# observe_pair's flat fig5 indices for "coarse" (a function of the fig5 tuple, SOC-10a), and the
# spec form ``_observe`` on the floats for "fine".


@functools.cache
def coarse_tables() -> tuple[tuple[tuple[int, int, int, int, int], ...], tuple[int, ...]]:
    """For every flat fig5 observation, its coarse tuple and the flat index of that (SOC-10a).

    Two tuples of length 9000, indexed by the flat fig5 observation:
    :func:`coarse_from_fig5` of its tuple, and that tuple flattened over the
    coarse sizes.  Built once, on first use.
    """
    coarse = READING_SIZES["coarse"]
    tuples = tuple(coarse_from_fig5(unflatten(i)) for i in range(N_OBSERVATIONS))
    return tuples, tuple(_flatten_over(t, coarse) for t in tuples)


def pair_observer(config: SoccerConfig) -> Callable[..., tuple]:
    """The function the fast env calls for both learners' observations in ``config``'s reading (SOC-10a).

    Its arguments and results are those of :func:`observe_pair`:
    ``(ax, ay, at, bx, by, bt, ox, oy, qx, qy, consts)`` to
    ``(tuple_0, tuple_1, flat_0, flat_1)``, in the reading
    ``config.observation_bins``.

    ``"fig5"``
        :func:`observe_pair` itself.
    ``"coarse"``
        :func:`observe_pair`, its flat fig5 indices looked up in
        :func:`coarse_tables`.
    ``"fine"``
        The spec form (:func:`learner_observation`'s ``_observe``) on the
        poses, for both learners, flattened over the fine sizes: the reading
        has no fast twin, and costs that much more per step.
    """
    reading = config.observation_bins
    if reading == "fig5":
        return observe_pair
    if reading == "coarse":
        tuples, flats = coarse_tables()

        def observe_coarse(ax, ay, at, bx, by, bt, ox, oy, qx, qy, consts):
            f0, f1 = observe_pair(ax, ay, at, bx, by, bt, ox, oy, qx, qy, consts)[2:]
            return tuples[f0], tuples[f1], flats[f0], flats[f1]

        return observe_coarse
    fine = READING_SIZES[reading]

    def observe_fine(ax, ay, at, bx, by, bt, ox, oy, qx, qy, consts):
        me, mate, opponent, ball = (ax, ay, at), (bx, by, bt), (ox, oy), (qx, qy)
        t0 = _observe(me, mate, opponent, ball, config)
        t1 = _observe(mate, me, opponent, ball, config)
        return t0, t1, _flatten_over(t0, fine), _flatten_over(t1, fine)

    return observe_fine
