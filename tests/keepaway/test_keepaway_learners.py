"""The XoL learners on keepaway: discretisation, outcome mappings, the experiment's files and report (KEEP-15..18)."""

import json
import math

import numpy as np
import pytest

from xol import cli
from xol.errors import ConfigError, SpecError
from xol.sim.keepaway import KeepawayConfig
from xol.sim.keepaway.experiment import QUESTION, job_path, load_jobs, run, run_job, summarise, window_means
from xol.sim.keepaway.keepers import Discretisation, XolKeeper, default_discretisation

CFG = KeepawayConfig()
#: The state of the state variables' doctest (spec KEEP-6): K1 at the centre, T1 1 m away.
STATE = [0.0, 5.0, 6.0, 1.0, 7.071, 5.0, 6.0, 1.0, 7.071, 2.236, 6.083, 8.13, 90.0]


@pytest.mark.spec("KEEP-17")
def test_default_discretisation_on_a_hand_worked_state():
    d = default_discretisation()
    # bins per variable: 2 (K1,C), 3 (K1,T1), 2 (K1,T2), 3 x 2 (open teammates), 3 x 2 (lanes): 2*3*2*81 = 972
    assert d.n_observations == 972
    # places, last variable first: ang K3 1, ang K2 3, open K3 9, open K2 27, (K1,T2) 81, (K1,T1) 162, (K1,C) 486.
    # STATE: K1 at the centre 0; T1 at 1 m 0; T2 at 7.07 m 1; K2 2.24 m from a taker 0; K3 6.08 m 2;
    # K2's lane 8.1 deg 0; K3's 90 deg 2: 81 + 2 x 9 + 2 = 101
    assert d(STATE) == 101
    on_cut = list(STATE)
    on_cut[3] = 5.0  # a value on a cut point goes up: bin 2 of dist(K1, T1)
    assert d(on_cut) == 101 + 2 * 162
    assert d([1e9] * 13) == 971 and d([0.0] * 13) == 0
    ignored = list(STATE)
    ignored[1] = ignored[5] = 19.0  # dist(K1, K2) and dist(K2, C) are not cut
    assert d(ignored) == 101


@pytest.mark.spec("KEEP-17")
@pytest.mark.parametrize("edges", [((2.0, 1.0),), ((1.0, 1.0),), ((math.nan,),), ((math.inf,),)])
def test_bad_cut_points_are_rejected(edges):
    with pytest.raises(ConfigError, match="KEEP-17"):
        Discretisation(edges)


@pytest.mark.spec("KEEP-17")
def test_a_state_of_another_length_is_rejected():
    with pytest.raises(ConfigError, match="KEEP-17"):
        default_discretisation()(STATE[:12])


class Script:
    """A stand-in learner that plays scripted actions and records the calls it gets."""

    def __init__(self, actions):
        self.actions, self.calls = list(actions), []

    def act(self, obs):
        self.calls.append("act")
        return self.actions.pop(0)

    def end_episode(self, outcome, kind=None):
        self.calls.append(outcome if kind is None else f"{outcome}:{kind}")


def _keeper(mapping, actions, **kw):
    keeper = XolKeeper("improved_parp", CFG, np.random.default_rng(0), mapping=mapping, **kw)
    keeper.agent = Script(actions)
    return keeper


@pytest.mark.spec("KEEP-16", "KEEP-17")
def test_pass_mapping_rewards_a_received_pass_and_penalises_the_end():
    k = _keeper("pass", [1, 0, 2, 0, 0])
    k.decide(STATE, 0, 0.0)  # keeper 0 passes
    k.decide(STATE, 1, 1.0)  # keeper 1 has it: the pass was received -> reward, then keeper 1 holds
    k.decide(STATE, 1, 1.1)  # a hold is not a pass: no reward; keeper 1 passes
    k.decide(STATE, 1, 2.0)  # the ball came back to the passer: no reward
    k.decide(STATE, 2, 2.1)  # keeper 2 gets it, but the last decision was a hold: no reward
    k.end("out", 3.0)
    assert k.agent.calls == ["act", "reward", "act", "act", "act", "act", "penalty:out"]
    assert k.outcomes == {"reward": 1, "taken": 0, "out": 1}
    k.end("taken", 3.5)  # nothing selected since the last outcome: no empty XoL episode
    assert k.agent.calls[-1] == "penalty:out" and k.outcomes["taken"] == 0


@pytest.mark.spec("KEEP-16", "KEEP-17")
def test_survive_mapping_rewards_every_reward_seconds_from_the_xol_episodes_start():
    k = _keeper("survive", [0] * 6, reward_seconds=4.0)
    for now in (0.0, 1.5, 4.0, 6.0, 7.9, 8.0):  # 4.0 - 0.0 >= 4: reward; 8.0 - 4.0 >= 4: reward; 7.9 not
        k.decide(STATE, 0, now)
    k.end("taken", 9.0)
    assert k.agent.calls == ["act", "act", "reward", "act", "act", "act", "reward", "act", "penalty:taken"]


@pytest.mark.spec("KEEP-16")
def test_unknown_mapping_and_bad_reward_seconds_are_rejected():
    with pytest.raises(ConfigError, match="KEEP-16"):
        XolKeeper("improved_parp", CFG, np.random.default_rng(0), mapping="score")
    with pytest.raises(ConfigError, match="KEEP-16"):
        XolKeeper("improved_parp", CFG, np.random.default_rng(0), mapping="survive", reward_seconds=0.0)


