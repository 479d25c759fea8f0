"""Hostile datagrams never crash or steer the vision host (UDP-5, UDP-9, UDP-10, UDP-11).

The generator and the three checks (decode, receiver, host) are in
:mod:`tests.reliab.fuzz_datagrams`; here they run at a small size.  The
large size, documented in spec/vision.md (*Usage*), is
``python -m tests.reliab.fuzz_datagrams 20000``, which prints the counts.
"""

import json

import numpy as np
import pytest

from xol.sim.vision.protocol import encode, end_message

from . import fuzz_datagrams as fuzz
from .fuzz_datagrams import SESSION, HostUnderTest, genuine_poses

pytestmark = pytest.mark.xdist_group("vision-udp")

#: Hostile datagrams per check in ``make test``; the documented large size is 20,000.
SMALL = 400


@pytest.mark.spec("UDP-5", "UDP-1", "UDP-2")
def test_the_decoder_raises_only_protocol_errors():
    tally = fuzz.Tally()
    for _, data in fuzz.hostile(np.random.default_rng(11), SMALL):
        fuzz.check_decode(tally, data)
    assert sum(tally.outcomes.values()) == SMALL
    assert tally.outcomes["refused UDP-1"] > SMALL // 2 and tally.outcomes["refused UDP-2"] > 0
    assert not tally.failures, tally.failures


@pytest.mark.spec("UDP-5", "UDP-9", "UDP-4")
def test_hostile_datagrams_leave_the_receiver_as_the_genuine_stream_alone_would():
    tally = fuzz.Tally()
    fuzz.run_receiver(tally, np.random.default_rng(12), SMALL)
    assert sum(tally.datagrams.values()) == SMALL and set(tally.datagrams) == set(fuzz.OPERATIONS)
    assert not tally.failures, tally.failures


@pytest.mark.spec("UDP-5", "UDP-9", "UDP-3")
def test_the_host_answers_every_genuine_frame_among_hostile_datagrams():
    tally = fuzz.Tally()
    fuzz.run_host(tally, np.random.default_rng(13), SMALL)
    assert tally.frames == SMALL // 8 and tally.answered == tally.frames
    assert not tally.failures, tally.failures


@pytest.mark.spec("UDP-5", "UDP-9", "UDP-10", "UDP-11")
def test_a_huge_t_and_a_forged_seq_from_another_port_leave_the_next_frames_answered():
    rng = np.random.default_rng(0)
    huge_t = json.loads(genuine_poses(1, 0, rng))
    huge_t["t"] = 10**400  # math.isfinite(10**400) raises OverflowError: once a dead host
    huge_t = json.dumps(huge_t).encode()
    forged = genuine_poses(10**12, 0, rng)  # the right token and a seq that would make every frame late
    forged_end = encode(end_message(0, 1.0, 1, "success", 10**12 + 1, session=SESSION))
    with HostUnderTest(deadline=120.0) as h:
        assert h.frame(genuine_poses(0, 0, rng), 0)
        h.send(huge_t, foreign=False)  # from the peer: a decode error, counted and skipped
        h.send(huge_t, foreign=True)
        h.send(forged, foreign=True)  # from another port: foreign
        h.send(forged_end, foreign=True)  # a fabricated success, from another port: foreign
        h.send(forged, foreign=False)  # as if from the peer: outside the window, skipped
        h.send(forged_end, foreign=False)  # as if from the peer: out of sequence, skipped
        answered = [seq for seq in range(1, 6) if h.frame(genuine_poses(seq, 0, rng), seq)]
        h.sent = 6
    assert answered == [1, 2, 3, 4, 5]
    report = h.report
    assert report is not None and report["ended"] and report["outcomes"] == [] and report["unresolved"] == 0
    c = report["counts"]
    assert (c["malformed"], c["errors"], c["foreign"], c["jumped"], c["out_of_sequence"]) == (1, {"UDP-1": 1}, 3, 1, 1)
    assert (c["accepted"], c["late"], c["highest"], c["lost"], c["restarts"]) == (6, 0, 5, 0, 0)
