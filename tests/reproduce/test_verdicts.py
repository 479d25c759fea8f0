"""The revised claims, Holm's procedure, Newcombe's interval, clipping and too few seeds (REP-15 … REP-15d).

Every expected value is worked by hand in the comment beside it: the t
quantiles are t(0.975; 2) = 4.3027 and t(0.975; 3) = 3.1824.
"""

import math
from statistics import NormalDist

import numpy as np
import pytest

from xol.sim.reproduce.analysis import evaluate_claims
from xol.sim.reproduce.stats import (
    Comparison,
    Proportions,
    _newcombe_ends,
    fisher_exact,
    holm,
    newcombe,
    paired,
    wilson,
)
from xol.sim.reproduce.verdicts import BETTER, BY_MARGIN, NO_BETTER, Claim, Part, adjust, agree, combine, judge

from .test_claims import rates_from


def curve(first, rest, blocks=4):
    """Per seed: ``first`` in the first block and ``rest`` in every other block (late = the last one)."""
    a = np.tile(np.asarray(rest, float)[:, None], (1, blocks))
    a[:, 0] = first
    return a


def claims_of(arms: dict) -> dict[str, Claim]:
    return {c.id: c for c in evaluate_claims(rates_from(arms))}


IP, RND, PAPS = ("improved_parp", 0.8), ("random", None), ("paps", None)


# --- REP-15: C5 and C6 within the learner, C1 in two parts ---------------------------------------


@pytest.mark.spec("REP-15", "REP-15d")
def test_c5_first_criteria_pass_and_revised_fail_when_the_timeout_rate_stays_flat():
    # IPARP's TimeOut rate stays near 50 %: first − late = 0, 2, −2, 0: mean 0, se = 0.8165, interval
    # ±3.1824 · 0.8165 = ±2.60, whose high end is below δ: not supported (no fall by more than δ).
    # The random walk's 98, 97, 99, 98 minus the late 50, 51, 49, 50 = 48, 46, 50, 48: confirmed by the first.
    c = claims_of(
        {
            IP: {"timeout": curve([50, 53, 47, 50], [50, 51, 49, 50])},
            RND: {"timeout": curve([98, 97, 99, 98], [98, 97, 99, 98])},
        }
    )["C5"]
    assert (c.verdict, c.v1) == ("not supported", "confirmed")
    assert c.rows[0].comparison.high == pytest.approx(2 * 0.0 + 3.182446 * math.sqrt(8 / 3) / 2, abs=1e-4)


@pytest.mark.spec("REP-15", "REP-15d")
def test_c5_revised_pass_and_first_criteria_fail_when_the_random_walk_rarely_times_out():
    # first − late = 35, 38, 32, 36 (mean 35.25): low end far above δ, confirmed; the random walk's late
    # 20, 22, 18, 20 minus IPARP's late 25, 24, 26, 25 = −5, −2, −8, −5 (mean −5): high end below δ.
    c = claims_of(
        {
            IP: {"timeout": curve([60, 62, 58, 61], [25, 24, 26, 25])},
            RND: {"timeout": curve([20, 22, 18, 20], [20, 22, 18, 20])},
        }
    )["C5"]
    assert (c.verdict, c.v1) == ("confirmed", "not supported")


@pytest.mark.spec("REP-15")
def test_c5_needs_a_fall_of_more_than_the_margin():
    # A fall of 3, 4, 3, 4 pp (mean 3.5, se 0.2887, interval [2.58, 4.42]): above 0, below δ: not supported.
    c = paired(np.array([53.0, 54, 53, 54]), np.array([50.0, 50, 50, 50]))
    assert judge(c, BY_MARGIN) == "not supported" and judge(c, BETTER) == "confirmed"


@pytest.mark.spec("REP-15", "REP-15d")
def test_c6_first_criteria_pass_and_revised_fail_when_the_miss_rate_falls():
    # IPARP's miss rate falls from 20, 22, 18, 21 to 2, 1, 3, 2: first − late = 18, 21, 15, 19, low end > 0,
    # high end > δ: not supported.  The random walk's 0, 0, 0, 1 minus 2, 1, 3, 2 = −2, −1, −3, −1: confirmed.
    c = claims_of(
        {
            IP: {"miss": curve([20, 22, 18, 21], [2, 1, 3, 2])},
            RND: {"miss": curve([0, 0, 0, 1], [0, 0, 0, 1])},
        }
    )["C6"]
    assert (c.verdict, c.v1) == ("not supported", "confirmed")


