"""The host of §5.3: latest poses from datagrams, the discrete observation, the learners, actions back (UDP-3..UDP-6).

:class:`PoseReceiver` is the host's bookkeeping, a pure function of the
datagrams it is given, so tests can drive it without sockets.
:func:`host_main` is the host process: it drains its socket without ever
blocking, acts on the newest poses it has, and answers with actions.

Counting (UDP-4), with ``seq`` the pose datagram's sequence number and
``highest`` the largest accepted so far:

* *duplicate*: a ``seq`` already received;
* *late*: a new ``seq`` below ``highest`` (it was overtaken); skipped;
* *lost*: the number of ``poses`` datagrams sent minus the distinct ``seq``
  received, counted at the end of the run.  The number sent is the ``end``
  message's ``sent``, so datagrams dropped after the last one received
  count too; before an ``end`` arrives (or if every ``end`` is lost) it is
  ``highest + 1``;
* *malformed*: a datagram :func:`~xol.sim.vision.protocol.decode` rejects
  (too long, not JSON, wrong fields); skipped, with its clause in
  ``errors`` (UDP-5);
* *superseded*: an in-order datagram that a newer one overtook in the same
  drain of the socket, so it was never acted on.
"""

from __future__ import annotations

import select
import socket
import time
from collections import Counter
from dataclasses import dataclass, field

from xol.errors import ProtocolError

from .protocol import MAX_DATAGRAM, actions_message, decode, encode

__all__ = ["PoseReceiver", "HostCounts", "host_main", "drain"]


@dataclass
class HostCounts:
    """The host's packet counts (UDP-4, UDP-5); see the module docstring."""

    #: Datagrams given to the receiver, of any kind, valid or not.
    received: int = 0
    #: ``poses`` datagrams newer than every one before (each raised ``highest``).
    accepted: int = 0
    #: ``poses`` datagrams whose ``seq`` had already been received; skipped.
    duplicate: int = 0
    #: ``poses`` datagrams with a new ``seq`` below ``highest`` (overtaken); skipped.
    late: int = 0
    #: Datagrams that do not decode, or whose kind is neither ``poses`` nor ``end``; skipped.
    malformed: int = 0
    #: Accepted ``poses`` datagrams overtaken by a newer one in the same drain, so never acted on.
    superseded: int = 0
    #: The largest accepted ``seq`` (-1 until one is accepted).
    highest: int = -1
    #: Distinct ``seq`` of the ``poses`` datagrams received, late ones included.
    distinct: int = 0
    #: ``poses`` datagrams sent, from the ``end`` message (0 until one arrives)
    sent: int = 0
    #: Malformed datagrams by the clause they break (UDP-5).
    errors: Counter = field(default_factory=Counter)

    @property
    def lost(self) -> int:
        """``poses`` datagrams sent (``end``'s ``sent``, at least ``highest + 1``) never received."""
        return max(self.highest + 1, self.sent) - self.distinct

    def as_dict(self) -> dict:
        """The counts as a plain dict, ``lost`` and the error counts included (for JSON reports)."""
        names = ("received", "accepted", "duplicate", "late", "malformed", "superseded", "highest")
        return {**{n: getattr(self, n) for n in names}, "lost": self.lost, "errors": dict(self.errors)}


class PoseReceiver:
    """Classifies incoming datagrams and keeps the newest ``poses`` message (UDP-3, UDP-4, UDP-5).

    Attributes
    ----------
    counts : HostCounts
    end : dict or None
        The ``end`` message, once one has arrived.
    """

    def __init__(self) -> None:
        self.counts = HostCounts()
        self.end: dict | None = None
        self._seen: set[int] = set()

    def accept(self, data: bytes) -> dict | None:
        """Count one datagram; return its message if it is a ``poses`` newer than every one before.

        Never raises for bad input: a malformed datagram is counted and
        skipped (UDP-5).
        """
        c = self.counts
        c.received += 1
        try:
            message = decode(data)
        except ProtocolError as error:
            c.malformed += 1
            c.errors[error.clause] += 1
            return None
        if message["kind"] == "end":
            self.end = self.end or message
            c.sent = max(c.sent, message["sent"])
            return None
        if message["kind"] != "poses":
            c.malformed += 1
            c.errors["UDP-1"] += 1
            return None
        seq = message["seq"]
        if seq in self._seen:
            c.duplicate += 1
            return None
        self._seen.add(seq)
        c.distinct += 1
        if seq < c.highest:
            c.late += 1
            return None
        c.highest = seq
        c.accepted += 1
        return message

    def newest(self, datagrams) -> dict | None:
        """Accept every datagram of one drain and return the newest ``poses`` message among them (UDP-3)."""
        best = None
        for data in datagrams:
            message = self.accept(data)
            if message is not None:
                if best is not None:
                    self.counts.superseded += 1
                best = message
        return best


