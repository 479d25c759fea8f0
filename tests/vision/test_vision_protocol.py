"""The datagram format and the host's bookkeeping, without sockets (UDP-1..UDP-5, UDP-9..UDP-11)."""

import json

import pytest

from xol.errors import ProtocolError
from xol.sim.vision.host import CLASSES, MAX_GAP, RESYNC, PoseReceiver
from xol.sim.vision.measure import MeasuredPoses
from xol.sim.vision.protocol import (
    MAX_DATAGRAM,
    MAX_WHOLE,
    actions_message,
    decode,
    encode,
    end_message,
    poses_message,
)

MEASURED = MeasuredPoses((-0.6, -0.3, 0.0), None, (0.0, 0.6, -1.5708), (-0.4855, -0.3))


def poses(seq, trial=0, previous=None, session=0):
    return encode(poses_message(seq, 0.003 * seq, trial, previous, MEASURED, session=session))


def end(sent, trials=1, previous="timeout", seq=0, session=0):
    return encode(end_message(seq, 1.0, trials, previous, sent, session=session))


def drained(*datagrams, source=None):
    """One drain's ``(data, source)`` pairs."""
    return [(d, source) for d in datagrams]


def fed(n):
    """A receiver given ``poses`` 0 … n - 1 of trial 0, in order."""
    rx = PoseReceiver()
    for s in range(n):
        rx.accept(poses(s))
    return rx


def assert_classes_sum(rx):
    """Every datagram received falls in exactly one class (the host module's docstring)."""
    c = rx.counts.as_dict()
    assert sum(c[k] for k in CLASSES) == c["received"], c


@pytest.mark.spec("UDP-1")
def test_round_trip():
    message = decode(poses(17))
    assert message["seq"] == 17 and message["t"] == pytest.approx(0.051)
    assert message["poses"]["learner_1"] is None and message["poses"]["ball"] == [-0.4855, -0.3]
    assert decode(encode(actions_message(3, 1.5, 17, {"learner_0": 1, "learner_1": 6})))["actions"] == {
        "learner_0": 1,
        "learner_1": 6,
    }
    assert decode(encode(end_message(0, 2.0, 5, "success", 7)))["trials"] == 5


@pytest.mark.spec("UDP-1", "UDP-5")
@pytest.mark.parametrize(
    "data",
    [
        b"\xff\xfe",
        b"not json",
        b"[1, 2]",
        b'{"kind": "hello", "seq": 0, "t": 0}',
        b'{"kind": "end", "seq": 0, "t": 0, "session": 0, "trials": 1}',
        b'{"kind": "end", "seq": 0, "t": 0, "session": 0, "trials": 1, "previous": "success", "sent": 0, "x": 1}',
        b'{"kind": "end", "seq": 0, "t": 0, "trials": 1, "previous": "success", "sent": 0}',
        b'{"kind": "end", "seq": -1, "t": 0, "session": 0, "trials": 1, "previous": "success", "sent": 0}',
        b'{"kind": "end", "seq": 1.0, "t": 0, "session": 0, "trials": 1, "previous": "success", "sent": 0}',
        b'{"kind": "end", "seq": 0, "t": NaN, "session": 0, "trials": 1, "previous": "success", "sent": 0}',
        b'{"kind": "end", "seq": 0, "t": "now", "session": 0, "trials": 1, "previous": "success", "sent": 0}',
        b'{"kind": "end", "seq": 0, "t": 0, "session": 0, "trials": 1, "previous": "draw", "sent": 0}',
        b'{"kind": "end", "seq": 0, "t": 0, "session": 0, "trials": 1, "previous": null, "sent": 0}',
        b'{"kind": "end", "seq": 0, "t": 0, "session": 0, "trials": 0, "previous": "success", "sent": 0}',
        b'{"kind": "end", "seq": 0, "t": 0, "session": 0.5, "trials": 0, "previous": null, "sent": 0}',
        b'{"kind": "actions", "seq": 0, "t": 0, "session": 0, "ack": 0, "actions": {"learner_0": 7, "learner_1": 0}}',
        b'{"kind": "actions", "seq": 0, "t": 0, "session": 0, "ack": 0, "actions": {"learner_0": 1}}',
        b'{"kind": "poses", "seq": 0, "t": 0, "session": 0, "trial": 0, "previous": null, "poses": {"ball": [0, 0]}}',
        # hostile: a coordinate beyond a float, nesting 500 deep, a NaN-like literal, a surrogate, a key twice
        b'{"kind":"poses","seq":0,"t":0,"session":0,"trial":0,"previous":null,"poses":{"learner_0":[1'
        + b"0" * 400
        + b',0,0],"learner_1":null,"opponent":null,"ball":null}}',
        b"[" * 500 + b"]" * 500,
        b'{"kind":"end","seq":0,"t":0,"session":0,"trials":0,"previous":null,"sent":0,"x":' + b"[" * 450 + b"]" * 450,
        b'{"kind":"end","seq":0,"t":Infinity,"session":0,"trials":0,"previous":null,"sent":0}',
        b'{"kind":"end","seq":0,"t":0,"session":0,"trials":0,"previous":null,"sent":0,"\xed\xa0\x80":1}',
        b'{"kind":"end","seq":0,"t":0,"session":0,"trials":0,"previous":null,"sent":0,"seq":1}',
    ],
)
def test_malformed_datagrams_are_rejected(data):
    with pytest.raises(ProtocolError) as info:
        decode(data)
    assert info.value.clause == "UDP-1"
    rx = PoseReceiver()  # UDP-5: counted and skipped
    assert rx.accept(data) is None and rx.counts.malformed == 1 and rx.counts.errors == {"UDP-1": 1}


