"""Hostile datagrams for the vision host: the decoder, the receiver and the host process (UDP-5, UDP-9..UDP-11).

A seeded generator (:func:`hostile`) mutates genuine ``poses``, ``end`` and
``actions`` datagrams in every way a sender can: a field set to a huge
int (``10**400``), a float out of range, a string, a container, a nesting
500 deep; a field dropped or added or given twice; ``NaN`` and
``Infinity`` literals; invalid UTF-8 and lone surrogates; truncation, byte
flips, random bytes, a datagram one byte too long.  Three checks:

*decode*
    :func:`~xol.sim.vision.protocol.decode` returns a message whose fields
    have their stated types and ranges, or raises ``ProtocolError`` citing
    UDP-1 or UDP-2; anything else is a failure.
*receiver*
    A :class:`~xol.sim.vision.host.PoseReceiver` given a genuine stream
    with hostile datagrams mixed in (those that decode are sent from a
    foreign port or with a foreign token, so none of them is genuine)
    never raises, counts every datagram in exactly one class, counts every
    hostile one as malformed or foreign, and ends in exactly the state of
    a receiver given the genuine stream alone.
*host*
    One :func:`~xol.sim.vision.host.host_main` (on a thread, over real UDP
    sockets on loopback) gets hostile datagrams from its peer's port and
    from another port between genuine frames, and must answer every
    genuine frame within :data:`ANSWER_WITHIN` seconds, and report the
    hostile ones as malformed or foreign.

A failure is named by its signature ``(check, exception type, first words
of the message)``.  ``python -m tests.reliab.fuzz_datagrams [N] [SEED]``
runs ``N`` hostile datagrams through each check and prints the counts
(:func:`main`); ``tests/reliab/test_datagrams.py`` runs a small ``N``
under pytest and fails on the first failure.
"""

from __future__ import annotations

import json
import math
import multiprocessing
import select
import socket
import sys
import threading
import time
from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from xol.errors import ProtocolError
from xol.sim.vision.host import CLASSES, PoseReceiver, host_main
from xol.sim.vision.protocol import (
    BODIES,
    MAX_DATAGRAM,
    MAX_WHOLE,
    OUTCOME_NAMES,
    actions_message,
    decode,
    encode,
    end_message,
    poses_message,
)

#: The session token of the genuine stream; hostile datagrams that decode carry another, or come from elsewhere.
SESSION = 4242
#: Seconds the host has to answer a genuine frame (a generous bound for a loaded machine).
ANSWER_WITHIN = 5.0
#: Values a field is set to: every JSON type, numbers at and beyond every range's ends.
VALUES: list[Any] = [
    10**400,
    -(10**400),
    10**309,
    MAX_WHOLE,
    MAX_WHOLE + 1,
    2**64,
    -1,
    0,
    1,
    7,
    1e308,
    -1e308,
    5e-324,
    -0.0,
    0.5,
    True,
    False,
    None,
    "",
    "success",
    "x" * 60,
    "\ud800",
    [],
    [0, 0],
    [0, 0, 0],
    [10**400, 0, 0],
    [1e308, -1e308, 1e308],
    ["0", 0, 0],
    {},
    {"learner_0": 1, "learner_1": 2},
    [[[[[[[[]]]]]]]],
]
#: Bytes that are not UTF-8 (a lone continuation, an overlong form, a surrogate, a truncated sequence, 0xff).
BAD_UTF8 = [b"\x80", b"\xc0\x80", b"\xed\xa0\x80", b"\xe2\x82", b"\xff", b"\xf8\x88\x80\x80\x80"]
#: JSON text no strict reader takes: non-finite literals and numbers beyond a float.
BAD_NUMBERS = [b"NaN", b"Infinity", b"-Infinity", b"1e400", b"-1e999", b"1" + b"0" * 400]


def genuine_poses(seq: int, trial: int, rng: np.random.Generator, session: int = SESSION) -> bytes:
    """A valid ``poses`` datagram of the genuine stream, poses drawn from ``rng``, bodies sometimes missing."""
    poses = []
    for body in BODIES:
        n = 2 if body == "ball" else 3
        poses.append(None if rng.random() < 0.1 else tuple(rng.uniform(-1.5, 1.5, n)))
    previous = None if trial == 0 else OUTCOME_NAMES[trial % len(OUTCOME_NAMES)]
    return encode(poses_message(seq, round(seq * 0.12, 6), trial, previous, poses, session=session))


