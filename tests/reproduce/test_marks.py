"""The reproduction's state mark (REP-20, RI-17, PRJ-6): Fig. 2 as written by default, one named setting."""

import pytest

from xol.sim.reproduce import cli
from xol.sim.reproduce.experiment import (
    MARKED_METHODS,
    PRESETS,
    REPRODUCTION_MARK,
    JobConfig,
    departures,
    marked,
    marks_of,
)
from xol.sim.reproduce.study import borrowed_methods, study, variant_experiment


@pytest.mark.spec("REP-20", "REP-7")
def test_every_preset_but_full_s2_1_gives_the_three_learners_fig2_literal():
    assert REPRODUCTION_MARK == "fig2-literal"
    assert MARKED_METHODS == ("improved_parp", "paps", "parp")
    for name, exp in PRESETS.items():
        want = "s2.1" if name == "full-s2.1" else "fig2-literal"
        assert marks_of(exp.job) == dict.fromkeys(MARKED_METHODS, want), name
    # §2.1's mark is given as no option, so the full run under it keeps the digest it was made under (REP-3a),
    # a legacy digest since PARP's level default changed (REP-3b)
    assert PRESETS["full-s2.1"].job.learner == () and marked("s2.1") == ()
    assert PRESETS["full-s2.1"].job.legacy_digests() == ("a24acd9ccb491e63",)


@pytest.mark.spec("REP-20", "REP-8")
def test_a_mark_other_than_the_reproductions_is_a_departure():
    assert not any("state mark" in d for d in departures(PRESETS["full"]))
    (line,) = [d for d in departures(PRESETS["full-s2.1"]) if "state mark" in d]
    assert "s2.1 for improved_parp" in line and "s2.1 for parp" in line and "'fig2-literal'" in line


@pytest.mark.spec("REP-20")
def test_the_mark_flag_sets_the_mark_and_keeps_the_other_options():
    args = cli.build_parser().parse_args(["--preset", "test", "--mark", "s2.1"])
    assert marks_of(cli.experiment_from_args(args).job) == dict.fromkeys(MARKED_METHODS, "s2.1")
    args = cli.build_parser().parse_args(["--preset", "test", "--mark", "fig2-closed"])
    assert marks_of(cli.experiment_from_args(args).job) == dict.fromkeys(MARKED_METHODS, "fig2-closed")
    # the flag leaves the options that are not the mark alone
    job = JobConfig(trials=20, block=10, learner=(("improved_parp", "counting", "once"), *marked()))
    assert ("improved_parp", "counting", "once") in job.learner


@pytest.mark.spec("REP-20", "PRJ-6")
def test_an_unknown_mark_is_refused_in_one_line_citing_prj_6(capsys, tmp_path):
    assert cli.main(["--preset", "test", "--mark", "fig2-Literal", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "[PRJ-6]" in err and "fig2-Literal" in err
    assert not (tmp_path / "x").exists()


@pytest.mark.spec("REP-20", "STU-6")
def test_a_study_refuses_the_mark_flag(capsys, tmp_path):
    assert cli.main(["--study", "tiny", "--mark", "s2.1", "--out", str(tmp_path / "s")]) == 2
    assert "--mark" in capsys.readouterr().err


@pytest.mark.spec("REP-20", "STU-4", "STU-7")
def test_the_marks_study_is_the_full_run_beside_the_full_preset():
    st = study("marks")
    assert st.names() == ["default", "mark-fig2-literal"]
    assert st.base.job.digest() == PRESETS["full-s2.1"].job.digest()
    literal = st.variant("mark-fig2-literal")
    # its row is the full preset's job, borrowing the two methods that take no mark
    assert variant_experiment(st, literal).job.digest() == PRESETS["full"].job.digest()
    assert borrowed_methods(st, literal) == ("q_learning", "random")


@pytest.mark.spec("STU-7", "REP-20")
def test_the_sensitivity_study_has_a_twin_under_fig2_literal_and_keeps_its_digest():
    s21, literal = study("sensitivity"), study("sensitivity-fig2-literal")
    assert s21.base.job.legacy_digests() == ("5ef5e2624399edec",)  # the committed study's, still its (REP-3b)
    assert s21.names() == literal.names()
    assert marks_of(s21.base.job, s21.base.methods) == {"improved_parp": "s2.1", "paps": "s2.1"}
    assert marks_of(literal.base.job, literal.base.methods) == {"improved_parp": "fig2-literal", "paps": "fig2-literal"}
    # every row inherits the baseline's mark but the row that changes it
    counting = variant_experiment(literal, literal.variant("counting-once")).job
    assert marks_of(counting)["improved_parp"] == "fig2-literal"
    closed = variant_experiment(literal, literal.variant("mark-fig2")).job
    assert marks_of(closed, ("improved_parp", "paps")) == {"improved_parp": "fig2-closed", "paps": "fig2-closed"}
