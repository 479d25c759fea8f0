"""The beyond-the-paper studies on the soccer task: schedules in jobs, kinds and schedules judged (BEX-1 … BEX-4)."""

import numpy as np
import pytest

from xol.errors import ConfigError
from xol.sim.reproduce import PRESETS, Job, JobConfig, run_job
from xol.sim.reproduce.analysis import Rates
from xol.sim.reproduce.beyond_claims import evaluate_kinds, evaluate_schedules
from xol.sim.reproduce.jobs import run_trials
from xol.sim.reproduce.study import KIND_ORDERS, SCHEDULES, study, variant_experiment

TINY = JobConfig(trials=6, block=3, soccer=(("decision_period", 40),))


# --- BEX-1 -------------------------------------------------------------------------------


@pytest.mark.spec("BEX-1")
@pytest.mark.parametrize("name", ["kinds", "schedules"])
def test_the_baseline_is_the_full_runs_improved_parp(name):
    st = study(name)
    base = variant_experiment(st, st.variants[0])
    assert base.job.digest() == PRESETS["full-s2.1"].job.digest()  # the full run's job files serve as they are
    assert base.seeds == tuple(range(20)) and base.methods == ("improved_parp",)
    assert set(base.gammas) <= set(PRESETS["full"].gammas)
    assert st.claims == name


# --- BEX-2 -------------------------------------------------------------------------------


@pytest.mark.spec("BEX-2")
@pytest.mark.parametrize(
    "bad",
    [("linear", 1.0, 2.0, 10), ("linear", 1.0, 0.5), ("steps", (5, 0.5)), ("cosine", 1.0), "linear", ("steps",)],
)
def test_a_bad_schedule_is_refused(bad):
    with pytest.raises(ConfigError, match="BEX-2"):
        JobConfig(gamma_schedule=bad)


@pytest.mark.spec("BEX-2", "REP-3a")
def test_a_schedule_is_neutral_when_absent_and_named_when_present():
    assert JobConfig(gamma_schedule=()).digest() == JobConfig().digest()
    with_one = JobConfig(gamma_schedule=("steps", (0, 1.0), (500, 0.5)))
    assert with_one.digest() != JobConfig().digest()
    assert JobConfig.from_dict(with_one.as_dict()) == with_one


class _Recorder:
    def __init__(self):
        self.gammas = []

    def set_gamma(self, g):
        self.gammas.append(g)

    def reset_episode(self):
        pass

    def end_episode(self, outcome, kind=None):
        pass

    def act(self, obs):
        return 0


class _OneStep:
    agents: list = []

    def reset(self, seed=None):
        self.agents = ["learner_0", "learner_1"]
        return {"learner_0": 0, "learner_1": 0}, {}

    def step(self, actions):
        self.agents = []
        info = {"outcome": "timeout"}
        return {}, {}, {}, {}, {"learner_0": info, "learner_1": info}


@pytest.mark.spec("BEX-2", "GAM-4")
def test_each_trial_starts_with_the_schedules_value():
    a, b = _Recorder(), _Recorder()
    schedule = JobConfig(gamma_schedule=("linear", 1.0, 0.5, 6)).schedule()
    list(run_trials(_OneStep(), [a, b], range(8), gamma=schedule))
    # linear from 1.0 at trial 0 to 0.5 at trial 5 in five equal steps of 0.1, then 0.5
    assert a.gammas == pytest.approx([1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.5, 0.5])
    assert b.gammas == a.gammas


@pytest.mark.spec("BEX-2")
def test_a_method_without_gamma_ignores_the_schedule():
    scheduled = TINY.replace(gamma_schedule=("steps", (0, 1.0), (3, 0.0)))
    assert run_job(Job("random", None, 0, scheduled))["blocks"] == run_job(Job("random", None, 0, TINY))["blocks"]


@pytest.mark.spec("BEX-2")
def test_a_constant_schedule_equals_the_arms_gamma():
    same = TINY.replace(gamma_schedule=("steps", (0, 0.8)))
    a = run_job(Job("improved_parp", 0.8, 1, same))
    b = run_job(Job("improved_parp", 0.8, 1, TINY))
    assert a["blocks"] == b["blocks"] and a["decisions"] == b["decisions"]


# --- BEX-3, BEX-4: the questions, on rates made by hand ---------------------------------


def _rates(gammas, per_arm):
    """Rates of a sweep with one row per seed; ``per_arm[gamma][rate]`` is a list of late values per seed."""
    exp = PRESETS["full"].replace(methods=("improved_parp",), gammas=gammas, seeds=(0, 1, 2, 3))
    values = {}
    for g, rates in per_arm.items():
        arm = {}
        for name in ("success", "timeout", "miss", "short_pass"):
            v = np.array(rates.get(name, [50.0, 50.0, 50.0, 50.0]), dtype=float)
            arm[name] = np.repeat(v[:, None], exp.job.blocks, axis=1)  # the same value in every block
        values[("improved_parp", g)] = arm
    return Rates(exp, exp.seeds, values, {})


