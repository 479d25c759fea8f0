"""Studies: variants as configuration, borrowing, the report computed from the job files (STU-1 … STU-7)."""

import csv
import json
import math

import numpy as np
import pytest
from scipy.stats import t as student_t

from xol.errors import ConfigError
from xol.sim.reproduce import Job, JobConfig
from xol.sim.reproduce.jobs import job_parts, run_job, run_trials
from xol.sim.reproduce.study import STUDIES, Study, Variant, borrowed_methods, study, variant_experiment
from xol.sim.reproduce.study_run import run_study, write_study_outputs

from .conftest import TINY_JOB, strip_timing


@pytest.fixture(scope="module")
def tiny_study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    st = study("tiny")
    run_study(st, out, executor="serial", progress=False)
    return st, out


# --- STU-1: what a study is -------------------------------------------------------------


@pytest.mark.spec("STU-1")
def test_a_study_starts_with_the_baseline_and_names_are_unique():
    base = study("tiny").base
    ok = Variant("opp", "x", soccer=(("opponent_speed", 0.5),))
    with pytest.raises(ConfigError, match="STU-1"):
        Study("s", base, (ok,))  # the first row is not the baseline
    with pytest.raises(ConfigError, match="STU-1"):
        Study("s", base, (Variant("default", "d"), ok, ok))
    with pytest.raises(ConfigError, match="STU-1"):
        Study("s", base, (Variant("default", "d"), Variant("nothing", "changes nothing")))
    with pytest.raises(ConfigError, match="STU-1"):
        Variant("Bad Name", "spaces and capitals make poor folders")


@pytest.mark.spec("STU-1", "STU-2")
def test_a_variant_the_simulator_rejects_is_refused_before_any_job():
    base = study("tiny").base
    with pytest.raises(ConfigError, match="SOC-2|REP-2"):
        Study("s", base, (Variant("default", "d"), Variant("neg", "x", soccer=(("opponent_speed", -1.0),))))


# --- STU-2: learner options ---------------------------------------------------------------


@pytest.mark.spec("STU-2")
@pytest.mark.parametrize(
    "options",
    [
        (("bogus", "counting", "once"),),
        (("improved_parp", "no_such_option", 1),),
        (("improved_parp", "gamma", 0.5),),
        (("improved_parp", "counting", "once"), ("improved_parp", "counting", "selections")),
        (("improved_parp", "counting", {"a": 1}),),
        (("improved_parp", "counting"),),
        "not triples",
    ],
)
def test_bad_learner_options_are_refused(options):
    with pytest.raises(ConfigError, match="STU-2"):
        JobConfig(learner=options)


@pytest.mark.spec("STU-2")
def test_a_value_the_learner_rejects_is_refused_with_its_clause():
    with pytest.raises(ConfigError, match="PL-7"):
        JobConfig(learner=(("improved_parp", "counting", "twice"),))


@pytest.mark.spec("STU-2", "REP-3a")
def test_new_job_fields_are_neutral_at_their_defaults():
    plain = JobConfig()
    assert plain.as_dict() == {
        "trials": 1000,
        "block": 100,
        "soccer": {},
        "camera": False,
        "parp_memory_limit": 2 * 1024**3,
    }
    assert JobConfig(learner=(), timeouts="penalty", diagnostics=False).digest() == plain.digest()
    for changed in (
        JobConfig(learner=(("improved_parp", "counting", "once"),)),
        JobConfig(timeouts="discard"),
        JobConfig(diagnostics=True),
    ):
        assert changed.digest() != plain.digest()
        assert JobConfig.from_dict(json.loads(json.dumps(changed.as_dict()))) == changed


@pytest.mark.spec("STU-2")
def test_an_option_equal_to_the_default_changes_nothing():
    assert JobConfig(learner=(("improved_parp", "counting", "selections"),)).digest() == JobConfig().digest()


@pytest.mark.spec("STU-2")
def test_a_learner_option_reaches_the_learners_of_its_method_only():
    job = TINY_JOB.replace(learner=(("improved_parp", "counting", "once"),))
    res = run_job(Job("improved_parp", 0.8, 0, job))
    assert res["learner_config"]["counting"] == repr("once")
    other = run_job(Job("random", None, 0, job))
    assert strip_timing(other)["blocks"] == run_job(Job("random", None, 0, TINY_JOB))["blocks"]


# --- STU-3: timeouts ------------------------------------------------------------------------


class _Recorder:
    def __init__(self):
        self.calls = []

    def reset_episode(self):
        self.calls.append(("reset",))

    def end_episode(self, outcome, kind=None):
        self.calls.append(("end", outcome, kind))

    def act(self, obs):
        return 0


