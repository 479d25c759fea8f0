"""Frames in, marker and ball blobs out: RGB thresholds, connected components and centroids (VIS-4..VIS-6; paper §5.3).

One pass of three table look-ups classifies every pixel into the ball and
marker colours of Table 2 (the others are not needed to find poses);
:func:`scipy.ndimage.label` then finds their 8-connected components in one
call, and the centroid of each component is the mean of its pixel centres.

Glossary: ``(u, v)`` image coordinates of :mod:`xol.sim.vision.camera`,
``label`` a component's number, ``area`` its pixel count.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy import ndimage

from .colours import MARKER_COLOURS, PRIORITY, channel_tables, check_frame, priority_table

__all__ = ["Blob", "find_blobs"]

_TABLES = channel_tables()
# class ids 1..5 for the marker colours in MARKER_COLOURS order, 0 for the rest
_MARKER_ID = priority_table([MARKER_COLOURS.index(c) + 1 if c in MARKER_COLOURS else 0 for c in PRIORITY])
_EIGHT = np.ones((3, 3), dtype=bool)


class Blob(NamedTuple):
    """A connected component of one colour: its colour name, pixel count and centroid ``(u, v)``."""

    colour: str
    area: int
    u: float
    v: float


def find_blobs(frame: np.ndarray, min_area: int = 1, shape: tuple[int, int] | None = None) -> list[Blob]:
    """The blobs of the ball and marker colours in ``frame``, each of at least ``min_area`` pixels (VIS-4, VIS-5).

    Parameters
    ----------
    frame : numpy.ndarray
        ``(H, W, 3)`` uint8 RGB.
    min_area : int
        Smaller components (specks of pixel noise) are dropped.
    shape : (int, int), optional
        Required ``(H, W)``, checked by :func:`~xol.sim.vision.colours.check_frame`.

    Returns
    -------
    list of Blob
        In label order (raster order of each component's first pixel).  A
        component takes the colour of most of its pixels (ties: the first of
        ``MARKER_COLOURS``); touching blobs of two colours are one component.

    Raises
    ------
    ObservationError
        ``VIS-6`` for a frame of the wrong type, dtype or shape.
    """
    check_frame(frame, shape)
    bits = _TABLES[0].take(frame[:, :, 0])
    bits &= _TABLES[1].take(frame[:, :, 1])
    bits &= _TABLES[2].take(frame[:, :, 2])
    ids = _MARKER_ID.take(bits)
    labels, n = ndimage.label(ids, structure=_EIGHT)
    if n == 0:
        return []
    flat = labels.ravel()
    where = np.flatnonzero(flat)
    lab = flat[where]
    width = frame.shape[1]
    area = np.bincount(lab, minlength=n + 1)
    keep = area >= min_area
    keep[0] = False
    if not keep.any():
        return []
    rows, cols = np.divmod(where, width)
    su = np.bincount(lab, weights=cols, minlength=n + 1)
    sv = np.bincount(lab, weights=rows, minlength=n + 1)
    k = len(MARKER_COLOURS)
    votes = np.bincount(lab * k + (ids.ravel()[where] - 1), minlength=(n + 1) * k).reshape(n + 1, k)
    colour = votes.argmax(axis=1)
    out = []
    for label in np.flatnonzero(keep).tolist():
        a = int(area[label])
        out.append(Blob(MARKER_COLOURS[colour[label]], a, float(su[label]) / a + 0.5, float(sv[label]) / a + 0.5))
    return out