@pytest.mark.spec("UDP-1")
def test_a_bad_pose_is_rejected():
    message = json.loads(poses(0))
    for bad in ([0.0, 0.0], [0.0, 0.0, "x"], "here", [0.0, 0.0, float("inf")]):
        message["poses"]["learner_0"] = bad
        with pytest.raises(ProtocolError, match="UDP-1"):
            encode(message)


@pytest.mark.spec("UDP-2")
def test_oversized_datagrams_are_rejected():
    data = b'{"kind":"end","seq":0,"t":0,"trials":1,"previous":null' + b" " * MAX_DATAGRAM + b"}"
    with pytest.raises(ProtocolError) as info:
        decode(data)
    assert info.value.clause == "UDP-2" and info.value.value == len(data)
    message = {**end_message(0, 0.0, 1, None, 0), "pad": "x" * 2000}
    with pytest.raises(ProtocolError, match="UDP-2"):
        encode(message)


@pytest.mark.spec("UDP-2")
def test_a_full_poses_datagram_is_far_below_the_limit():
    full = MeasuredPoses(
        (-1.234567, -0.987654, -3.141592), (1.234567, 0.987654, 3.141592), (-1.234567, 0.987654, 2.5), (-1.4, -0.9)
    )
    assert len(encode(poses_message(10**9, 12345.678901, 10**6, "short_pass", full))) < MAX_DATAGRAM // 2


@pytest.mark.spec("UDP-4")
def test_counts_of_duplicate_late_and_lost():
    rx = PoseReceiver()
    order = [0, 1, 1, 3, 2, 5, 6, 6, 4, 9]  # 1 and 6 twice; 2 and 4 overtaken; 7 and 8 never sent
    accepted = [m["seq"] for s in order if (m := rx.accept(poses(s)))]
    assert accepted == [0, 1, 3, 5, 6, 9]
    c = rx.counts
    assert (c.received, c.duplicate, c.late, c.lost, c.highest) == (10, 2, 2, 2, 9)


@pytest.mark.spec("UDP-3", "UDP-4")
def test_the_newest_of_a_drain_is_used_and_the_rest_superseded():
    rx = PoseReceiver()
    newest = rx.newest(drained(poses(0), poses(2), poses(1), poses(3)))
    assert newest["seq"] == 3
    assert (rx.counts.superseded, rx.counts.late, rx.counts.accepted) == (2, 1, 3)
    assert rx.newest([]) is None