class _OneStepEnv:
    """Every trial ends after one decision, in the outcome given."""

    def __init__(self, outcome):
        self.outcome, self.agents = outcome, []

    def reset(self, seed=None):
        self.agents = ["learner_0", "learner_1"]
        return {"learner_0": 0, "learner_1": 0}, {}

    def step(self, actions):
        self.agents = []
        info = {"outcome": self.outcome}
        return {}, {}, {}, {}, {"learner_0": info, "learner_1": info}


@pytest.mark.spec("STU-3", "REP-5")
def test_a_discarded_timeout_is_told_to_no_learner():
    told, quiet = _Recorder(), _Recorder()
    list(run_trials(_OneStepEnv("timeout"), [told, _Recorder()], [1]))
    assert told.calls[-1] == ("end", "penalty", "timeout")
    kinds = list(run_trials(_OneStepEnv("timeout"), [quiet, _Recorder()], [1], discard=("timeout",)))
    assert kinds == [("timeout", 1)]  # still counted as a TimeOut
    assert ("end", "penalty", "timeout") not in quiet.calls and quiet.calls[-1] == ("reset",)
    other = _Recorder()
    list(run_trials(_OneStepEnv("intercept"), [other, _Recorder()], [1], discard=("timeout",)))
    assert other.calls[-1] == ("end", "penalty", "intercept")


@pytest.mark.spec("STU-3")
def test_timeouts_takes_two_values():
    with pytest.raises(ConfigError, match="STU-3"):
        JobConfig(timeouts="ignore")


def _penalty_counts_around_first_timeout(discard):
    env, learners, seeds = job_parts(Job("improved_parp", 0.8, 0, TINY_JOB))
    before = 0
    for kind, _ in run_trials(env, learners, seeds, discard=discard):
        after = sum(int(le.n_penalty.sum()) for le in learners)
        if kind == "timeout":
            return before, after
        before = after
    pytest.fail("the tiny job has no TimeOut")


@pytest.mark.spec("STU-3")
def test_a_discarded_timeout_leaves_the_penalty_counts_as_they_were():
    before, after = _penalty_counts_around_first_timeout(())
    assert after > before  # told as a penalty, PRJ[episode] judges at least its last rule (PRJE-1)
    before, after = _penalty_counts_around_first_timeout(("timeout",))
    assert after == before


# --- STU-4: folders and borrowing ---------------------------------------------------------


@pytest.mark.spec("STU-4")
def test_only_a_learner_option_variant_borrows_and_only_unchanged_methods():
    st = study("sensitivity")
    once = st.variant("counting-once")
    assert borrowed_methods(st, once) == ("paps", "q_learning", "random")
    assert variant_experiment(st, once).methods == ("improved_parp",)
    for name in ("opponent-fast", "timeouts-discarded", "default"):
        assert borrowed_methods(st, st.variant(name)) == ()


@pytest.mark.spec("STU-4", "STU-6")
def test_each_variant_is_a_sweep_in_its_own_folder(tiny_study):
    st, out = tiny_study
    for v in st.variants:
        exp = json.loads((out / v.name / "experiment.json").read_text())
        assert exp["digest"] == variant_experiment(st, v).job.digest()
        names = sorted(p.stem for p in (out / v.name / "jobs").glob("*.json"))
        assert names == sorted(j.name for j in variant_experiment(st, v).jobs())
    assert not list((out / "counting-once" / "jobs").glob("paps-*"))  # borrowed from default


# --- STU-5: the report from the job files -------------------------------------------------


def _late_success(path):
    blocks = json.loads(path.read_text())["blocks"]
    k = max(1, math.ceil(len(blocks) / 4))
    return np.mean([100.0 * b["success"] / b["trials"] for b in blocks[-k:]])


def _late_rate(path, kind):
    blocks = json.loads(path.read_text())["blocks"]
    k = max(1, math.ceil(len(blocks) / 4))
    return np.mean([100.0 * b[kind] / b["trials"] for b in blocks[-k:]])


def _table(out):
    """``(variant, claim)`` -> its first line of ``study.csv`` (a claim of several parts has a line for each)."""
    table: dict = {}
    with open(out / "study.csv", newline="") as f:
        for r in csv.DictReader(f):
            table.setdefault((r["variant"], r["claim"]), r)
    return table


def _first_rate(path, kind):
    b = json.loads(path.read_text())["blocks"][0]
    return 100.0 * b[kind] / b["trials"]


