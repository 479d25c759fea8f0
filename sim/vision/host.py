"""The host of §5.3: latest poses from datagrams, the discrete observation, the learners, actions back (UDP-3..UDP-11).

:class:`PoseReceiver` is the host's bookkeeping, a pure function of the
datagrams it is given (and where they came from), so tests can drive it
without sockets.  :func:`host_main` is the host process: it drains its
socket without ever blocking, acts on the newest poses it has, and answers
with actions.

Every datagram the receiver is given falls in exactly one class, so the
classes sum to ``received``.  With ``seq`` the pose datagram's sequence
number and ``highest`` the largest accepted so far:

* *foreign*: not from the configured peer, or with another session token
  (UDP-9); skipped before anything else is read;
* *malformed*: a datagram :func:`~xol.sim.vision.protocol.decode` rejects
  (too long, not JSON, wrong fields, a number too large), or of kind
  ``actions``; skipped, with its clause in ``errors`` (UDP-5);
* *jumped*: a ``seq`` more than :data:`MAX_GAP` away from ``highest`` (or,
  before any is accepted, at least :data:`MAX_GAP`); skipped, but
  :data:`RESYNC` of them in a row, each above the one before by at most
  :data:`MAX_GAP`, restart the count at the last of them (*restarts*, UDP-10);
* *duplicate*: a ``seq`` in the window already received;
* *late*: a new ``seq`` below ``highest`` (it was overtaken); skipped;
* *out_of_sequence*: a ``poses`` whose trial goes back, advances by more
  trials than frames, or repeats another outcome for its trial; an ``end``
  that says fewer datagrams were sent than were received, or more trials
  than can fit (UDP-11); skipped;
* *accepted*: a ``poses`` newer than every one before (it raised ``highest``);
* *ends*: an ``end`` in sequence (the first one stops the host).

Derived counts: *lost*, the number of ``poses`` datagrams sent minus the
distinct ``seq`` received, at the end of the run (the number sent is the
``end`` message's ``sent``, so datagrams dropped after the last one received
count too; before an ``end`` arrives it is ``highest + 1``); after a
restart, each stretch between restarts counts its own (UDP-10).
*superseded*: an accepted datagram that a newer one overtook in the same
drain of the socket, so it was never acted on.
"""

from __future__ import annotations

import select
import socket
import time
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from xol.errors import ProtocolError

from .protocol import MAX_DATAGRAM, actions_message, decode, encode

__all__ = ["PoseReceiver", "HostCounts", "host_main", "drain", "MAX_GAP", "RESYNC"]

#: Largest step of ``seq`` between accepted ``poses`` datagrams, either way (UDP-10).
MAX_GAP = 1000
#: Out-of-window datagrams in a row, each above the one before, that restart the count (UDP-10).
RESYNC = 3

#: The classes every received datagram falls in exactly one of (they sum to ``received``).
CLASSES = ("foreign", "malformed", "jumped", "duplicate", "late", "out_of_sequence", "accepted", "ends")


@dataclass
class HostCounts:
    """The host's packet counts (UDP-4, UDP-5, UDP-9..UDP-11); see the module docstring."""

    #: Datagrams given to the receiver, of any kind and from anywhere, valid or not.
    received: int = 0
    #: Datagrams from another address than the peer, or with another session token (UDP-9).
    foreign: int = 0
    #: ``poses`` datagrams newer than every one before (each raised ``highest``).
    accepted: int = 0
    #: ``poses`` datagrams whose ``seq`` had already been received; skipped.
    duplicate: int = 0
    #: ``poses`` datagrams with a new ``seq`` below ``highest`` (overtaken); skipped.
    late: int = 0
    #: ``poses`` datagrams whose ``seq`` is outside the window around ``highest`` (UDP-10); skipped.
    jumped: int = 0
    #: Restarts of the count after :data:`RESYNC` jumped datagrams in a row (UDP-10).
    restarts: int = 0
    #: ``poses`` or ``end`` datagrams that contradict the stream received so far (UDP-11); skipped.
    out_of_sequence: int = 0
    #: Datagrams that do not decode, or whose kind is neither ``poses`` nor ``end``; skipped.
    malformed: int = 0
    #: ``end`` datagrams in sequence (the first stops the host; the vision sends several).
    ends: int = 0
    #: Accepted ``poses`` datagrams overtaken by a newer one in the same drain, so never acted on.
    superseded: int = 0
    #: The largest accepted ``seq`` (-1 until one is accepted).
    highest: int = -1
    #: Distinct ``seq`` of the ``poses`` datagrams received since the last restart, late ones included.
    distinct: int = 0
    #: ``poses`` datagrams sent, from the ``end`` message (0 until one arrives)
    sent: int = 0
    #: The first ``seq`` the count since the last restart covers (0, or where the restart began).
    base: int = 0
    #: Datagrams lost in the stretches before the last restart.
    lost_before: int = 0
    #: Malformed datagrams by the clause they break (UDP-5).
    errors: Counter = field(default_factory=Counter)

    @property
    def lost(self) -> int:
        """``poses`` datagrams sent (``end``'s ``sent``, at least ``highest + 1``) never received (UDP-4)."""
        return self.lost_before + max(self.highest + 1, self.sent) - self.base - self.distinct

    def as_dict(self) -> dict:
        """The counts as a plain dict, ``lost`` and the error counts included (for JSON reports)."""
        names = ("received", *CLASSES, "restarts", "superseded", "highest")
        return {**{n: getattr(self, n) for n in names}, "lost": self.lost, "errors": dict(self.errors)}