@pytest.mark.spec("REP-15", "REP-15d")
def test_c6_revised_pass_and_first_criteria_fail_when_the_random_walk_misses_more():
    # first − late = 0, 1, −1, 0: mean 0, se 0.408, high end 1.30 < δ: confirmed.  The random walk's late
    # 20, 21, 19, 20 minus 10 = 10, 11, 9, 10: low end 8.7 > 0, high end 11.3 > δ: not supported.
    c = claims_of(
        {
            IP: {"miss": curve([10, 11, 9, 10], [10, 10, 10, 10])},
            RND: {"miss": curve([20, 21, 19, 20], [20, 21, 19, 20])},
        }
    )["C6"]
    assert (c.verdict, c.v1) == ("confirmed", "not supported")


@pytest.mark.spec("REP-15", "REP-15d")
def test_c1_fails_when_papss_own_curve_rises_though_it_ends_level_with_the_random_walk():
    # PAPS − random walk, late: 0, −1, 0, −1: high end < δ, confirmed (the first criteria's verdict);
    # PAPS late − first: 70, 69, 71, 69: low end > 0, not supported; the claim: not supported.
    c = claims_of(
        {
            PAPS: {"success": curve([10, 12, 8, 11], [80, 81, 79, 80])},
            RND: {"success": curve([80, 82, 79, 81], [80, 82, 79, 81])},
        }
    )["C1"]
    assert [p.verdict for p in c.rows] == ["confirmed", "not supported"]
    assert (c.verdict, c.v1) == ("not supported", "confirmed")


@pytest.mark.spec("REP-15")
def test_the_papers_story_is_confirmed_when_the_numbers_tell_it():
    noisy = [0, 1, -1, 0]
    s = {
        ("improved_parp", 0.5): {"success": curve([10, 11, 9, 10], [40, 42, 38, 41])},
        IP: {
            "success": curve([30, 33, 29, 31], [95, 96, 94, 97]),  # every seed learns
            "timeout": curve([70, 72, 69, 71], [5, 4, 6, 5]),  # falls by about 66 pp
            "miss": curve(np.array([15, 14, 16, 14]) + noisy, [15, 14, 16, 14]),  # stays
        },
        ("improved_parp", 1.0): {"success": curve([10, 12, 9, 10], [50, 52, 48, 49])},
        PAPS: {"success": curve([1, 2, 1, 1], [1, 2, 1, 0])},
        ("q_learning", None): {"success": curve([5, 6, 4, 5], [20, 22, 19, 21])},
        RND: {"success": curve([1, 1, 2, 1], [1, 1, 2, 1])},
    }
    claims = claims_of(s)
    assert {cid: c.verdict for cid, c in claims.items()} == dict.fromkeys(
        ["C1", "C2", "C3", "C4", "C5", "C6"], "confirmed"
    )
    assert {cid: c.holm for cid, c in claims.items()} == dict.fromkeys(claims, "confirmed")


# --- REP-15a: p-values that agree with the intervals, and Holm ------------------------------------


@pytest.mark.spec("REP-15a")
def test_p_values_agree_with_the_interval_ends():
    rng = np.random.default_rng(7)
    for _ in range(300):
        n = int(rng.integers(2, 30))
        a, b = rng.normal(rng.uniform(-10, 20), rng.uniform(0.5, 30), n), np.zeros(n)
        c = paired(a, b)
        for theta in (0.0, 5.0):
            assert (c.low > theta) == (c.p_above(theta) < 0.025)
            assert (c.high < theta) == (c.p_below(theta) < 0.025)