@pytest.mark.spec("UDP-5")
def test_malformed_datagrams_are_counted_and_skipped():
    rx = PoseReceiver()
    junk = [
        b"\x00",
        b"{" + b" " * 2000 + b"}",
        b'{"kind":"poses"}',
        encode(actions_message(0, 0.0, 0, {"learner_0": 0, "learner_1": 0})),
    ]
    assert rx.newest(drained(poses(0), *junk, poses(1)))["seq"] == 1
    assert rx.counts.malformed == 4 and rx.counts.errors == {"UDP-1": 3, "UDP-2": 1}
    assert rx.counts.lost == 0


@pytest.mark.spec("UDP-1", "UDP-11")
def test_end_is_kept():
    rx = PoseReceiver()
    rx.accept(end(4, trials=3, seq=0))  # three trials in four frames, none received: in sequence
    rx.accept(end(4, trials=3, seq=1))
    assert rx.end["seq"] == 0 and rx.end["previous"] == "timeout" and rx.counts.ends == 2


@pytest.mark.spec("UDP-4")
def test_a_datagram_dropped_at_the_very_end_is_counted_lost():
    rx = PoseReceiver()
    for s in (0, 1, 2, 3):  # 4 and 5, the last two sent, are dropped
        rx.accept(poses(s))
    assert rx.counts.lost == 0  # nothing can tell yet
    rx.accept(encode(end_message(0, 1.0, 1, "timeout", 6)))
    assert rx.counts.lost == 2 and rx.counts.as_dict()["lost"] == 2
    # a second end changes nothing; an end that says fewer than seen cannot hide a loss
    rx.accept(encode(end_message(1, 1.0, 1, "timeout", 6)))
    assert rx.counts.lost == 2
    rx = PoseReceiver()
    for s in (0, 2):
        rx.accept(poses(s))
    rx.accept(encode(end_message(0, 1.0, 1, "timeout", 0)))
    assert rx.counts.lost == 1


@pytest.mark.spec("UDP-1", "UDP-5")
@pytest.mark.parametrize(
    "field, value",
    [
        ("t", 10**400),  # math.isfinite raised OverflowError here once
        ("t", -(10**309)),  # beyond a float's range (10**300 is not: it is a finite float)
        ("seq", MAX_WHOLE + 1),
        ("seq", 10**400),
        ("session", 10**100),
        ("trial", 2**64),
        ("t", 1e400),  # JSON's 1e400 reads as inf
    ],
)
def test_numbers_out_of_range_are_protocol_errors(field, value):
    message = json.loads(poses(0))
    message[field] = value
    data = json.dumps(message).encode()
    assert len(data) <= MAX_DATAGRAM
    with pytest.raises(ProtocolError) as info:
        decode(data)
    assert info.value.clause == "UDP-1"
    assert len(str(info.value)) < 400  # the value is quoted cut short, not 400 digits


@pytest.mark.spec("UDP-1")
def test_previous_is_null_exactly_in_the_first_trial():
    assert decode(poses(3, trial=1, previous="success"))["previous"] == "success"
    for trial, previous in ((0, "success"), (1, None)):
        message = json.loads(poses(3))
        message["trial"], message["previous"] = trial, previous
        with pytest.raises(ProtocolError, match="UDP-1"):
            encode(message)


@pytest.mark.spec("UDP-9")
def test_only_the_peer_and_the_session_are_heard():
    peer, other = ("127.0.0.1", 5000), ("127.0.0.1", 5001)
    rx = PoseReceiver(peer, session=42)
    assert rx.accept(poses(0, session=42), peer)["seq"] == 0
    assert rx.accept(poses(1, session=42), other) is None  # right token, wrong port
    assert rx.accept(poses(2, session=41), peer) is None  # right port, wrong token
    assert rx.accept(end(3, session=41), peer) is None  # a forged end changes nothing
    assert rx.accept(b"\xff", other) is None  # foreign first: not even decoded
    assert rx.end is None and (rx.counts.foreign, rx.counts.malformed, rx.counts.highest) == (4, 0, 0)
    assert rx.accept(poses(1, session=42), peer)["seq"] == 1  # the genuine stream goes on
    assert_classes_sum(rx)


