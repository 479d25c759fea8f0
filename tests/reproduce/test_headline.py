"""The per-reading sentences of what the committed reproduction finds (REP-21)."""

import json

import pytest

from xol.sim.reproduce import job_path, write_json_atomic
from xol.sim.reproduce.headline import Reading, reading, readings, sentence
from xol.sim.reproduce.study import study, variant_experiment

from .test_store import fake_result


def _result(job):
    """A valid result of ``job`` (REP-11): ``fake_result``'s with as many decisions as trials in each block."""
    res = fake_result(job)
    res["blocks"] = [{**b, "decisions": b["trials"]} for b in res["blocks"]]
    res["decisions"] = sum(b["decisions"] for b in res["blocks"])
    return res


def _fake_marks(out, seeds):
    st = study("marks")
    (out).mkdir(parents=True)
    (out / "study.json").write_text(json.dumps(st.as_dict()))
    for v in st.variants:
        for job in variant_experiment(st, v).jobs():
            if job.seed in seeds:
                write_json_atomic(job_path(out / v.name, job), _result(job))


@pytest.mark.spec("REP-21")
def test_a_reading_counts_only_the_seeds_whose_every_arm_finished(tmp_path):
    out = tmp_path / "marks"
    _fake_marks(out, {0, 1})
    # seed 2 has one arm only: not complete
    st = study("marks")
    job = variant_experiment(st, st.variant("mark-fig2-literal")).jobs()[0]
    write_json_atomic(job_path(out / "mark-fig2-literal", job.__class__(job.method, job.gamma, 2, job.config)), {})
    lit = reading("mark-fig2-literal", out)
    assert (lit.complete, lit.seeds) == (2, 100)
    assert [c.id for c in lit.claims] == ["C1", "C2", "C3", "C4", "C5", "C6"]
    text = sentence(lit)
    assert text.startswith("Under Fig. 2 as written") and "2 of 100 seeds so far" in text
    # every seed gives the same fake result: no interval has a width, so too few seeds (REP-15c), never a verdict
    assert "have too few seeds" in text and "hold" not in text.replace("have too few seeds", "")
    assert [r.row for r in readings(out)] == ["mark-fig2-literal", "default"]


@pytest.mark.spec("REP-21")
def test_parps_arm_does_not_hold_a_reading_back(tmp_path):
    # No claim reads PARP (C1-C6 read Improved PARP, PAPS, Q-learning and the random walk): a seed whose PARP job
    # is missing is complete, and a seed missing any other arm is not.
    st = study("marks")
    out = tmp_path / "marks"
    _fake_marks(out, {0, 1, 2})
    row = out / "mark-fig2-literal"
    jobs = variant_experiment(st, st.variant("mark-fig2-literal")).jobs()
    (parp0,) = [j for j in jobs if j.seed == 0 and j.method == "parp"]
    (paps1,) = [j for j in jobs if j.seed == 1 and j.method == "paps"]
    job_path(row, parp0).unlink()
    job_path(row, paps1).unlink()
    assert reading("mark-fig2-literal", out).complete == 2  # seeds 0 and 2


@pytest.mark.spec("REP-21")
def test_a_reading_with_no_complete_seed_says_so_and_a_missing_folder_is_named(tmp_path):
    assert sentence(Reading("default", "§2.1's definition", 0, 100, ())) == (
        "Under §2.1's definition: no seed has finished every arm yet (0 of 100)."
    )
    with pytest.raises(FileNotFoundError, match="repository"):
        reading("default", tmp_path / "nowhere")


@pytest.mark.spec("REP-21")
def test_the_committed_readings_read():
    # the repository's own marks study: §2.1's row is the full run, 100 seeds
    s21 = reading("default")
    assert s21.complete == 100 and s21.seeds == 100
    assert sentence(s21).startswith("Under §2.1's definition (the learners' default), on 100 seeds:")


@pytest.mark.spec("REP-21")
def test_the_demo_ends_with_what_four_seeds_cannot_decide_and_the_two_sentences():
    from xol.sim.reproduce.cli import DEMO_AFTER, demo_sentences

    lines = demo_sentences().splitlines()
    assert len(lines) == 2 and lines[0].startswith("- Under Fig. 2 as written") and "§2.1" in lines[1]
    text = DEMO_AFTER.format(sentences=demo_sentences())
    assert "4 seeds" in text and "neither confirm nor refute" in text
    assert text.count("xol reproduce --study marks") == 1 and "which-learner" in text


@pytest.mark.spec("REP-21")
def test_the_readme_gives_the_sentences_of_the_committed_job_files():
    from pathlib import Path

    from xol.sim.reproduce.headline import BEGIN, END, markdown

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    block = readme.split(BEGIN, 1)[1].split(END, 1)[0].strip()
    # run `python -m xol.sim.reproduce.headline --write README.md` after committing job files
    assert block == markdown().strip()