def _by_hand(d, judge_low, judge_high):
    """REP-15's verdict on the paired differences ``d`` (two seeds), as the report must compute it."""
    half = student_t.ppf(0.975, len(d) - 1) * d.std(ddof=1) / math.sqrt(len(d))
    low, high = max(-100.0, d.mean() - half), min(100.0, d.mean() + half)  # clipped (REP-15c)
    if d.std() == 0:
        return low, high, "too few seeds"  # no spread with fewer than 20 seeds (REP-15c)
    return (
        low,
        high,
        "confirmed" if judge_low(low, high) else ("not supported" if judge_high(low, high) else "inconclusive"),
    )


@pytest.mark.spec("STU-5", "REP-15", "REP-15c", "REP-15d")
def test_the_table_is_computed_from_the_job_files(tiny_study):
    st, out = tiny_study
    table = _table(out)
    assert {v for v, _ in table} == {"default", "opponent-fast", "counting-once"}
    no_better = (lambda lo, hi: hi < 5, lambda lo, hi: lo > 0)
    # C6 by hand: Improved PARP γ=0.8's miss rate, first block − late; and by the first criteria, the random
    # walk's late miss rate − Improved PARP's, counting-once reading the random walk from the baseline's
    # folder (STU-4).
    for variant, rnd_folder in (
        ("default", "default"),
        ("opponent-fast", "opponent-fast"),
        ("counting-once", "default"),
    ):
        ip = [out / variant / "jobs" / f"improved_parp-g0.8-s{s:04d}.json" for s in (0, 1)]
        d = np.array([_first_rate(p, "intercept") - _late_rate(p, "intercept") for p in ip])
        low, high, want = _by_hand(d, *no_better)
        row = table[(variant, "C6")]
        assert float(row["difference"]) == pytest.approx(d.mean(), abs=1e-4)
        assert float(row["high"] or "nan") == pytest.approx(high, abs=1e-4, nan_ok=True)
        assert row["verdict"] == want
        d1 = np.array(
            [
                _late_rate(out / rnd_folder / "jobs" / f"random-s{s:04d}.json", "intercept")
                - _late_rate(p, "intercept")
                for s, p in zip((0, 1), ip)
            ]
        )
        low1, high1, want1 = _by_hand(d1, *no_better)
        if want1 == "too few seeds":  # the first rules had no such case: the point interval decided
            want1 = "confirmed" if high1 < 5 else ("not supported" if low1 > 0 else "inconclusive")
        assert row["verdict_first_criteria"] == want1


@pytest.mark.spec("STU-5", "REP-15c")
def test_changing_a_job_file_changes_the_verdict(tiny_study, tmp_path):
    import shutil

    st, src = tiny_study
    out = tmp_path / "copy"
    shutil.copytree(src, out)
    # PAPS learns fully and the random walk never does: C1 ("PAPS cannot learn") is then not supported.
    for s in (0, 1):
        for name, success in (("paps", 1.0), ("random", 0.0)):
            path = out / "default" / "jobs" / f"{name}-s{s:04d}.json"
            data = json.loads(path.read_text())
            for b in data["blocks"]:
                n = b["trials"]
                b.update(success=int(n * success), intercept=0, short_pass=0, timeout=n - int(n * success))
            path.write_text(json.dumps(data))
    write_study_outputs(st, out)
    table = _table(out)
    # Both seeds give PAPS − random walk = 100: by the first criteria not supported; by REP-15c two seeds
    # without spread decide nothing.
    assert table[("default", "C1")]["verdict_first_criteria"] == "not supported"
    assert table[("default", "C1")]["verdict"] == "too few seeds"
    assert float(table[("default", "C1")]["difference"]) == pytest.approx(100.0)
    assert table[("counting-once", "C1")]["verdict_first_criteria"] == "not supported"  # it reads PAPS from default
    text = (out / "study.md").read_text()
    assert "borrowed from default" in text and "paps, q_learning, random" in text


@pytest.mark.spec("STU-5")
def test_the_report_names_rows_claims_figures_and_cost(tiny_study):
    st, out = tiny_study
    text = (out / "study.md").read_text()
    assert "Variants that reproduce every claim of the paper" in text
    for cid in ("C1", "C2", "C3", "C4", "C5", "C6"):
        assert f"- {cid}" in text
    for name in ("study_verdicts.png", "study_parameters.png", "study_seeds.png"):
        assert (out / "figures" / name).stat().st_size > 1000
        assert name in text
    assert "CPU-hours" in text and "--variant" in text