@pytest.mark.spec("KEEP-15", "KEEP-17")
def test_improved_parp_with_kinds_learns_on_the_real_task():
    record = run_job("improved_parp", 0, 0.05)
    assert sum(record["cycles"]) >= 0.05 * 3600 / CFG.cycle
    xo = record["xol_outcomes"]
    assert xo["taken"] + xo["out"] <= record["episodes"] and xo["taken"] + xo["out"] >= record["episodes"] - 5
    assert xo["reward"] > 0  # passes were received
    assert xo["taken"] <= record["outcomes"].count("t") and xo["out"] <= record["outcomes"].count("o")
    assert record["question"] == QUESTION


@pytest.mark.spec("KEEP-18")
def test_a_run_writes_one_file_per_job_and_resumes(tmp_path):
    logs = []
    done = run(tmp_path, ["hold", "random"], [0, 1], 0.01, log=logs.append)
    assert sorted(p.name for p in done) == ["hold-s0.json", "hold-s1.json", "random-s0.json", "random-s1.json"]
    first = job_path(tmp_path, "hold", 0).read_text()
    assert run(tmp_path, ["hold", "random"], [0, 1], 0.01, log=logs.append) == []  # all there: nothing runs
    job_path(tmp_path, "random", 1).unlink()
    job_path(tmp_path, "hold", 1).write_text("{ half a file")  # a job cut short is run again
    again = run(tmp_path, ["hold", "random"], [0, 1], 0.01, log=logs.append)
    assert sorted(p.name for p in again) == ["hold-s1.json", "random-s1.json"]
    assert job_path(tmp_path, "hold", 0).read_text() == first
    # other hours are another job: rerun; the same seed gives the same episodes
    assert len(run(tmp_path, ["hold"], [0], 0.02, log=logs.append)) == 1
    rec = json.loads(job_path(tmp_path, "hold", 0).read_text())
    assert rec["cycles"][: len(json.loads(first)["cycles"])] == json.loads(first)["cycles"]
    assert not list(tmp_path.glob("*.tmp"))


@pytest.mark.spec("KEEP-18")
def test_bad_arms_hours_and_files_are_refused(tmp_path):
    with pytest.raises(ConfigError, match="KEEP-18"):
        run(tmp_path, ["always_win"], [0], 1.0)
    with pytest.raises(ConfigError, match="KEEP-18"):
        run(tmp_path, ["hold"], [0], math.inf)
    (tmp_path / "hold-s0.json").write_text("[]")
    with pytest.raises(SpecError, match="KEEP-18"):
        load_jobs(tmp_path)


@pytest.mark.spec("KEEP-18")
def test_window_means_and_the_report_on_hand_built_records():
    # episodes of 1, 2 and 3 s; a window of 2: 1, (1 + 2) / 2, (2 + 3) / 2
    rec = {"cycles": [10, 20, 30], "cycle": 0.1}
    hours, means = window_means(rec, window=2)
    assert means.tolist() == [1.0, 1.5, 2.5] and hours.tolist() == pytest.approx([1 / 3600, 3 / 3600, 6 / 3600])

    def job(arm, seed, cycles):
        return {"arm": arm, "seed": seed, "what": arm, "hours": 0.05, "cycle": 0.1, "cycles": cycles,
                "episodes": len(cycles), "cpu_seconds": 1.0, "outcomes": "t" * len(cycles)}  # fmt: skip

    jobs = {
        "hand": {0: job("hand", 0, [50] * 40), 1: job("hand", 1, [50] * 40)},  # 5 s, pooled reference 5 s
        "sarsa": {0: job("sarsa", 0, [20] * 4 + [100] * 30), 1: job("sarsa", 1, [20] * 90)},
    }
    s = summarise(jobs, window=5)
    assert s["reference_seconds"] == 5.0 and s["question"] == QUESTION
    sarsa = s["arms"]["sarsa"]
    # seed 0, 2 s x 4 then 10 s: the first full window (episodes 1-5) is 18 / 5 = 3.6 < 5, the next (2-6)
    # 26 / 5 = 5.2, at 28 simulated seconds; seed 1 stays at 2 s
    assert sarsa["reached_reference_at_hours"] == {0: round(28 / 3600, 3), 1: None}
    assert sarsa["per_seed_end"] == [10.0, 2.0]
    m, h = sarsa["window_at_end"]
    assert m == pytest.approx(6.0) and h > 0
    # a window that is full from the first episode: the hand-coded arm reaches its own mean at once
    assert summarise(jobs, window=1)["arms"]["hand"]["reached_reference_at_hours"] == {
        0: round(5 / 3600, 3),
        1: round(5 / 3600, 3),
    }


@pytest.mark.spec("KEEP-18", "CLI-1")
def test_the_cli_lists_arms_and_refuses_an_unknown_one_in_one_line(tmp_path, capsys):
    assert cli.main(["keepaway", "arms"]) == 0
    out = capsys.readouterr().out
    assert "improved_parp_survive" in out and "sarsa" in out
    assert cli.main(["keepaway", "run", "--arms", "nobody", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "KEEP-18" in err[0]