@pytest.mark.spec("REP-15a")
def test_the_paired_t_p_value_by_hand():
    # d = 1, 2, 3: mean 2, se 1/√3; for θ = 0, t = 2√3 = 3.4641 with 2 degrees of freedom, whose upper tail
    # is (1 − t/√(t² + 2)) / 2 = (1 − 3.4641/3.7417) / 2 = 0.03709 (Student's t with 2 df in closed form).
    c = paired(np.array([1.0, 2.0, 3.0]), np.zeros(3))
    assert c.p_above(0.0) == pytest.approx((1 - 2 * math.sqrt(3) / math.sqrt(14)) / 2, rel=1e-9)
    assert c.p_above(0.0) > 0.025 and c.low < 0  # the interval [−0.48, 4.48] straddles 0
    # against δ = 5: t = (2 − 5)√3 = −5.196, lower tail (1 − 5.196/√(27 + 2)) / 2 = 0.01754 < 0.025: high < 5
    assert c.p_below(5.0) == pytest.approx((1 - 3 * math.sqrt(3) / math.sqrt(29)) / 2, rel=1e-9)
    assert judge(c, BETTER) == "not supported"


@pytest.mark.spec("REP-15a")
def test_holm_on_a_hand_worked_family():
    # sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1: 0.02, 0.03, 0.06, 0.04 -> running max 0.02, 0.03, 0.06, 0.06
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert holm([0.3, 0.9]) == pytest.approx([0.6, 0.9])  # 0.3 · 2 = 0.6, then max(0.6, 0.9 · 1)
    assert holm([0.8, 0.7]) == pytest.approx([1.0, 1.0])  # capped at 1
    assert holm([]) == []


class _Fixed:
    """A difference with fixed interval ends and p-values, to test the mapping of :func:`adjust` alone."""

    def __init__(self, low, high, p_low, p_high, n=30):
        self.low, self.high, self._p, self.n, self.degenerate = low, high, (p_low, p_high), n, False
        self.a = self.b = self.mean = (low + high) / 2

    def p_above(self, theta):
        return self._p[0]

    def p_below(self, theta):
        return self._p[1]


@pytest.mark.spec("REP-15a")
def test_adjust_keeps_a_verdict_only_if_it_survives_holm():
    # Four tests: confirmed (p 0.005), confirmed (p 0.01), not supported (p 0.02), inconclusive (p 0.3).
    # Holm, m = 4: 0.005·4 = 0.02 < 0.025 kept; 0.01·3 = 0.03 inconclusive; 0.02·2 = 0.04 inconclusive.
    parts = [
        Part("a", _Fixed(1, 9, 0.005, 0.9), BETTER),
        Part("b", _Fixed(1, 9, 0.01, 0.9), BETTER),
        Part("c", _Fixed(-3, 4, 0.6, 0.02), BETTER),
        Part("d", _Fixed(-3, 8, 0.3, 0.4), BETTER),
        Part("shown", _Fixed(1, 9, 0.0, 1.0), BETTER, decides=False),  # not in the family
        Part("few", Comparison(1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 2), BETTER),  # too few seeds: no p-value
    ]
    assert [p.verdict for p in parts] == [
        "confirmed",
        "confirmed",
        "not supported",
        "inconclusive",
        "confirmed",
        "too few seeds",
    ]
    claims = [Claim("X", "", "", "", parts[:2], "confirmed"), Claim("Y", "", "", "", parts[2:], "not supported")]
    assert adjust(claims) == 4
    assert [p.p_holm for p in parts[:4]] == pytest.approx([0.02, 0.03, 0.04, 0.3])
    assert [p.holm for p in parts] == ["confirmed", "inconclusive", "inconclusive", "inconclusive", "", "too few seeds"]
    assert [c.holm for c in claims] == ["inconclusive", "inconclusive"]


@pytest.mark.spec("REP-15a")
def test_every_report_family_holds_the_claims_deciding_tests():
    claims = claims_of({IP: {"success": curve([1, 2, 3, 4], [10, 30, 20, 40])}})
    # C1 two, C2 two (γ = 0.8's mean and seeds; 0.5 and 1.0 only shown), C3 two (0.5, 1.0), C4, C5, C6
    assert sum(1 for c in claims.values() for p in c.rows if p.decides) == 9
    assert [p.decides for p in claims["C2"].rows] == [False, True, False, True]


# --- REP-15b: C2 on both metrics, Newcombe's interval -----------------------------------------