def _templates(rng: np.random.Generator) -> list[dict]:
    """Valid messages of each kind to mutate."""
    seq = int(rng.integers(0, 50))
    return [
        json.loads(genuine_poses(seq, int(rng.integers(0, 3)), rng)),
        end_message(0, 1.5, 1, "success", seq + 1, session=SESSION),
        actions_message(seq, 0.5, seq, {"learner_0": 1, "learner_1": 6}, session=SESSION),
    ]


def _paths(value: Any, prefix: tuple = ()) -> list[tuple]:
    """Every path to a value inside ``value`` (dict keys and list indices)."""
    out = [prefix] if prefix else []
    if isinstance(value, dict):
        for k, v in value.items():
            out += _paths(v, prefix + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            out += _paths(v, prefix + (i,))
    return out


def _set(value: Any, path: tuple, new: Any) -> None:
    for k in path[:-1]:
        value = value[k]
    value[path[-1]] = new


def _dump(message: Any) -> bytes:
    return json.dumps(message, separators=(",", ":")).encode("utf-8")


def _mutate(rng: np.random.Generator) -> tuple[str, bytes]:
    """One hostile datagram and the name of the mutation that made it."""
    message = _templates(rng)[int(rng.integers(0, 3))]
    data = _dump(message)
    op = str(rng.choice(OPERATIONS))
    if op == "set":
        path = _paths(message)[int(rng.integers(0, len(_paths(message))))]
        _set(message, path, VALUES[int(rng.integers(0, len(VALUES)))])
        return op, _dump(message)
    if op == "drop":
        del message[str(rng.choice(sorted(message)))]
        return op, _dump(message)
    if op == "add":
        message[str(rng.choice(["x", "seq2", "", "kind "]))] = VALUES[int(rng.integers(0, len(VALUES)))]
        return op, _dump(message)
    if op == "twice":
        key = str(rng.choice(sorted(message)))
        return op, data[:-1] + b"," + json.dumps(key).encode() + b":" + _dump(message[key]) + b"}"
    if op == "number":
        key = str(rng.choice(["seq", "t", "session"]))
        head, _, tail = data.partition(json.dumps(key).encode() + b":")
        rest = tail.split(b",", 1)
        bad = BAD_NUMBERS[int(rng.integers(0, len(BAD_NUMBERS)))]
        return op, head + json.dumps(key).encode() + b":" + bad + (b"," + rest[1] if len(rest) > 1 else b"}")
    if op == "utf8":
        i = data.index(b'"', 1) + 1  # inside the first key
        return op, data[:i] + BAD_UTF8[int(rng.integers(0, len(BAD_UTF8)))] + data[i:]
    if op == "truncate":
        return op, data[: int(rng.integers(0, len(data)))]
    if op == "flip":
        b = bytearray(data)
        for _ in range(int(rng.integers(1, 4))):
            b[int(rng.integers(0, len(b)))] = int(rng.integers(0, 256))
        return op, bytes(b)
    if op == "random":
        return op, rng.integers(0, 256, int(rng.integers(0, 64)), dtype=np.uint8).tobytes()
    if op == "oversize":
        pad = MAX_DATAGRAM + 1 - len(data) + int(rng.integers(0, 3))
        return op, data[:-1] + b"," + b'"p":"' + b"x" * max(0, pad - 7) + b'"}'
    if op == "deep":
        depth = int(rng.integers(100, 505))
        return op, data[:-1] + b',"x":' + b"[" * depth + b"]" * depth + b"}"
    raise AssertionError(op)


#: The mutations of :func:`_mutate`, drawn uniformly.
OPERATIONS = ["set", "drop", "add", "twice", "number", "utf8", "truncate", "flip", "random", "oversize", "deep"]


def hostile(rng: np.random.Generator, n: int) -> list[tuple[str, bytes]]:
    """``n`` hostile datagrams, each with the name of its mutation, drawn from ``rng``."""
    return [_mutate(rng) for _ in range(n)]


# --- the checks ---------------------------------------------------------------


@dataclass
class Tally:
    """What a fuzz run did: datagrams by mutation and outcome, and distinct failures with an example each."""

    datagrams: Counter = field(default_factory=Counter)
    outcomes: Counter = field(default_factory=Counter)
    frames: int = 0
    answered: int = 0
    failures: dict = field(default_factory=dict)

    def fail(self, check: str, error: BaseException | str, example: Any) -> None:
        what = error if isinstance(error, str) else f"{type(error).__name__}: {' '.join(str(error).split()[:6])}"
        self.failures.setdefault((check, what), example)


def _valid(message: Any) -> str | None:
    """Why a decoded ``message`` breaks the wire format's types and ranges (UDP-1), or None."""

    def whole(v: Any) -> bool:
        return type(v) is int and 0 <= v <= MAX_WHOLE

    def finite(v: Any) -> bool:
        return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(float(v))

    if not isinstance(message, dict) or message.get("kind") not in ("poses", "end", "actions"):
        return "not a message"
    if not (whole(message["seq"]) and whole(message["session"]) and finite(message["t"])):
        return "seq, session or t out of range"
    if message["kind"] == "poses":
        for body, p in message["poses"].items():
            if p is not None and not all(finite(v) for v in p):
                return f"the pose of {body} is not finite"
    return None


def check_decode(tally: Tally, data: bytes) -> bool:
    """Decode ``data``: True if it decodes (to a valid message), False if refused; a failure otherwise."""
    try:
        message = decode(data)
    except ProtocolError as error:
        tally.outcomes[f"refused {error.clause}"] += 1
        if error.clause not in ("UDP-1", "UDP-2"):
            tally.fail("decode", f"refused citing {error.clause}", data)
        try:
            str(error), repr(error)
        except Exception as exc:  # noqa: BLE001 - the message itself must be buildable
            tally.fail("decode", exc, data)
        return False
    except Exception as exc:  # noqa: BLE001 - anything but ProtocolError is the failure looked for
        tally.fail("decode", exc, data)
        return False
    why = _valid(message)
    if why is not None:
        tally.fail("decode", f"accepted, but {why}", data)
    tally.outcomes["decoded (sent as foreign)"] += 1
    return True


def run_receiver(tally: Tally, rng: np.random.Generator, n: int) -> None:
    """The receiver check: a genuine stream of about ``n / 4`` frames with ``n`` hostile datagrams mixed in."""
    peer, other = ("127.0.0.1", 40000), ("127.0.0.1", 40001)
    mixed, alone = PoseReceiver(peer, SESSION), PoseReceiver(peer, SESSION)
    seq, trial, hostile_count = 0, 0, 0
    for op, data in hostile(rng, n):
        tally.datagrams[op] += 1
        decodes = check_decode(tally, data)
        # a datagram that decodes is sent from another port or carries another token: it is never genuine
        source = other if decodes and rng.random() < 0.5 else peer
        if decodes and source == peer:
            message = json.loads(data)
            message["session"] = SESSION + 1
            data = _dump(message)
        hostile_count += 1
        try:
            if mixed.accept(data, source) is not None:
                tally.fail("receiver", "a hostile datagram was accepted", data)
        except Exception as exc:  # noqa: BLE001
            tally.fail("receiver", exc, data)
        if rng.random() < 0.25:  # a genuine frame, sometimes a trial change, sometimes a lost or swapped one
            seq += int(rng.integers(1, 3))
            trial += int(rng.random() < 0.05)
            frame = genuine_poses(seq, trial, rng)
            for rx in (mixed, alone):
                rx.accept(frame, peer)
    a, b = mixed.counts.as_dict(), alone.counts.as_dict()
    if sum(a[k] for k in CLASSES) != a["received"]:
        tally.fail("receiver", "the classes do not sum to received", a)
    if a["malformed"] + a["foreign"] != hostile_count:
        tally.fail("receiver", "a hostile datagram was not counted malformed or foreign", (a, hostile_count))
    for k in ("accepted", "highest", "late", "duplicate", "jumped", "out_of_sequence", "lost"):
        if a[k] != b[k]:
            tally.fail("receiver", f"hostile datagrams changed {k}", (a, b))


def _socket() -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    return sock


class HostUnderTest:
    """:func:`host_main` on a thread, its peer socket (the genuine vision) and a foreign socket.

    ``with HostUnderTest() as h:`` starts the host and shakes hands; on
    exit it sends ``end`` and collects the host's report in ``h.report``.
    """

    def __init__(self, deadline: float = 600.0) -> None:
        self.deadline = deadline
        self.report: dict | None = None

    def __enter__(self) -> HostUnderTest:
        self.vision, self.foreign = _socket(), _socket()
        self.conn, child = multiprocessing.Pipe()
        spec = {"method": "random", "seed": 0, "soccer": {"decision_period": 40}, "deadline": self.deadline}
        self.thread = threading.Thread(target=host_main, args=(child, spec), daemon=True, name="fuzz-host")
        self.thread.start()
        if not self.conn.poll(60):
            raise TimeoutError("the host did not report its port")
        self.host = ("127.0.0.1", self.conn.recv()[1])
        me = self.vision.getsockname()
        self.conn.send(("address", me, me, SESSION))
        self.vision.setblocking(False)
        return self

    def frame(self, data: bytes, seq: int) -> bool:
        """Send a genuine frame ``seq`` from the peer; whether its answer came within :data:`ANSWER_WITHIN` s."""
        self.vision.sendto(data, self.host)
        until = time.monotonic() + ANSWER_WITHIN
        while (left := until - time.monotonic()) > 0:
            select.select([self.vision], [], [], left)
            try:
                answer = decode(self.vision.recvfrom(MAX_DATAGRAM + 1)[0])
            except (BlockingIOError, ProtocolError):
                continue
            if answer["kind"] == "actions" and answer["ack"] == seq and answer["session"] == SESSION:
                return True
        return False

    def send(self, data: bytes, foreign: bool) -> None:
        (self.foreign if foreign else self.vision).sendto(data, self.host)

    def __exit__(self, *exc: Any) -> None:
        try:
            self.vision.sendto(encode(end_message(0, 0.0, 0, None, self.sent, session=SESSION)), self.host)
            self.report = self.conn.recv() if self.conn.poll(30) else None
        except (EOFError, OSError):  # the host died: its end of the pipe is gone
            self.report = None
        finally:
            self.vision.close()
            self.foreign.close()

    #: The genuine frames sent (the end's ``sent``); set by :func:`run_host`.
    sent = 0


def run_host(tally: Tally, rng: np.random.Generator, n: int, per_frame: int = 8) -> None:
    """The host check: ``n`` hostile datagrams, ``per_frame`` between two genuine frames, every frame answered."""
    datagrams = hostile(rng, n)
    sent_hostile = 0
    with HostUnderTest() as h:
        seq = 0
        for start in range(0, n, per_frame):
            for op, data in datagrams[start : start + per_frame]:
                tally.datagrams[op] += 1
                try:
                    decodes = True
                    decode(data)
                except ProtocolError:
                    decodes = False
                except Exception:  # noqa: BLE001 - the decode check names it; the host must survive it
                    decodes = False
                if decodes:  # valid datagrams only ever come from the foreign port
                    h.send(data, foreign=True)
                else:
                    h.send(data, foreign=bool(rng.random() < 0.5))
                sent_hostile += 1
            tally.frames += 1
            if h.frame(genuine_poses(seq, 0, rng), seq):
                tally.answered += 1
            else:
                tally.fail("host", "a genuine frame was not answered", seq)
                if not h.thread.is_alive():
                    tally.fail("host", "the host thread died", seq)
                    break
            seq += 1
        h.sent = seq
    report = h.report
    if report is None:
        tally.fail("host", "the host did not report", None)
        return
    counts = report["counts"]
    if not report["ended"]:
        tally.fail("host", "the host did not take the end", counts)
    if counts["malformed"] + counts["foreign"] != sent_hostile:
        tally.fail("host", "hostile datagrams not all counted malformed or foreign", (counts, sent_hostile))
    if counts["accepted"] != tally.frames or counts["lost"] != 0:
        tally.fail("host", "the genuine frames were not all accepted", counts)


def run(n: int, seed: int = 0) -> Tally:
    """All three checks with ``n`` hostile datagrams each (the decode check runs inside the receiver's)."""
    tally = Tally()
    run_receiver(tally, np.random.default_rng([seed, 1]), n)
    run_host(tally, np.random.default_rng([seed, 2]), n)
    return tally


def main(argv: list[str] | None = None) -> int:
    """``python -m tests.reliab.fuzz_datagrams [N] [SEED]``: the counts of a run, exit status 1 on a failure."""
    argv = sys.argv[1:] if argv is None else argv
    n = int(argv[0]) if argv else 2000
    seed = int(argv[1]) if len(argv) > 1 else 0
    t0 = time.perf_counter()
    tally = run(n, seed)
    print(f"hostile datagrams: {sum(tally.datagrams.values())} ({n} per check, seed {seed})")
    print("  by mutation: " + ", ".join(f"{k} {v}" for k, v in sorted(tally.datagrams.items())))
    print("  decoder: " + ", ".join(f"{k} {v}" for k, v in sorted(tally.outcomes.items())))
    print(f"genuine frames sent to the host: {tally.frames}, answered: {tally.answered}")
    print(f"distinct failure signatures: {len(tally.failures)}")
    for (check, what), example in tally.failures.items():
        print(f"  {check}: {what}; e.g. {example!r:.200}")
    print(f"seconds: {time.perf_counter() - t0:.1f}")
    return 1 if tally.failures else 0


if __name__ == "__main__":
    sys.exit(main())
