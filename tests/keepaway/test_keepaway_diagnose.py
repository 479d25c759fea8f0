"""The keepaway diagnostic: the probe's bookkeeping on a hand-worked case, and a rerun that is the job (KEEP-19)."""

import math

import numpy as np
import pytest

import xol
from xol.errors import ConfigError
from xol.sim.keepaway.diagnose import Probe, compare_table, diagnose, late, policy_change
from xol.sim.keepaway.experiment import run_job


def _probe() -> Probe:
    agent = xol.make_learner("improved_parp", 2, seed=0, observations=3, kinds=("taken", "out"))
    probe = Probe(agent, 3, bin_hours=1.0)
    probe.hand_action = 0  # the "hand-coded" action is always HoldBall here
    return probe


@pytest.mark.spec("KEEP-19")
def test_probe_counts_branches_outcomes_and_bins_on_a_hand_worked_episode():
    probe = _probe()
    a1 = probe.act(0)  # state 0 never met: no rule classified, every PL 0 -> uniform (0.5, 0.5)
    probe.end_episode("reward")  # (0, a1) is the detour-free path: rational
    assert probe.act(0) == a1  # its one candidate: roulette with probability 1
    a2 = probe.act(1)  # state 1 never met: uniform
    probe.end_episode("penalty", "taken")  # (1, a2) led to the penalty: Np_taken = N = 1, PL 1 > 0.8
    a3 = probe.act(1)  # no rational rule at 1; the least level vector is the other action's (0, 0)
    assert a3 == 1 - a2
    probe.end_keepaway(1800.0)  # half of the first one-hour bin
    assert len(probe.bins) == 1
    probe.end_keepaway(1800.0)  # the first hour is full: its bin is closed and the next opened
    assert len(probe.bins) == 2
    b = probe.bins[0]
    assert (b["decisions"], b["uniform"], b["roulette"], b["least"]) == (4, 2, 1, 1)
    assert (b["candidates"], b["single"], b["outside"]) == (1, 1, 0)
    assert b["rational"] == 1  # only the roulette decision's state had a rational rule
    assert b["max_prob"] == 0.5 + 1.0 + 0.5 + 1.0
    assert b["hold"] == b["hand_agree"] == [a1, a1, a2, a3].count(0)
    assert (b["reward"], b["taken"], b["out"], b["xol_rules"]) == (1, 1, 0, 1 + 2)
    assert (b["episodes"], b["seconds"], b["states"]) == (2, 3600.0, {0, 1})
    assert probe.ends == {(0, a1): [1, 0], (1, a2): [0, 1]}
    assert probe.visits.tolist() == [2, 2, 0] and probe.hand_counts[:, 0].tolist() == [2, 2, 0]
    snap = b["snapshot"]
    assert (snap["states"], snap["with_candidate"]) == (2, 1) and math.isnan(snap["change"])
    rules = {h: snap["rules"]["hold"][h] + snap["rules"]["pass"][h] for h in snap["rules"]["hold"]}
    assert rules == {"rational": 1, "irrational": 0, "unclassified": 3, "penalty": 1, "penalty_once": 1, "candidate": 1}
    assert snap["replaced"] == 0
    assert snap["rules"]["hold" if a2 == 0 else "pass"]["penalty"] == 1
    probe.act(0)  # the second bin: the policy at state 0 has not moved
    probe.close()
    assert probe.bins[1]["decisions"] == 1 and probe.bins[1]["snapshot"]["change"] == 0.0


@pytest.mark.spec("KEEP-19")
def test_policy_change_is_the_visit_weighted_total_variation():
    before = np.array([[1.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.2, 0.3, 0.5]])
    after = np.array([[0.0, 0.0, 1.0], [0.5, 0.5, 0.0], [0.0, 1.0, 0.0]])
    # distances 1, 0 and (0.2 + 0.7 + 0.5) / 2 = 0.7; weights 1, 2, 0: 1 / 3
    assert policy_change(before, after, np.array([1, 2, 0])) == pytest.approx(1 / 3)
    assert math.isnan(policy_change(before, after, np.zeros(3)))


@pytest.mark.spec("KEEP-19")
def test_the_diagnostic_rerun_is_the_job_to_the_cycle():
    # gamma 0.8 is the arm's own cut: setting it again changes nothing
    for arm, gamma in (("improved_parp", None), ("improved_parp_survive", None), ("improved_parp", 0.8)):
        got = diagnose(arm, 1, 0.02, gamma=gamma, bin_hours=0.01)
        assert got["cycles"] == run_job(arm, 1, 0.02)["cycles"]
        assert got["gamma"] == {"taken": 0.8, "out": 0.8}
        assert sum(b["episodes"] for b in got["bins"]) == len(got["cycles"])
        assert all(b["outside"] == 0 for b in got["bins"])
        assert sum(b["decisions"] for b in got["bins"]) == got["states"]["decisions"]
    assert diagnose("improved_parp", 1, 0.01, gamma=0.2)["gamma"] == {"taken": 0.2, "out": 0.2}


@pytest.mark.spec("KEEP-19")
def test_the_diagnostic_refuses_other_learners_and_bad_bins():
    with pytest.raises(ConfigError, match="KEEP-19"):
        diagnose("sarsa", 0, 0.01)
    with pytest.raises(ConfigError, match="KEEP-18"):
        diagnose("nobody", 0, 0.01)
    with pytest.raises(ConfigError, match="KEEP-19"):
        diagnose("improved_parp", 0, 0.01, bin_hours=0.0)
    with pytest.raises(ConfigError, match="KEEP-19"):
        Probe(xol.make_learner("q_learning", 2, seed=0, observations=3), 3)


@pytest.mark.spec("KEEP-19")
def test_late_pools_the_bins_from_an_hour_on():
    def bin_(start, episodes, seconds, decisions, hold, roulette, cand, change):
        rules = {h: dict.fromkeys(("penalty", "penalty_once"), 1) for h in ("hold", "pass")}
        return {
            "from_hours": start,
            "episodes": episodes,
            "mean_seconds": seconds,
            "decisions": decisions,
            "hold_share": hold,
            "roulette_share": roulette,
            "least_share": 1 - roulette,
            "uniform_share": 0.0,
            "max_prob": 1.0,
            "hand_agreement": hold,
            "candidates_per_roulette": cand,
            "change": change,
            "states": int(start * 10),
            "with_candidate": 1,
            "replaced": 0,
            "rules": rules,
        }

    result = {"arm": "a", "mapping": "pass", "gamma": 0.8, "seed": 0}
    result["bins"] = [bin_(0.0, 9, 1.0, 90, 0.9, 0.1, 3.0, math.nan), bin_(1.0, 1, 4.0, 10, 0.0, 1.0, 1.0, 0.2)]
    result["bins"].append(bin_(2.0, 3, 8.0, 30, 0.4, 0.5, 2.0, 0.4))
    x = late(result, 1.0)
    # episodes 1 at 4 s and 3 at 8 s: 7 s; decisions 10 and 30: hold (0 + 12) / 40
    assert x["mean_seconds"] == pytest.approx(7.0) and x["hold_share"] == pytest.approx(0.3)
    # roulette decisions 10 and 15: candidates (10 x 1 + 15 x 2) / 25
    assert x["candidates_per_roulette"] == pytest.approx(1.6) and x["change"] == pytest.approx(0.3)
    assert x["states"] == 20  # the last bin's snapshot
    assert "| a | 0.8 | 0 | 7.00 | 0.30 |" in compare_table([result], 1.0)
    with pytest.raises(ConfigError, match="KEEP-19"):
        late(result, 3.0)