@pytest.mark.spec("REP-15b")
def test_newcombe_method_10_against_the_published_examples():
    # R. G. Newcombe, Statistics in Medicine 17 (1998) 873-890, Table II, method 10 (hybrid score).
    published = {
        (56, 70, 48, 80): (0.0524, 0.3339),
        (9, 10, 3, 10): (0.1705, 0.8090),
        (6, 7, 2, 7): (0.0582, 0.8062),
        (5, 56, 0, 29): (-0.0381, 0.1926),
        (0, 10, 0, 20): (-0.1611, 0.2775),
        (10, 10, 0, 20): (0.6791, 1.0000),
        (10, 10, 0, 10): (0.6075, 1.0000),
    }
    for counts, want in published.items():
        assert newcombe(*counts) == pytest.approx(want, abs=5e-5), counts


@pytest.mark.spec("REP-15b")
def test_newcombes_example_by_hand_from_the_wilson_intervals():
    # 56/70 = 0.8: Wilson [0.6918, 0.8770]; 48/80 = 0.6: [0.4905, 0.7004] (Newcombe's companion paper).
    # low = 0.2 − √((0.8 − 0.6918)² + (0.7004 − 0.6)²) = 0.2 − √(0.011707 + 0.010080) = 0.2 − 0.1476 = 0.0524
    la, ua = wilson(56, 70)
    lb, ub = wilson(48, 80)
    assert (la, ua, lb, ub) == pytest.approx((0.6918, 0.8770, 0.4905, 0.7004), abs=5e-5)
    assert 0.2 - math.sqrt((0.8 - la) ** 2 + (ub - 0.6) ** 2) == pytest.approx(0.0524, abs=5e-5)
    share = Proportions(56, 70, 48, 80)
    assert (share.low, share.high) == pytest.approx((5.24, 33.39), abs=5e-3)  # in percentage points
    assert judge(share, BETTER) == "confirmed"


@pytest.mark.spec("REP-15b", "REP-15a")
def test_newcombe_p_values_are_read_off_the_interval():
    for counts in ((56, 70, 48, 80), (84, 100, 86, 100), (18, 20, 10, 20), (3, 20, 2, 20)):
        s = Proportions(*counts)
        for theta in (0.0, 5.0):
            pa, pb = s.p_above(theta), s.p_below(theta)
            assert (s.low > theta) == (pa < 0.025) and (s.high < theta) == (pb < 0.025)
            for p, end in ((pa, 0), (pb, 1)):
                if p < 0.5:  # at the level p, the interval's end is θ
                    z = NormalDist().inv_cdf(1 - p)
                    assert _newcombe_ends(*counts, z)[end] == pytest.approx(theta / 100, abs=1e-9)


@pytest.mark.spec("REP-15b")
def test_fisher_exact_by_hand():
    # 3 of 4 against 1 of 4: the tables as or less likely than it, with the margins fixed, are those with
    # 3 or 1, and 4 or 0, in the first cell: (16 + 16 + 1 + 1) / 70 = 34 / 70 (Fisher's tea tasting).
    assert fisher_exact(3, 4, 1, 4) == pytest.approx(34 / 70)
    assert fisher_exact(5, 10, 5, 10) == pytest.approx(1.0)


@pytest.mark.spec("REP-15b")
def test_c2_says_when_its_metrics_disagree():
    # γ = 0.8 − PAPS, late success: 2 seeds of 4 learn in each (95, 95, 0, 0 against 95, 95, 5, 5):
    # differences 0, 0, −5, −5 (mean −2.5, se 1.443, interval [−7.09, +2.09]): not supported; the shares, 2/4
    # against 2/4, Wilson [0.15, 0.85] each, Newcombe ±√(0.35² + 0.35²) = ±0.495: inconclusive.
    c = claims_of(
        {IP: {"success": curve([0, 0, 0, 0], [95, 95, 0, 0])}, PAPS: {"success": curve([0, 0, 0, 0], [95, 95, 5, 5])}}
    )["C2"]
    mean, share = (p for p in c.rows if p.decides)
    assert (mean.verdict, share.verdict, c.verdict, c.v1) == (
        "not supported",
        "inconclusive",
        "inconclusive",
        "not supported",
    )
    assert "the metrics disagree" in c.note and "seeds learned inconclusive" in c.note
    assert (share.comparison.xa, share.comparison.xb) == (2, 2)
    assert (share.comparison.low, share.comparison.high) == pytest.approx((-49.5, 49.5), abs=0.05)
    assert agree(["confirmed", "confirmed"]) == "confirmed" and agree(["confirmed", "inconclusive"]) == "inconclusive"


# --- REP-15c: clipping, too few seeds ------------------------------------------------------


