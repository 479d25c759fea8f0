"""The datagrams between the vision process and the host, over UDP (UDP-1..UDP-5, UDP-9; paper §5.3).

Every datagram is one JSON object in UTF-8, at most :data:`MAX_DATAGRAM`
bytes, with a ``kind``, a sequence number ``seq`` (a whole number counted by
its sender from 0, one per datagram of that kind), a timestamp ``t``
(seconds, a finite number) and the run's ``session`` token (a whole number
both processes get in the handshake, UDP-9).  Every whole number is in
0 … :data:`MAX_WHOLE`, the largest every JSON reader holds exactly.  The
three kinds:

``poses`` (vision -> host), one per camera frame::

    {"kind": "poses", "seq": 17, "t": 0.051, "session": 81985529, "trial": 0, "previous": null,
     "poses": {"learner_0": [x, y, theta], "learner_1": null,
               "opponent": [x, y, theta], "ball": [x, y]}}

``t`` is the simulated time of the frame within its trial, ``trial`` the
trial's index from 0 and ``previous`` the outcome of trial ``trial - 1``
(``null`` in trial 0, and only there), repeated in every frame so that a
lost datagram never loses an outcome.  A missing body is ``null`` (VIS-9).
Field coordinates, metres and radians (spec/soccer.md).

``actions`` (host -> vision)::

    {"kind": "actions", "seq": 5, "t": 0.42, "session": 81985529, "ack": 17,
     "actions": {"learner_0": 1, "learner_1": 6}}

``t`` is the host's clock (seconds since it started) and ``ack`` the
``seq`` of the poses the actions answer.

``end`` (vision -> host), after the last trial::

    {"kind": "end", "seq": 0, "t": 12.0, "session": 81985529, "trials": 3, "previous": "success", "sent": 4000}

``trials`` is the number of trials completed, ``previous`` the outcome of
the last of them (``null`` when there is none, and only then) and ``sent``
the number of ``poses`` datagrams the vision sent (the next ``seq`` it would
use), so that the host can count as lost the ones dropped at the very end of
the stream, after the last one it received (UDP-4).

:func:`decode` raises :class:`~xol.errors.ProtocolError` and nothing else,
whatever the bytes (UDP-5): a number too large for a float, a nesting too
deep to read, invalid UTF-8.
"""

from __future__ import annotations

import json
import math
import numbers
from typing import Any

from xol.errors import ProtocolError, check_whole

__all__ = [
    "MAX_DATAGRAM",
    "MAX_WHOLE",
    "KINDS",
    "BODIES",
    "OUTCOME_NAMES",
    "encode",
    "decode",
    "poses_message",
    "actions_message",
    "end_message",
]

#: Largest datagram, in bytes, either side sends or accepts (UDP-2).
MAX_DATAGRAM = 1024
#: Largest whole number a field may hold: 2**53 - 1, the largest integer a JSON reader holds exactly (UDP-1).
MAX_WHOLE = 2**53 - 1
#: The message kinds, the value of every datagram's ``kind`` field (UDP-1).
KINDS = ("poses", "actions", "end")
#: The bodies a ``poses`` message gives, the keys of its ``poses`` field, in the order of the measured poses.
BODIES = ("learner_0", "learner_1", "opponent", "ball")
#: The outcomes a ``previous`` field may name (spec/soccer.md, SOC-12).
OUTCOME_NAMES = ("success", "intercept", "timeout", "short_pass")
_LEARNERS = ("learner_0", "learner_1")
_FIELDS = {
    "poses": {"kind", "seq", "t", "session", "trial", "previous", "poses"},
    "actions": {"kind", "seq", "t", "session", "ack", "actions"},
    "end": {"kind", "seq", "t", "session", "trials", "previous", "sent"},
}


def encode(message: dict) -> bytes:
    """The datagram of ``message``, checked as :func:`decode` checks it (UDP-1, UDP-2).

    Raises
    ------
    ProtocolError
        As :func:`decode`: ``UDP-1`` for a malformed message, ``UDP-2`` if
        the encoding is longer than :data:`MAX_DATAGRAM`.
    """
    try:
        data = json.dumps(message, separators=(",", ":"), allow_nan=False).encode("utf-8")
    except (TypeError, ValueError):
        raise ProtocolError("UDP-1", "a message must be JSON without NaN or infinity", message) from None
    return _check(data, return_bytes=True)


def decode(data: bytes) -> dict:
    """The message of a datagram, validated (UDP-1, UDP-2).

    Raises
    ------
    ProtocolError
        ``UDP-2`` if ``data`` is longer than :data:`MAX_DATAGRAM`; ``UDP-1``
        if it is not UTF-8 JSON (NaN and infinity literals and a key given
        twice refused), not an object of a known kind, lacks or adds a
        field, or has a field of the wrong type or range.

    Examples
    --------
    >>> decode(b'{"kind":"end","seq":0,"t":1.5,"session":7,"trials":2,"previous":"success","sent":9}')["trials"]
    2
    >>> decode(b'{"kind":"end"')
    Traceback (most recent call last):
    ...
    xol.errors.ProtocolError: [UDP-1] a datagram must be one UTF-8 JSON object; got b'{"kind":"end"'
    """
    return _check(data, return_bytes=False)


