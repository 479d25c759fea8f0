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
    if len(observation) != len(SIZES) or not all(
        isinstance(v, int) and 0 <= v < n for v, n in zip(observation, SIZES)
    ):
        raise ObservationError("SOC-10", f"an observation is five bin indices below {SIZES}", observation)
    return _flatten(observation)


def _flatten(observation: tuple[int, ...]) -> int:
    b, o, m, d, s = observation
    return (((b * 10 + o) * 5 + m) * 4 + d) * 5 + s


def unflatten(index: int) -> tuple[int, int, int, int, int]:
    """The 5-tuple observation of a flat index; inverse of :func:`flatten`.

    Raises
    ------
    ObservationError
        ``SOC-10`` if ``index`` is not an integer in ``range(9000)``.
    """
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < N_OBSERVATIONS:
        raise ObservationError("SOC-10", f"a flat observation lies in range({N_OBSERVATIONS})", index)
    out = []
    for n in reversed(SIZES):
        index, v = divmod(index, n)
        out.append(v)
    return tuple(reversed(out))