class PoseReceiver:
    """Classifies incoming datagrams and keeps the newest ``poses`` message (UDP-3..UDP-5, UDP-9..UDP-11).

    Parameters
    ----------
    peer : tuple, optional
        The only address datagrams are taken from (UDP-9); None takes any.
    session : int, optional
        The session token every datagram must carry (UDP-9); None takes any.

    Attributes
    ----------
    counts : HostCounts
    end : dict or None
        The first ``end`` message in sequence, once one has arrived.
    trial : int
        The trial of the newest accepted ``poses``.
    """

    def __init__(self, peer: Any = None, session: int | None = None) -> None:
        self.peer = peer
        self.session = session
        self.counts = HostCounts()
        self.end: dict | None = None
        self.trial = 0
        self._previous: str | None = None  # the outcome every poses of self.trial repeats
        self._seen: set[int] = set()
        self._run: list[dict] = []  # the jumped datagrams in a row (UDP-10)

    def accept(self, data: bytes, source: Any = None) -> dict | None:
        """Count one datagram from ``source``; return its message if it is a ``poses`` newer than every one before.

        Never raises for bad input: a foreign, malformed or out-of-sequence
        datagram is counted and skipped (UDP-5, UDP-9, UDP-11).
        """
        c = self.counts
        c.received += 1
        if self.peer is not None and source != self.peer:
            c.foreign += 1
            return None
        try:
            message = decode(data)
        except ProtocolError as error:
            c.malformed += 1
            c.errors[error.clause] += 1
            return None
        if self.session is not None and message["session"] != self.session:
            c.foreign += 1
            return None
        if message["kind"] == "end":
            self._end(message)
            return None
        if message["kind"] != "poses":
            c.malformed += 1
            c.errors["UDP-1"] += 1
            return None
        return self._poses(message)

    def _poses(self, message: dict) -> dict | None:
        c = self.counts
        seq = message["seq"]
        if seq - c.highest > MAX_GAP or c.highest - seq > MAX_GAP:
            return self._jumped(message)  # before the duplicates: a restarted sender repeats old seq
        if seq in self._seen:
            c.duplicate += 1
            return None
        self._run = []  # a datagram in the window ends a run of jumped ones
        if seq < c.highest:
            self._seen.add(seq)
            c.distinct += 1
            c.late += 1
            return None
        self._seen.add(seq)
        c.distinct += 1  # received, even if it contradicts the stream: it is not lost
        if not self._in_sequence(message):
            c.out_of_sequence += 1
            return None
        return self._take(message)

    def _take(self, message: dict) -> dict:
        c = self.counts
        c.highest = message["seq"]
        c.accepted += 1
        self.trial, self._previous = message["trial"], message["previous"]
        return message

    def _in_sequence(self, message: dict) -> bool:
        """Whether a new ``poses`` above ``highest`` continues the stream's trials (UDP-11)."""
        trial, step = message["trial"], message["seq"] - self.counts.highest
        if trial < self.trial:
            return False  # a trial never comes back
        if trial == self.trial:
            return message["previous"] == self._previous  # every frame of a trial repeats one outcome
        return trial - self.trial <= step  # every trial has at least one frame

    def _jumped(self, message: dict) -> dict | None:
        """Count an out-of-window ``poses``; the :data:`RESYNC`-th in a row restarts the count (UDP-10)."""
        c = self.counts
        c.jumped += 1
        run = self._run
        if run and not (0 < message["seq"] - run[-1]["seq"] <= MAX_GAP and message["trial"] >= run[-1]["trial"]):
            run.clear()
        run.append(message)
        if len(run) < RESYNC:
            return None
        # a restart: the stretch so far is closed, and a new one begins with this run
        c.jumped -= 1  # the last of the run is accepted instead
        c.lost_before = c.lost
        c.base = 0 if run[0]["seq"] < c.highest else c.highest + 1
        c.sent, c.distinct, c.restarts = 0, len(run), c.restarts + 1
        self._seen = {m["seq"] for m in run}
        self._run = []
        return self._take(message)

    def _end(self, message: dict) -> None:
        """Take an ``end`` that agrees with the stream received so far (UDP-11)."""
        c = self.counts
        sent, trials = message["sent"], message["trials"]
        after = sent - (c.highest + 1)  # frames sent after the last one accepted
        in_sequence = (
            0 <= after <= MAX_GAP
            and self.trial <= trials <= self.trial + 1 + after  # every trial has at least one frame
            and (trials != self.trial or message["previous"] == self._previous)  # mid-trial: the known outcome
        )
        if not in_sequence:
            c.out_of_sequence += 1
            return
        c.ends += 1
        self.end = self.end or message
        c.sent = max(c.sent, sent)

    def newest(self, datagrams: Iterable[tuple[bytes, Any]]) -> dict | None:
        """Accept every ``(data, source)`` of one drain and return the newest ``poses`` message among them (UDP-3)."""
        best = None
        for data, source in datagrams:
            message = self.accept(data, source)
            if message is not None:
                if best is not None:
                    self.counts.superseded += 1
                best = message
        return best