@pytest.mark.spec("BEX-3")
def test_the_kinds_questions_by_hand():
    one = _rates((0.8,), {0.8: {"miss": [30, 32, 28, 30], "short_pass": [5, 5, 5, 5], "success": [60, 62, 64, 66]}})
    apart = _rates((0.8,), {0.8: {"miss": [10, 11, 9, 10], "short_pass": [5, 6, 4, 5], "success": [61, 62, 63, 66]}})
    claims = {c.id: c for c in evaluate_kinds(one, apart, (0.8,))}
    # K1: one − apart = 20, 21, 19, 20: far above 0 -> confirmed
    assert claims["K1@0.8"].verdict == "confirmed"
    # K2: 0, -1, 1, 0: mean 0, interval well inside (-5, 5) -> high < δ: "better" not supported
    assert claims["K2@0.8"].verdict == "not supported"
    # K3: success one − apart = -1, 0, 1, 0: high end below δ -> success holds, confirmed
    assert claims["K3@0.8"].verdict == "confirmed"


@pytest.mark.spec("BEX-3")
def test_the_kinds_study_tries_two_orders_at_two_gammas():
    st = study("kinds")
    assert st.base.gammas == (0.5, 0.8)
    orders = [dict((k, v) for _, k, v in r.learner)["kinds"] for r in st.variants[1:]]
    assert orders == list(KIND_ORDERS.values()) and len(orders) == 2
    assert all(sorted(o) == ["intercept", "short_pass", "timeout"] and o[-1] == "timeout" for o in orders)
    assert orders[0][0] == "intercept" and orders[1][0] == "short_pass"


@pytest.mark.spec("BEX-4")
def test_the_schedule_questions_by_hand():
    base = _rates(
        (0.5, 1.0),
        {0.5: {"success": [90, 90, 90, 90]}, 1.0: {"success": [40, 42, 38, 40]}},
    )
    row = _rates((1.0,), {1.0: {"success": [89, 91, 90, 90]}})
    claims = {c.id: c for c in evaluate_schedules(base, row, ("improved_parp", 1.0), (0.5, 1.0))}
    # the same value in every block, so early = late = the value
    assert claims["S1@1.0"].verdict == "confirmed"  # 49, 49, 52, 50 above a constant 1.0
    assert claims["S1@0.5"].verdict == "not supported"  # -1, 1, 0, 0: high end below δ
    assert claims["S2@0.5"].verdict == "confirmed"  # 0.5 − schedule = 1, -1, 0, 0: high end below δ
    assert claims["S2@1.0"].verdict == "confirmed"


@pytest.mark.spec("BEX-4")
def test_the_schedules_study_starts_large_and_falls():
    st = study("schedules")
    assert st.base.gammas == (0.5, 0.8, 1.0)
    for row in st.variants[1:]:
        schedule = JobConfig(gamma_schedule=row.gamma_schedule).schedule()
        # large at the start, 0.5 from trial 500 (the second half) on; never rising
        assert schedule(0) == 1.0 and schedule(500) == 0.5 and schedule(999) == 0.5
        values = [schedule(t) for t in range(1000)]
        assert all(a >= b for a, b in zip(values, values[1:]))
        assert row.gammas == (1.0,)
    assert set(SCHEDULES) == {r.name for r in st.variants[1:]}


@pytest.mark.spec("BEX-1", "BEX-4", "STU-5")
def test_a_schedule_study_end_to_end(tmp_path):
    import csv

    from xol.sim.reproduce import Experiment
    from xol.sim.reproduce.study import Study, Variant
    from xol.sim.reproduce.study_run import run_study

    base = Experiment("sched", ("improved_parp",), (0.8,), (0, 1), TINY)
    st = Study(
        "sched",
        base,
        (
            Variant("default", "constant"),
            Variant("falling", "1.0 to 0.5", gamma_schedule=("linear", 1.0, 0.5, 3), gammas=(1.0,)),
        ),
        claims="schedules",
    )
    run_study(st, tmp_path, executor="serial", progress=False)
    with open(tmp_path / "study.csv", newline="") as f:
        rows = {(r["variant"], r["claim"]): r for r in csv.DictReader(f)}
    assert set(rows) == {("default", "S1@0.8"), ("default", "S2@0.8"), ("falling", "S1@0.8"), ("falling", "S2@0.8")}
    assert rows[("default", "S1@0.8")]["verdict"] == "not tested"  # the baseline is not set against itself
    assert rows[("falling", "S2@0.8")]["n_seeds"] == "2"
    text = (tmp_path / "study.md").read_text()
    assert "Rows that confirm every claim" in text and "S1: early success rate" in text
    assert sorted(p.name for p in (tmp_path / "falling" / "jobs").iterdir()) == [
        "improved_parp-g1-s0000.json",
        "improved_parp-g1-s0001.json",
    ]