@pytest.mark.spec("REP-15c")
def test_intervals_are_clipped_to_the_range_of_a_difference():
    # 100, 100 minus 0, 1: d = 100, 99, mean 99.5, se 0.5, half 12.706 · 0.5 = 6.35: [93.1, 105.9] -> high 100
    c = paired(np.array([100.0, 100.0]), np.array([0.0, 1.0]))
    assert c.low == pytest.approx(99.5 - 12.7062 * 0.5, abs=1e-3) and c.high == 100.0
    c = paired(np.array([0.0, 0.0]), np.array([100.0, 99.0]))
    assert c.low == -100.0
    one = paired(np.array([50.0]), np.array([10.0]))
    assert (one.low, one.high) == (-100.0, 100.0)  # one seed: the whole range
    assert "+105.9" not in paired(np.array([100.0, 100.0]), np.array([0.0, 1.0])).text()


@pytest.mark.spec("REP-15c")
def test_a_difference_without_spread_and_few_seeds_decides_nothing():
    two = paired(np.array([0.0, 0.0]), np.array([0.0, 0.0]))  # the tiny study's case: a zero-variance C4
    assert two.degenerate and judge(two, BETTER) == "too few seeds" and judge(two, NO_BETTER) == "too few seeds"
    assert judge(two, BETTER, v1=True) == "not supported"  # what the first rules said
    assert judge(paired(np.array([50.0]), np.array([10.0])), BETTER) == "too few seeds"
    many = paired(np.zeros(20), np.zeros(20))  # 20 seeds alike: the point interval stands
    assert judge(many, NO_BETTER) == "confirmed" and many.p_below(5.0) == 0.0
    assert judge(paired(np.zeros(19), np.zeros(19)), NO_BETTER) == "too few seeds"
    assert combine(["too few seeds", "too few seeds"]) == "too few seeds"
    assert combine(["too few seeds", "confirmed"]) == "inconclusive"


@pytest.mark.spec("REP-15", "REP-15a", "REP-15d")
def test_the_report_gives_raw_holm_and_first_verdicts_with_a_legend():
    from xol.sim.reproduce.report import claims_section

    claims = evaluate_claims(
        rates_from(
            {
                IP: {"timeout": curve([50, 53, 47, 50], [50, 51, 49, 50])},
                RND: {"timeout": curve([98, 97, 99, 98], [98, 97, 99, 98])},
            }
        )
    )
    text = "\n".join(claims_section(claims))
    assert "| claim | paper | verdict | under Holm | first criteria |" in text
    assert "| C5 | §4.2, Fig. 8 | **not supported** | " in text and text.count("| C") >= 6
    assert "\n- C5: Learning shows in the TimeOut rate.\n" in text  # the legend under the table
    assert "First criteria (REP-15d)" in text and "random walk − Improved PARP γ=0.8, late TimeOut rate" in text
    family = sum(1 for c in claims for p in c.rows if p.decides and not math.isnan(p.p))
    assert f"the {family} tests of this report" in text


@pytest.mark.spec("REP-15a", "REP-15d")
def test_holm_on_the_first_criteria_gives_the_issues_count_on_the_committed_study():
    """Issue 29: under Holm, 25 of the 93 decided cells of the sensitivity study's 20 rows (first criteria)
    become inconclusive, every C3 "not supported" among them; recomputed here from the committed job files."""
    from pathlib import Path

    from xol.sim.reproduce.study import study
    from xol.sim.reproduce.study_report import study_rows

    out = Path(__file__).resolve().parents[2] / "sim/reproduce/example/sensitivity"
    rows = [r for r in study_rows(study("sensitivity"), out) if r.variant.name != "q-discount-0.999"]
    assert len(rows) == 20
    first = []
    for r in rows:
        for c in r.claims:
            parts = [Part(p.description, p.comparison, p.criterion) for p in c.v1_rows]
            first.append(Claim(c.id, "", "", "", parts, c.v1 or "not tested"))
    adjust(first)
    decided = [c for c in first if c.verdict in ("confirmed", "not supported")]
    lost = [c for c in decided if c.holm == "inconclusive"]
    assert (len(first), len(decided), len(lost)) == (120, 93, 25)
    assert all(c.holm == "inconclusive" for c in first if c.id == "C3")