def drain(sock: socket.socket, limit: int = 256) -> list[bytes]:
    """Every datagram waiting on the non-blocking ``sock`` (at most ``limit``); never blocks (UDP-3).

    Datagrams longer than :data:`MAX_DATAGRAM` arrive truncated to one byte
    more, so the decoder still sees them as too long (UDP-2).
    """
    out: list[bytes] = []
    while len(out) < limit:
        try:
            data, _ = sock.recvfrom(MAX_DATAGRAM + 1)
        except (BlockingIOError, InterruptedError):
            break
        out.append(data)
    return out


def host_main(conn, spec: dict) -> None:
    """The host process: learners fed by pose datagrams, answering with action datagrams (UDP-3, UDP-6).

    Parameters
    ----------
    conn : multiprocessing.connection.Connection
        Gets ``("address", (host, port))`` of the vision's action socket
        after the host has sent ``("port", port)`` of its own pose socket;
        gets the result dict at the end (with ``observations``, the number
        of flat observations the learners were sized to: that of the
        ``soccer`` config's reading of the bins, SOC-10a).
    spec : dict
        ``method`` (``improved_parp``, ``q_learning`` or ``random``),
        ``gamma``, ``seed``, ``soccer`` (config overrides), ``deadline``
        (seconds; the host stops and reports then, whatever happened) and
        ``idle`` (seconds to wait in ``select`` when nothing is new).
    """
    from xol.sim.soccer import LEARNERS, make_config, n_observations, observation_from_poses, sizes
    from xol.sim.soccer.observation import _flatten_over

    from .latest import LatestPoses
    from .learners import make_learner, step_outcome

    config = make_config(**spec.get("soccer", {}))
    n_flat, radix = n_observations(config), sizes(config)  # the config's reading of the bins (SOC-10a)
    learners = [make_learner(spec["method"], spec.get("gamma"), [spec["seed"], i], n_flat) for i in range(2)]
    latest = LatestPoses(config)
    receiver = PoseReceiver()
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.setblocking(False)
    conn.send(("port", sock.getsockname()[1]))
    if not conn.poll(spec.get("deadline", 60.0)):
        sock.close()
        return
    _, address = conn.recv()
    start = time.monotonic()
    deadline = start + spec.get("deadline", 60.0)
    idle = spec.get("idle", 0.001)
    trial, sent, acted = 0, 0, 0
    outcomes: list[str] = []
    unresolved = 0
    while receiver.end is None and time.monotonic() < deadline:
        message = receiver.newest(drain(sock))
        if message is None:
            if receiver.end is None:
                select.select([sock], [], [], idle)
            continue
        if message["trial"] != trial:
            # the trial changed: the previous trial's outcome ends the episode
            if message["trial"] == trial + 1:
                outcomes.append(message["previous"])
                step_outcome(learners, message["previous"])
            else:
                unresolved += 1
                for learner in learners:
                    learner.reset_episode()
            trial = message["trial"]
            latest.reset()
        poses = latest.update(_measured(message["poses"]))
        tuples = observation_from_poses(poses, config)
        actions = {
            name: learner.act(_flatten_over(tup, radix)) for name, learner, tup in zip(LEARNERS, learners, tuples)
        }
        sock.sendto(encode(actions_message(sent, round(time.monotonic() - start, 6), message["seq"], actions)), address)
        sent += 1
        acted += 1
    if receiver.end is not None and receiver.end["previous"] is not None:
        outcomes.append(receiver.end["previous"])
        step_outcome(learners, receiver.end["previous"])
    sock.close()
    conn.send(
        {
            "counts": receiver.counts.as_dict(),
            "acted": acted,
            "outcomes": outcomes,
            "unresolved": unresolved,
            "held": latest.held,
            "ended": receiver.end is not None,
            "observations": n_flat,  # what the learners were sized to: the reading's (SOC-10a)
        }
    )


def _measured(poses: dict):
    from .measure import MeasuredPoses

    return MeasuredPoses(*(None if poses[b] is None else tuple(poses[b]) for b in MeasuredPoses._fields))
