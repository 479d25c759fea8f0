"""Table 2 of the paper as data (VIS-3..VIS-5; paper §5.3).

The RGB thresholds of each colour, and the classifier they define.

A *colour class* is one of the eight names of Table 2.  A pixel belongs to a
class when each of its channels lies in the class's closed range.  Ranges
overlap (light green and cyan share ``R 100-130, G 140-230, B 140-180``), so
a pixel inside several boxes takes the first of :data:`PRIORITY`; the
classifier is therefore a function.  A pixel inside no box is *unclassified*
(class id 0).

Glossary: ``box`` the three closed ranges of a class, ``bits`` a pixel's set
of matching classes as a bit mask (bit ``i`` for ``PRIORITY[i]``).
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

from xol.errors import ConfigError, ObservationError

__all__ = [
    "THRESHOLDS",
    "PRIORITY",
    "CLASS_ID",
    "MARKER_COLOURS",
    "RENDER_COLOURS",
    "UNCLASSIFIED",
    "check_colour",
    "channel_tables",
    "priority_table",
    "classify",
    "classify_pixel",
    "check_frame",
]

Range = tuple[int, int]

#: Table 2 of the paper, ``{name: ((R lo, hi), (G lo, hi), (B lo, hi))}``,
#: closed ranges of 8-bit levels.  Blue's G is printed "40-30"; it is read as
#: the range 30-40 (spec/vision.md, interpretation VI-1).  White is the single
#: level 255 in each channel, as printed.
THRESHOLDS: MappingProxyType = MappingProxyType(
    {
        "field": ((10, 40), (75, 100), (40, 65)),
        "robot": ((0, 20), (0, 55), (0, 220)),
        "wall": ((255, 255), (255, 255), (255, 255)),
        "ball": ((125, 200), (95, 125), (45, 85)),
        "yellow": ((170, 255), (180, 255), (110, 190)),
        "blue": ((30, 110), (30, 40), (80, 200)),
        "light_green": ((40, 130), (130, 230), (60, 180)),
        "cyan": ((100, 170), (140, 240), (140, 240)),
    }
)

#: The order that resolves overlaps: a pixel inside several boxes is the
#: first of these (VIS-4).  The small blobs the pose depends on come first
#: (ball, then the markers, with cyan before light green because cyan is the
#: only colour that tells robot 2 from robot 1), then the robot body, field
#: and wall.
PRIORITY = ("ball", "yellow", "blue", "cyan", "light_green", "robot", "field", "wall")

#: Class id of each colour in a classified image: ``PRIORITY`` index + 1.
CLASS_ID: MappingProxyType = MappingProxyType({name: i + 1 for i, name in enumerate(PRIORITY)})
#: Class id of a pixel that is none of the colours, in a classified image.
UNCLASSIFIED = 0

#: The colours whose blobs are located: the ball and the four marker colours.
MARKER_COLOURS = ("ball", "yellow", "blue", "cyan", "light_green")

#: The colours the camera view paints (VIS-1), each inside its Table 2 box
#: and, for the overlapping pairs, outside the other's box with a margin of
#: at least 20 levels in one channel.
RENDER_COLOURS: MappingProxyType = MappingProxyType(
    {
        "field": (25, 88, 52),
        "robot": (10, 10, 10),
        "wall": (255, 255, 255),
        "ball": (165, 110, 65),
        "yellow": (215, 220, 150),
        "blue": (70, 35, 140),
        "light_green": (85, 180, 110),
        "cyan": (150, 190, 215),
    }
)


def check_colour(name: object) -> str:
    """Return ``name`` if it is a colour of Table 2, else raise (VIS-3).

    Raises
    ------
    ConfigError
        ``VIS-3`` naming the unknown colour.

    Examples
    --------
    >>> check_colour("cyan")
    'cyan'
    >>> check_colour("magenta")
    Traceback (most recent call last):
    ...
    xol.errors.ConfigError: [VIS-3] unknown colour name (Table 2 has field, robot, wall, ..., cyan); got 'magenta'
    """
    if not isinstance(name, str) or name not in THRESHOLDS:
        raise ConfigError("VIS-3", f"unknown colour name (Table 2 has {', '.join(THRESHOLDS)})", name)
    return name


def _check_thresholds(thresholds) -> dict:
    out = {}
    for name, box in dict(thresholds).items():
        check_colour(name)
        try:
            box = tuple((int(lo), int(hi)) for lo, hi in box)
        except (TypeError, ValueError):
            raise ConfigError("VIS-3", f"the box of {name} must be three (low, high) pairs", box) from None
        if len(box) != 3 or not all(0 <= lo <= hi <= 255 for lo, hi in box):
            raise ConfigError("VIS-3", f"the box of {name} must be three ranges 0 <= low <= high <= 255", box)
        out[name] = box
    return out


def channel_tables(thresholds=THRESHOLDS, colours=PRIORITY) -> np.ndarray:
    """Per-channel bit tables.

    ``tables[c][level]`` has bit ``i`` set iff ``level`` lies in ``colours[i]``'s range of channel ``c``.

    A pixel ``(r, g, b)`` is inside the box of ``colours[i]`` iff bit ``i``
    of ``tables[0][r] & tables[1][g] & tables[2][b]`` is set, so the box test
    of every class costs three table look-ups and two ANDs (VIS-4).

    Returns
    -------
    numpy.ndarray
        Shape ``(3, 256)``, dtype uint8 (at most 8 colours).

    Raises
    ------
    ConfigError
        ``VIS-3`` for an unknown colour or a malformed range.
    """
    boxes = _check_thresholds(thresholds)
    colours = [check_colour(c) for c in colours]
    if len(colours) > 8 or len(set(colours)) != len(colours):
        raise ConfigError("VIS-3", "at most 8 distinct colours fit one uint8 bit mask", colours)
    tables = np.zeros((3, 256), dtype=np.uint8)
    for i, name in enumerate(colours):
        for c, (lo, hi) in enumerate(boxes[name]):
            tables[c, lo : hi + 1] |= np.uint8(1 << i)
    return tables


def priority_table(ids) -> np.ndarray:
    """``table[bits]`` is ``ids[i]`` for the lowest set bit ``i`` of ``bits``, 0 for no bit (VIS-4).

    ``ids[i]`` is the class id to report for the ``i``-th colour of the
    priority order; pass 0 to ignore a colour.
    """
    table = np.zeros(256, dtype=np.uint8)
    for bits in range(1, 256):
        lowest = (bits & -bits).bit_length() - 1
        table[bits] = ids[lowest] if lowest < len(ids) else 0
    return table


def check_frame(frame: object, shape: tuple[int, int] | None = None) -> np.ndarray:
    """Return ``frame`` if it is an RGB frame, else raise (VIS-6).

    Parameters
    ----------
    frame : object
        Must be a numpy array of dtype uint8 and shape ``(H, W, 3)``.
    shape : (int, int), optional
        The required ``(H, W)``, e.g. the camera's ``(height, width)``.

    Raises
    ------
    ObservationError
        ``VIS-6`` naming the wrong type, dtype or shape.
    """
    if not isinstance(frame, np.ndarray):
        raise ObservationError("VIS-6", "a frame must be a numpy array", type(frame).__name__)
    if frame.dtype != np.uint8:
        raise ObservationError("VIS-6", "a frame must have dtype uint8", str(frame.dtype))
    if frame.ndim != 3 or frame.shape[2] != 3 or 0 in frame.shape:
        raise ObservationError("VIS-6", "a frame must have shape (H, W, 3)", frame.shape)
    if shape is not None and frame.shape[:2] != tuple(shape):
        raise ObservationError("VIS-6", f"a frame of this camera must have shape {(*shape, 3)}", frame.shape)
    return frame


_TABLES = channel_tables()
_ALL = priority_table([CLASS_ID[c] for c in PRIORITY])


def classify(frame: np.ndarray) -> np.ndarray:
    """The class id of every pixel of an RGB frame under Table 2 and :data:`PRIORITY` (VIS-4).

    Parameters
    ----------
    frame : numpy.ndarray
        ``(H, W, 3)`` uint8; checked by :func:`check_frame`.

    Returns
    -------
    numpy.ndarray
        ``(H, W)`` uint8 of :data:`CLASS_ID` values, 0 where no box holds the pixel.

    Examples
    --------
    >>> frame = np.array([[[150, 190, 215], [110, 200, 150], [1, 2, 3], [0, 255, 0]]], dtype=np.uint8)
    >>> [PRIORITY[i - 1] if i else None for i in classify(frame)[0]]
    ['cyan', 'cyan', 'robot', None]
    """
    check_frame(frame)
    bits = _TABLES[0].take(frame[:, :, 0])
    bits &= _TABLES[1].take(frame[:, :, 1])
    bits &= _TABLES[2].take(frame[:, :, 2])
    return _ALL.take(bits)


def classify_pixel(rgb) -> str | None:
    """The colour name of one pixel, by the literal rule: the first of :data:`PRIORITY` whose box holds it (VIS-4).

    The spec form of :func:`classify`, for tests and readers.
    """
    r, g, b = (int(v) for v in rgb)
    for name in PRIORITY:
        (r0, r1), (g0, g1), (b0, b1) = THRESHOLDS[name]
        if r0 <= r <= r1 and g0 <= g <= g1 and b0 <= b <= b1:
            return name
    return None
