"""The experiment behind the page *Which learner when* (``xol.sim.which_learner``)."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol
from xol.sim import which_learner as wl
from xol.sim.gym import PRESETS


@pytest.mark.spec("GYM-7")
def test_every_gymnasium_task_is_a_preset_and_every_toy_text_preset_is_a_task():
    # The table covers Gymnasium's toy text: each preset id is trained at least once, through its preset.
    ids = {t.env_id for t in wl.TASKS.values() if t.env_id is not None}
    assert ids == set(PRESETS)
    assert sum(t.world_states is not None for t in wl.TASKS.values()) == 2


def test_the_learners_are_the_registry_s_with_the_paper_s_gamma():
    for label, key, config in wl.LEARNERS.values():
        entry = xol.LEARNERS[key]
        entry.config(**config)  # a configuration the learner accepts (AG-9)
        if "gamma" in config:
            assert label.startswith("Improved PARP γ=")
    assert wl.LEARNERS["iparp-0.8"][2]["gamma"] == xol.PAPER_GAMMA
    marks = {c.get("mark", "s2.1") for _, k, c in wl.LEARNERS.values() if k == "improved_parp"}
    assert marks == {"s2.1", "fig2-literal"}


@settings(max_examples=50, deadline=None)
@given(st.lists(st.booleans(), max_size=40))
def test_pack_and_unpack_are_inverse(wins):
    assert wl.unpack(wl.pack(wins), len(wins)).tolist() == [int(w) for w in wins]


def test_episodes_to_level_counts_to_the_end_of_the_first_window():
    # Window 4 over 0 0 1 1 1 0 …: the windows' means are 0.5 (episodes 1-4), 0.75 (2-5), ...
    wins = [0, 0, 1, 1, 1, 0, 1, 1]
    assert wl.episodes_to_level(wins, 0.5, 4) == 4
    assert wl.episodes_to_level(wins, 0.75, 4) == 5
    assert wl.episodes_to_level(wins, 1.0, 4) is None
    assert wl.episodes_to_level(wins[:3], 0.0, 4) is None  # shorter than one window


def test_the_level_is_halfway_from_random_to_the_best():
    assert wl.task_level({"random": 0.2, "q": 0.6, "paps": 0.5}) == pytest.approx(0.4)
    assert wl.task_level({"random": 0.0, "paps": 1.0}) == pytest.approx(0.5)
    assert wl.task_level({"random": 0.0, "paps": 0.01}) is None  # nobody learns: no level


def _record(task, learner, seed, wins):
    tail = max(1, round(len(wins) * wl.FINAL_FRACTION))
    return {
        "task": task,
        "learner": learner,
        "seed": seed,
        "episodes": len(wins),
        "final_success": float(np.mean(wins[-tail:])),
        "final_penalties": 0.0,
        "steps": 0,
        "cpu_seconds": 1.0,
        "bytes": 0,
        "wins": wl.pack(wins),
    }


def test_summarize_finds_the_level_and_who_reached_it():
    late = [0] * 60 + [1] * 40  # success from episode 61: a window of 20 reaches 0.5 at episode 70
    never = [0] * 100
    recs = [_record("frozenlake4", "q", s, late) for s in range(3)]
    recs += [_record("frozenlake4", "random", s, never) for s in range(3)]
    rows = {r["learner"]: r for r in wl.summarize(recs)}
    assert rows["q"]["level"] == pytest.approx(0.5) and rows["q"]["best"]
    assert rows["q"]["reached"] == 3 and rows["q"]["median_episodes"] == 70
    assert rows["random"]["reached"] == 0 and rows["random"]["median_episodes"] is None
    assert rows["q"]["final_success"] == 1.0 and (rows["q"]["low"], rows["q"]["high"]) == (1.0, 1.0)
    text = wl.table(list(rows.values()))
    assert "**1.00 (1.00–1.00)**" in text and "never (0/3)" in text and "70 (3/3)" in text


@pytest.mark.spec("GYM-4", "WLD-9")
def test_a_short_run_is_a_consistent_record():
    rec = wl.run("cliffwalking", "iparp-0.8", 0, episodes=40)
    wins = wl.unpack(rec["wins"], 40)
    assert rec["episodes"] == 40 and wins.size == 40
    assert rec["final_success"] == pytest.approx(wins[-8:].mean())
    assert rec["steps"] >= 40 * 13  # the shortest way to CliffWalking's goal is 13 steps
    world = wl.run("world-100", "q", 1, episodes=20)
    assert 0.0 <= world["final_success"] <= 1.0
    assert world["final_success"] + world["final_penalties"] == pytest.approx(1.0)  # a trial ends in one of them


def test_run_all_writes_one_file_per_run_and_resumes(tmp_path):
    lines = []
    spent = wl.run_all(["frozenlake4"], ["random", "q"], [0, 1], tmp_path, lines.append, episodes=10)
    files = sorted(p.name for p in (tmp_path / "frozenlake4").iterdir())
    assert files == ["q-seed0.json", "q-seed1.json", "random-seed0.json", "random-seed1.json"]
    assert spent > 0 and len(lines) == 4
    before = (tmp_path / "frozenlake4" / "q-seed0.json").read_text()
    assert wl.run_all(["frozenlake4"], ["random", "q"], [0, 1, 2], tmp_path, lines.append, episodes=10) > 0
    assert len(lines) == 6 and (tmp_path / "frozenlake4" / "q-seed0.json").read_text() == before
    assert [(r["learner"], r["seed"]) for r in wl.load_runs(tmp_path)][:3] == [("q", 0), ("q", 1), ("q", 2)]
    assert json.loads(before)["episodes"] == 10


def test_the_committed_table_is_generated_from_the_committed_runs():
    # The page's table is not pasted by hand: it is what `report` writes from the runs.
    committed = wl.REPORT / "table.md"
    if not committed.exists():
        pytest.skip("no committed report")
    assert committed.read_text() == wl.table(wl.summarize(wl.load_runs())), (
        "run `python -m xol.sim.which_learner report`"
    )