def drain(sock: socket.socket, limit: int = 256) -> list[tuple[bytes, Any]]:
    """Every ``(datagram, source)`` waiting on the non-blocking ``sock`` (at most ``limit``); never blocks (UDP-3).

    Datagrams longer than :data:`MAX_DATAGRAM` arrive truncated to one byte
    more, so the decoder still sees them as too long (UDP-2).
    """
    out: list[tuple[bytes, Any]] = []
    while len(out) < limit:
        try:
            data, source = sock.recvfrom(MAX_DATAGRAM + 1)
        except (BlockingIOError, InterruptedError):
            break
        except OSError:  # an ICMP error from an earlier send (the peer's port closed): nothing to read
            continue
        out.append((data, source))
    return out


def host_main(conn, spec: dict) -> None:
    """The host process: learners fed by pose datagrams, answering with action datagrams (UDP-3, UDP-6, UDP-9).

    Parameters
    ----------
    conn : multiprocessing.connection.Connection
        The handshake: after the host has sent ``("port", port)`` of its own
        pose socket it gets ``("address", address, peer, session)``: where
        to send actions, the only address poses are taken from, and the
        session token (UDP-9); it gets the result dict at the end (with
        ``observations``, the number of flat observations the learners were
        sized to: that of the ``soccer`` config's reading of the bins, SOC-10a).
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
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.setblocking(False)
    conn.send(("port", sock.getsockname()[1]))
    if not conn.poll(spec.get("deadline", 60.0)):
        sock.close()
        return
    _, address, peer, session = conn.recv()
    receiver = PoseReceiver(tuple(peer), session)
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
            # the trial changed (forward only, UDP-11; back only at a restart, UDP-10)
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
        t = round(time.monotonic() - start, 6)
        sock.sendto(encode(actions_message(sent, t, message["seq"], actions, session=session)), address)
        sent += 1
        acted += 1
    end = receiver.end
    if end is not None and end["trials"] == trial + 1:  # the end closes the trial under way (UDP-11)
        outcomes.append(end["previous"])
        step_outcome(learners, end["previous"])
    elif end is not None and end["trials"] > trial + 1:  # the last trial's frames were all lost
        unresolved += 1
    sock.close()
    conn.send(
        {
            "counts": receiver.counts.as_dict(),
            "acted": acted,
            "outcomes": outcomes,
            "unresolved": unresolved,
            "held": latest.held,
            "ended": end is not None,
            "observations": n_flat,  # what the learners were sized to: the reading's (SOC-10a)
        }
    )


def _measured(poses: dict):
    from .measure import MeasuredPoses

    return MeasuredPoses(*(None if poses[b] is None else tuple(poses[b]) for b in MeasuredPoses._fields))