@pytest.mark.spec("UDP-10")
def test_a_forged_jump_does_not_make_every_frame_late():
    rx = fed(5)
    assert rx.accept(poses(10**12)) is None  # one datagram out of the window
    accepted = [m["seq"] for s in range(5, 10) if (m := rx.accept(poses(s)))]
    assert accepted == [5, 6, 7, 8, 9] and rx.counts.late == 0
    assert (rx.counts.jumped, rx.counts.restarts, rx.counts.highest, rx.counts.lost) == (1, 0, 9, 0)
    assert rx.accept(poses(9 + MAX_GAP))["seq"] == 9 + MAX_GAP  # the window's edge is in it
    assert rx.accept(poses(10 + 2 * MAX_GAP + 1)) is None
    assert_classes_sum(rx)


@pytest.mark.spec("UDP-10", "UDP-4")
def test_a_restarted_sender_is_followed_after_a_run_of_resync_datagrams():
    rx = PoseReceiver()
    for s in range(2000, 2010):  # the first accepted seq must lie in the window from -1
        rx.accept(poses(s))
    # the first RESYNC - 1 are skipped, the RESYNC-th restarts the count, the rest are in its window
    assert (rx.counts.jumped, rx.counts.restarts, rx.counts.accepted, rx.counts.highest) == (RESYNC - 1, 1, 8, 2009)
    assert rx.counts.lost == 2000  # a sender counts from 0: 0 ... 1999 were sent and never received
    rx = fed(3000)
    # the sender restarts from 0; 0 and 4 are lost; RESYNC in a row (1, 2, 3) restart the count
    got = [m["seq"] for s in (1, 2, 3, 5, 6) if (m := rx.accept(poses(s)))]
    assert got == [3, 5, 6]
    c = rx.counts
    assert (c.jumped, c.restarts, c.highest, c.late) == (RESYNC - 1, 1, 6, 0)
    assert c.lost == 2  # 0 and 4 of the new stretch; the old one lost nothing
    rx.accept(end(9, trials=1))
    assert c.lost == 4  # and 7, 8, dropped at the very end
    assert_classes_sum(rx)


@pytest.mark.spec("UDP-10")
def test_jumped_datagrams_that_do_not_form_a_run_never_restart():
    rx = PoseReceiver()
    rx.accept(poses(0))
    for s in (5000, 4000, 7000, 7000, 100000):  # down, up again, a duplicate, a gap beyond MAX_GAP
        assert rx.accept(poses(s)) is None
    assert rx.counts.restarts == 0 and rx.counts.highest == 0 and rx.counts.jumped == 5
    assert rx.accept(poses(1))["seq"] == 1


@pytest.mark.spec("UDP-11")
def test_trials_change_only_in_sequence():
    rx = fed(3)
    assert rx.accept(poses(3, trial=5, previous="success")) is None  # five trials in one frame
    assert rx.accept(poses(4, trial=0, previous=None))["seq"] == 4
    assert rx.accept(poses(5, trial=1, previous="success"))["trial"] == 1
    assert rx.accept(poses(6, trial=1, previous="intercept")) is None  # another outcome for trial 0
    assert rx.accept(poses(7, trial=0, previous=None)) is None  # a trial never comes back
    assert rx.accept(poses(8, trial=3, previous="timeout"))["trial"] == 3  # 2 trials in 3 frames: lost frames
    assert rx.counts.out_of_sequence == 3 and rx.counts.lost == 0
    assert_classes_sum(rx)


@pytest.mark.spec("UDP-11")
def test_end_is_taken_only_in_sequence():
    rx = fed(10)
    for bad in (
        end(5, trials=1),  # fewer sent than received
        end(10 + MAX_GAP + 1, trials=1),  # more than a window beyond the last one received
        end(12, trials=4),  # 4 trials cannot end in 2 more frames
        end(10, trials=2, previous="success"),  # a second trial ended without a frame of it
    ):
        assert rx.accept(bad) is None and rx.end is None
    rx.accept(poses(10, trial=1, previous="success"))
    assert rx.accept(end(11, trials=0, previous=None)) is None and rx.end is None  # trial 0's end is known
    assert rx.accept(end(11, trials=1, previous="intercept")) is None and rx.end is None  # mid-trial: known outcome
    rx.accept(end(11, trials=1, previous="success"))  # mid-trial (a deadline): the outcome already learned
    assert rx.end is not None and rx.end["trials"] == 1
    assert (rx.counts.out_of_sequence, rx.counts.ends) == (6, 1)
    assert_classes_sum(rx)
