"""§3.3 measured: Improved PARP at γ = 0 against PARP (WLD-14), on the quick preset of ``xol coincide``."""

import csv

import numpy as np
import pytest

from xol import cli
from xol.sim import coincide
from xol.sim.coincide import Case, _Tee, make_learner, run_case, summarise, verdict


@pytest.fixture(scope="module")
def quick():
    """The quick preset: MDP and POMDP of N = 6, 10, 20 (10 seeds each), FrozenLake 4x4 (slippery and
    not) and CliffWalking (3 seeds), 60 trials."""
    return coincide.run("quick", jobs=1)


@pytest.mark.spec("WLD-14", "PARP-3", "IPARP-4", "AG-4")
def test_same_judgment_at_a_state_with_a_candidate_gives_the_same_policy(quick):
    _, worlds = quick
    assert {w["world"] for w in worlds} >= {
        "MDP N=6",
        "MDP N=10",
        "MDP N=20",
        "POMDP N=6",
        "POMDP N=10",
        "POMDP N=20",
        "FrozenLake 4x4",
        "CliffWalking",
    }
    for w in worlds:
        assert w["policy_checks"] > 0, w["world"]  # the property was put to the test in every world
        assert w["policy_mismatches"] == 0, w["world"]
    assert all(w["seeds"] >= 10 for w in worlds if w["world"].startswith(("MDP", "POMDP")))


@pytest.mark.spec("WLD-14")
def test_every_world_agrees_or_names_its_reason(quick):
    _, worlds = quick
    text = coincide.report(worlds, {"trials": 60, "toy_trials": 60})
    for w in worlds:
        assert w["verdict"] != "unexplained", w
        if w["verdict"] != "agree":
            # the report names the world and gives the measured reason
            assert f"- **{w['world']}**:" in text
            assert ("full PRJ judges" in text) or ("have no candidate" in text)
        for key in ("parp_penalty_fraction", "iparp0_penalty_fraction", "state_agreement", "same_sets"):
            assert 0.0 <= w[key] <= 1.0


@pytest.mark.spec("WLD-14", "AG-4", "AG-5")
def test_the_shadow_sees_the_same_experience():
    """Driven by PARP, the shadow Improved PARP has the same PS[+] weights and classes (PSL-2, RAT-2):
    the policies can then differ only through the penalty rules and levels."""
    case = Case("mdp", 10)
    m, k = coincide._space(case, 3)
    tee = _Tee(make_learner("PARP", m, 3, k), make_learner("Improved PARP γ=0", m, 3, k))
    wins = sum(coincide._trials(case, tee, 3, 30))
    assert wins > 0
    assert np.array_equal(tee.main.weights, tee.shadow.weights)
    assert np.array_equal(tee.main.cls, tee.shadow.cls)
    assert tee.shadow_rules == coincide.penalty_rules(tee.shadow, tee.known)
    assert tee.main_rules == tee.main.judgment()[0]


def _rows(parp, iparp):
    """Hand-made trial rows: one per seed and block, success rates given per learner as [seed][block]."""
    out = []
    for name, table in (("PARP", parp), ("Improved PARP γ=0", iparp)):
        for seed, blocks in enumerate(table):
            for b, rate in enumerate(blocks):
                out.append(
                    {
                        "world": "w",
                        "seed": seed,
                        "learner": name,
                        "trial": 10 * (b + 1),
                        "success_rate": rate,
                        "penalty_fraction": 0.5,
                        "same_sets": 1.0,
                        "set_difference": 0.0,
                        "fallback_share": 0.0,
                        "state_agreement": 1.0,
                        "policy_checks": 1,
                        "policy_mismatches": 0,
                    }
                )
    return out


def test_agreement_is_overlap_of_the_intervals():
    # the same values: the intervals are the same, so they overlap
    same = summarise(_rows([[0.2, 0.8]] * 3 + [[0.4, 0.9]] * 3, [[0.2, 0.8]] * 3 + [[0.4, 0.9]] * 3))[0]
    assert same["curves_agree"] and same["blocks_agreeing"] == 2 and same["verdict"] == "agree"
    # the second block: 0.0 in every seed against 1.0 in every seed, no spread: disjoint intervals
    apart = summarise(_rows([[0.5, 0.0]] * 4, [[0.5, 1.0]] * 4))[0]
    assert not apart["curves_agree"] and apart["blocks_agreeing"] == 1
    assert apart["verdict"] == "unexplained"  # the same judgments and no fallback: nothing explains it
    assert (apart["parp_success"], apart["iparp0_success"]) == (0.0, 1.0)


def test_verdict_names_each_reason():
    base = {"curves_agree": False, "state_agreement": 1.0, "parp_fallback_share": 0.0, "iparp0_fallback_share": 0.0}
    assert verdict({**base, "curves_agree": True, "state_agreement": 0.1}) == "agree"
    assert verdict(base) == "unexplained"
    assert verdict({**base, "state_agreement": 0.9}) == "penalty rules differ"
    assert verdict({**base, "iparp0_fallback_share": 0.2}) == "penalty levels differ"
    assert (
        verdict({**base, "state_agreement": 0.9, "parp_fallback_share": 0.2})
        == "penalty rules differ and penalty levels differ"
    )


def test_cli_writes_the_tables(tmp_path, monkeypatch):
    small = ([Case("mdp", 6), Case("CliffWalking-v1")], 2, 1, 20, 10)
    monkeypatch.setitem(coincide.CASES, "quick", small)
    assert cli.main(["coincide", "--quick", "--jobs", "1", "--out", str(tmp_path)]) == 0
    worlds = list(csv.DictReader((tmp_path / "worlds.csv").open()))
    assert [w["world"] for w in worlds] == ["MDP N=6", "CliffWalking"]
    trials = list(csv.DictReader((tmp_path / "trials.csv").open()))
    assert len(trials) == 2 * 2 * 10 + 1 * 2 * 10  # seeds x learners x blocks
    assert "| MDP N=6 | 2 |" in (tmp_path / "report.md").read_text()


def test_run_case_is_deterministic():
    a = run_case((Case("pomdp", 6), 1, 20))
    b = run_case((Case("pomdp", 6), 1, 20))
    assert a == b