@pytest.mark.spec("REP-15a", "REP-15d")
def test_the_study_report_says_its_verdicts_in_words_before_tables_that_fit_the_page(tiny_study):
    st, out = tiny_study
    text = (out / "study.md").read_text()
    words, table, figures = text.index("## Verdicts in words"), text.index("## Verdicts\n"), text.index("## Figures")
    assert words < table < figures
    assert "Under Holm:" in text[words:table] and "By the first criteria:" in text[words:table]
    assert "tests as one family" in text[:words]
    tables = [line for line in text[table:figures].splitlines() if line.startswith("|")]
    assert tables and max(line.count("|") for line in tables) - 1 <= 8  # at most 8 columns per table
    assert "**C1** PAPS cannot learn" in text[table:figures]  # the legend under the table
    with open(out / "study.csv", newline="") as f:
        lines = list(csv.DictReader(f))
    assert {"verdict_holm", "verdict_first_criteria", "p", "p_holm"} <= set(lines[0])
    assert {r["part_verdict_holm"] for r in lines} <= {
        "confirmed",
        "not supported",
        "inconclusive",
        "too few seeds",
        "",
    }


@pytest.mark.spec("STU-5")
def test_diagnostics_record_branches_without_changing_outcomes():
    plain = run_job(Job("paps", None, 1, TINY_JOB))
    seen = run_job(Job("paps", None, 1, TINY_JOB.replace(diagnostics=True)))
    assert seen["blocks"] == plain["blocks"] and seen["memory"] == plain["memory"]
    last = seen["blocks"][-1]["decisions"]
    for learner in seen["diagnostics"].values():
        assert sum(learner["branches"].values()) == last  # every decision of the last block
        assert set(learner["branches"]) <= {"unmarked", "all_marked"}
        assert 0 <= learner["rules"]["penalty"] <= learner["rules"]["known"]
    assert "diagnostics" not in run_job(Job("random", None, 1, TINY_JOB.replace(diagnostics=True)))


# --- STU-6: the command ----------------------------------------------------------------------


@pytest.mark.spec("STU-6")
def test_the_same_command_continues_and_another_study_is_refused(tiny_study, tmp_path):
    from xol.sim.reproduce.study_run import claim_study

    st, out = tiny_study
    run = run_study(st, out, executor="serial", progress=False, outputs=False)
    assert run["ran"] == 0 and run["skipped"] == 18
    other = st.replace(name="other")
    with pytest.raises(ConfigError, match="STU-6"):
        claim_study(out, other)
    assert st.with_seeds(3).base.seeds == (0, 1, 2)


@pytest.mark.spec("STU-6", "CLI-1")
def test_a_study_refuses_flags_that_change_its_sweep(capsys):
    from xol.sim.reproduce.cli import main

    assert main(["--study", "tiny", "--gammas", "0.5"]) == 2
    err = capsys.readouterr().err
    assert "STU-6" in err and "--gammas" in err and len(err.strip().splitlines()) == 1


# --- STU-7: the studies ---------------------------------------------------------------------


@pytest.mark.spec("STU-7")
def test_the_sensitivity_study_is_as_specified():
    st = study("sensitivity")
    assert set(STUDIES) >= {"sensitivity", "tiny"}
    assert st.base.gammas == (0.5, 0.8, 1.0) and len(st.base.seeds) == 20
    assert (st.base.job.trials, st.base.job.block) == (500, 50)
    assert st.base.methods == ("improved_parp", "paps", "q_learning", "random")
    changed = {k for v in st.variants for k, _ in v.soccer} | {k for v in st.variants for _, k, _ in v.learner}
    assert {"opponent_speed", "opponent_gain", "timeout", "move_noise", "angle_noise", "decision_period"} <= changed
    assert {"learner_0_start", "opponent_start", "counting", "mark", "observation_bins"} <= changed
    bins = {dict(v.soccer).get("observation_bins") for v in st.variants} - {None}
    assert bins == {"coarse", "fine"}  # coarser and finer than Fig. 5's reading
    assert any(v.timeouts == "discard" for v in st.variants)
    speeds = sorted(dict(v.soccer)["opponent_speed"] for v in st.variants if set(dict(v.soccer)) == {"opponent_speed"})
    assert speeds[0] < 0.3 < speeds[-1]  # both sides of the default
    assert sum(len(v.soccer) > 1 and "opponent_speed" in dict(v.soccer) for v in st.variants) >= 2  # combinations
    fair = st.variant("q-discount-0.999")  # C4 against a long-horizon Q-learning (RI-16)
    assert fair.learner == (("q_learning", "discount", 0.999),) and not fair.soccer
    assert borrowed_methods(st, fair) == ("improved_parp", "paps", "random")
