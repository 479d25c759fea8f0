"""The §5.3 split as processes on loopback, with a lossy relay between vision and host (UDP-3..UDP-8, VIS-11)."""

import pytest

from xol.sim.vision.split import RelayPlan, run_split

pytestmark = pytest.mark.xdist_group("vision-udp")


@pytest.fixture(scope="module")
def lossy():
    """One run of 2 trials with 10 % loss, 10 % swaps, 10 % duplicates and 10 % malformed datagrams."""
    relay = {"seed": 3, "drop": 0.1, "swap": 0.1, "duplicate": 0.1, "garbage": 0.1}
    return run_split(
        2,
        method="improved_parp",
        seed=1,
        soccer={"decision_period": 40},
        noise="none",
        relay=relay,
        wait=0.03,
        deadline=90.0,
    )


@pytest.mark.spec("UDP-6", "UDP-7", "UDP-8")
def test_the_lossy_run_completes(lossy):
    vision, host, relay = lossy["vision"], lossy["host"], lossy["relay"]
    assert vision is not None and host is not None and relay is not None
    assert vision["complete"] and host["ended"]
    assert len(vision["outcomes"]) == 2
    assert host["outcomes"] == vision["outcomes"]  # every outcome reached the host despite the loss
    assert vision["unanswered"] > 0 and vision["answered"] > 0


@pytest.mark.spec("UDP-4", "UDP-5", "UDP-7", "UDP-9")
def test_the_host_counts_what_the_relay_injected(lossy):
    host, relay = lossy["host"]["counts"], lossy["relay"]
    last = max(relay["forwarded"])
    dropped = [s for s in relay["dropped"] if s < last]  # a drop after the last delivery cannot be seen
    assert len(relay["dropped"]) > 0 and len(relay["swapped"]) > 0 and len(relay["duplicated"]) > 0
    assert host["lost"] == len(dropped)
    assert host["late"] == len(relay["swapped"])
    assert host["duplicate"] == len(relay["duplicated"])
    assert host["malformed"] == len(relay["garbage"]) > 0
    assert host["received"] == len(relay["forwarded"]) + len(relay["garbage"]) + 1  # + the end datagram
    assert host["highest"] == last
    # UDP-9..UDP-11: the relay is the host's peer and passes the token on, so nothing is foreign or refused
    assert (host["foreign"], host["jumped"], host["out_of_sequence"], host["ends"]) == (0, 0, 0, 1)
    assert relay["foreign"] == [] and relay["malformed"] == [] and lossy["vision"]["foreign"] == 0


@pytest.mark.spec("UDP-3", "UDP-6")
def test_the_host_answers_every_frame_it_acts_on(lossy):
    vision, host = lossy["vision"], lossy["host"]
    assert host["acted"] == host["counts"]["accepted"] - host["counts"]["superseded"]
    assert vision["answered"] <= host["acted"]
    assert vision["frames"] == vision["answered"] + vision["unanswered"]


@pytest.mark.spec("UDP-6", "UDP-8")
def test_a_clean_run_answers_every_frame():
    report = run_split(1, method="random", seed=0, soccer={"decision_period": 100}, wait=0.5, deadline=30.0)
    vision, counts = report["vision"], report["host"]["counts"]
    assert vision["complete"] and vision["unanswered"] == 0 and vision["stale"] == 0
    assert (counts["lost"], counts["late"], counts["duplicate"], counts["malformed"]) == (0, 0, 0, 0)
    assert counts["accepted"] == vision["frames"]


@pytest.mark.spec("UDP-7")
def test_the_relay_plan_is_seeded_and_swaps_pairs():
    def run(seed):
        plan = RelayPlan(seed, drop=0.1, swap=0.1, duplicate=0.05)
        out = []
        for seq in range(200):
            out += [s for _, s in plan.on_poses(b"x", seq)]
        return out + [s for _, s in plan.flush()], plan.log

    a, log = run(4)
    assert run(4)[0] == a and run(5)[0] != a
    assert len(log["dropped"]) > 0 and len(log["swapped"]) > 0
    late = [s for i, s in enumerate(a) if s < max(a[:i], default=-1)]
    assert sorted(late) == sorted(log["swapped"])
    assert sorted(set(a) | set(log["dropped"])) == list(range(200))


@pytest.mark.spec("SOC-10a", "UDP-6")
def test_the_host_bins_in_the_simulators_reading():
    # the learners are sized by the reading (17*20*9*4*9 observations), and learner_1's first fine
    # observation (ball ahead and far: 1 + 2*0 + 1 = 2) is a flat index of at least 2 * 6480 = 12960,
    # beyond fig5's 9000, which a learner sized for fig5 would refuse
    soccer = {"decision_period": 100, "observation_bins": "fine"}
    report = run_split(1, method="improved_parp", seed=0, soccer=soccer, wait=0.5, deadline=30.0)
    assert report["host"] is not None and report["host"]["ended"] and report["vision"]["complete"]
    assert report["host"]["acted"] > 0 and report["host"]["outcomes"] == report["vision"]["outcomes"]
    assert report["host"]["observations"] == 110160
