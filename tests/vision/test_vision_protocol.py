"""The datagram format and the host's bookkeeping, without sockets (UDP-1..UDP-5)."""

import json

import pytest

from xol.errors import ProtocolError
from xol.sim.vision.host import PoseReceiver
from xol.sim.vision.measure import MeasuredPoses
from xol.sim.vision.protocol import MAX_DATAGRAM, actions_message, decode, encode, end_message, poses_message

MEASURED = MeasuredPoses((-0.6, -0.3, 0.0), None, (0.0, 0.6, -1.5708), (-0.4855, -0.3))


def poses(seq, trial=0, previous=None):
    return encode(poses_message(seq, 0.003 * seq, trial, previous, MEASURED))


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


@pytest.mark.spec("UDP-1")
@pytest.mark.parametrize(
    "data",
    [
        b"\xff\xfe",
        b"not json",
        b"[1, 2]",
        b'{"kind": "hello", "seq": 0, "t": 0}',
        b'{"kind": "end", "seq": 0, "t": 0, "trials": 1}',
        b'{"kind": "end", "seq": 0, "t": 0, "trials": 1, "previous": null, "sent": 0, "x": 1}',
        b'{"kind": "end", "seq": -1, "t": 0, "trials": 1, "previous": null, "sent": 0}',
        b'{"kind": "end", "seq": 1.0, "t": 0, "trials": 1, "previous": null, "sent": 0}',
        b'{"kind": "end", "seq": 0, "t": NaN, "trials": 1, "previous": null, "sent": 0}',
        b'{"kind": "end", "seq": 0, "t": "now", "trials": 1, "previous": null, "sent": 0}',
        b'{"kind": "end", "seq": 0, "t": 0, "trials": 1, "previous": "draw", "sent": 0}',
        b'{"kind": "actions", "seq": 0, "t": 0, "ack": 0, "actions": {"learner_0": 7, "learner_1": 0}}',
        b'{"kind": "actions", "seq": 0, "t": 0, "ack": 0, "actions": {"learner_0": 1}}',
        b'{"kind": "poses", "seq": 0, "t": 0, "trial": 0, "previous": null, "poses": {"ball": [0, 0]}}',
    ],
)
def test_malformed_datagrams_are_rejected(data):
    with pytest.raises(ProtocolError) as info:
        decode(data)
    assert info.value.clause == "UDP-1"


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
    newest = rx.newest([poses(0), poses(2), poses(1), poses(3)])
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
    assert rx.newest([poses(0), *junk, poses(1)])["seq"] == 1
    assert rx.counts.malformed == 4 and rx.counts.errors == {"UDP-1": 3, "UDP-2": 1}
    assert rx.counts.lost == 0


@pytest.mark.spec("UDP-1")
def test_end_is_kept():
    rx = PoseReceiver()
    rx.accept(encode(end_message(0, 1.0, 3, "timeout", 4)))
    rx.accept(encode(end_message(1, 1.0, 3, "timeout", 4)))
    assert rx.end["seq"] == 0 and rx.end["previous"] == "timeout"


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