def _check(data: bytes, return_bytes: bool):
    if not isinstance(data, (bytes, bytearray)):
        raise ProtocolError("UDP-1", "a datagram is bytes", type(data).__name__)
    if len(data) > MAX_DATAGRAM:
        raise ProtocolError("UDP-2", f"a datagram must be at most {MAX_DATAGRAM} bytes", len(data))
    try:
        message = json.loads(bytes(data).decode("utf-8"), parse_constant=_no_constant, object_pairs_hook=_no_twice)
    except (UnicodeDecodeError, ValueError, RecursionError):
        raise ProtocolError("UDP-1", "a datagram must be one UTF-8 JSON object", bytes(data[:80])) from None
    if not isinstance(message, dict) or message.get("kind") not in KINDS:
        raise ProtocolError("UDP-1", f"a message is an object whose kind is one of {KINDS}", _short(message))
    kind = message["kind"]
    if set(message) != _FIELDS[kind]:
        raise ProtocolError(
            "UDP-1", f"a {kind} message has exactly the fields {sorted(_FIELDS[kind])}", sorted(message)
        )
    _whole(message["seq"], "seq")
    _whole(message["session"], "session")
    if not _real(message["t"]):
        raise ProtocolError("UDP-1", "t must be a finite number", _short(message["t"]))
    if kind == "poses":
        _whole(message["trial"], "trial")
        _outcome(message["previous"], first=message["trial"] == 0)
        _poses(message["poses"])
    elif kind == "actions":
        _whole(message["ack"], "ack")
        acts = message["actions"]
        if (
            not isinstance(acts, dict)
            or set(acts) != set(_LEARNERS)
            or not all(type(a) is int and 0 <= a < 7 for a in acts.values())
        ):
            raise ProtocolError("UDP-1", "actions maps learner_0 and learner_1 to an action in range(7)", acts)
    else:
        _whole(message["trials"], "trials")
        _whole(message["sent"], "sent")
        _outcome(message["previous"], first=message["trials"] == 0)
    return data if return_bytes else message


def _no_constant(name: str):
    raise ValueError(name)


def _no_twice(pairs: list) -> dict:
    # a field given twice would let the last one silently win
    out = dict(pairs)
    if len(out) != len(pairs):
        raise ValueError("a key given twice")
    return out


def _short(value: Any) -> Any:
    return value if len(repr(value)) <= 120 else repr(value)[:117] + "..."


def _real(v: Any) -> bool:
    if not isinstance(v, numbers.Real) or isinstance(v, bool):
        return False
    try:
        return math.isfinite(v)
    except OverflowError:  # an int beyond a float's range, such as 10**400: no coordinate or time
        return False


def _whole(v: Any, name: str) -> None:
    # a decoded JSON number: an int (bool refused), never a float, even 2.0
    check_whole(
        v if type(v) is not int or v <= MAX_WHOLE else _short(v), "UDP-1", name, high=MAX_WHOLE, error=ProtocolError
    )


def _outcome(v: Any, first: bool) -> None:
    # previous is null exactly in the first trial (poses) or when no trial was completed (end)
    if first and v is not None:
        raise ProtocolError("UDP-1", "previous must be null when there is no previous trial", _short(v))
    if not first and v not in OUTCOME_NAMES:
        raise ProtocolError("UDP-1", f"previous must be one of {OUTCOME_NAMES} after a trial", _short(v))


def _poses(poses: Any) -> None:
    if not isinstance(poses, dict) or set(poses) != set(BODIES):
        raise ProtocolError("UDP-1", f"poses maps exactly {BODIES} to a pose or null", _short(poses))
    for body, p in poses.items():
        if p is None:
            continue
        n = 2 if body == "ball" else 3
        if not isinstance(p, list) or len(p) != n or not all(_real(v) for v in p):
            raise ProtocolError("UDP-1", f"the pose of {body} is null or {n} finite numbers", _short(p))


def poses_message(seq: int, t: float, trial: int, previous: str | None, measured, *, session: int = 0) -> dict:
    """A ``poses`` message of a :class:`~xol.sim.vision.measure.MeasuredPoses` (UDP-1)."""
    poses = {body: None if p is None else [round(float(v), 6) for v in p] for body, p in zip(BODIES, measured)}
    return {
        "kind": "poses",
        "seq": seq,
        "t": t,
        "session": session,
        "trial": trial,
        "previous": previous,
        "poses": poses,
    }


def actions_message(seq: int, t: float, ack: int, actions: dict, *, session: int = 0) -> dict:
    """An ``actions`` message (UDP-1)."""
    return {
        "kind": "actions",
        "seq": seq,
        "t": t,
        "session": session,
        "ack": ack,
        "actions": {name: int(actions[name]) for name in _LEARNERS},
    }


def end_message(seq: int, t: float, trials: int, previous: str | None, sent: int, *, session: int = 0) -> dict:
    """An ``end`` message (UDP-1); ``sent`` is the number of ``poses`` datagrams sent (UDP-4)."""
    return {"kind": "end", "seq": seq, "t": t, "session": session, "trials": trials, "previous": previous, "sent": sent}
