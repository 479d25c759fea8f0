"""The keepaway report's checks of the published ordering and its answer (KEEP-20): verdicts that can fail."""

import math

import pytest

from xol.sim.keepaway.checks import answer, checks, checks_markdown


def _arm(end, first=None, reached=None, hours=30.0):
    n = len(end)
    mean = sum(end) / n
    return {
        "seeds": list(range(n)),
        "per_seed_end": list(end),
        "per_seed_first_hour": list(first) if first else None,
        "window_by_hour": {1: (0.0, 0.0)},
        "window_at_end": (mean, 0.1),
        "reached_reference_at_hours": dict(enumerate(reached or [None] * n)),
        "hours": hours,
    }


def _summary(**arms):
    return {"arms": arms, "reference_seconds": 9.6}


@pytest.mark.spec("KEEP-20")
def test_about_as_long_holds_inside_the_margin_and_fails_far_outside_it():
    # hold - random = -0.5 s; each side's sd is 0.163, so the Welch se is 0.115 on about 6 df and the 90 %
    # interval is about -0.5 +- 0.22: inside +-1 s, so "about as long" holds.
    s = _summary(hold=_arm([4.0, 4.0, 4.2, 3.8]), random=_arm([4.5, 4.3, 4.7, 4.5]))
    (c,) = [c for c in checks(s) if c.says.startswith("always hold")]
    assert c.verdict == "holds" and math.isclose(c.estimate, -0.5) and -1 < c.low < c.high < 1
    # 3 s apart with the same spread: the interval lies wholly beyond the margin
    s = _summary(hold=_arm([4.0, 4.0, 4.2, 3.8]), random=_arm([7.0, 6.8, 7.2, 7.0]))
    (c,) = [c for c in checks(s) if c.says.startswith("always hold")]
    assert c.verdict == "fails"


@pytest.mark.spec("KEEP-20")
def test_longer_fails_when_the_learned_policy_is_shorter_and_is_undecided_when_it_straddles():
    hand = [9.5, 9.7, 9.6, 9.6]
    s = _summary(hand=_arm(hand), sarsa=_arm([5.8, 6.0, 5.6, 5.8]))
    (c,) = [c for c in checks(s) if c.says.startswith("Sarsa (learned)")]
    assert c.verdict == "fails" and c.high < 0
    s = _summary(hand=_arm(hand), sarsa=_arm([7.6, 11.6, 9.6, 9.6]))  # same mean, wide spread
    (c,) = [c for c in checks(s) if c.says.startswith("Sarsa (learned)")]
    assert c.verdict == "undecided" and c.low < 0 < c.high


@pytest.mark.spec("KEEP-20")
def test_severalfold_is_judged_on_the_per_seed_ratios():
    hand = [9.5, 9.7, 9.6, 9.6]
    # ratios 3.0, 3.2, 2.8, 3.0: mean 3, interval about 3 +- 0.26, above 2
    s = _summary(hand=_arm(hand), sarsa=_arm([12.0, 12.8, 11.2, 12.0], first=[4.0] * 4))
    (c,) = [c for c in checks(s) if "fold" in c.says]
    assert c.verdict == "holds" and math.isclose(c.estimate, 3.0)
    # ratios about 1.4: below 2 with the whole interval
    s = _summary(hand=_arm(hand), sarsa=_arm([5.6, 5.8, 5.4, 5.6], first=[4.0] * 4))
    (c,) = [c for c in checks(s) if "fold" in c.says]
    assert c.verdict == "fails"


@pytest.mark.spec("KEEP-20")
def test_the_answer_counts_the_seeds_that_reached_the_hand_coded_duration():
    s = _summary(
        improved_parp=_arm([4.8, 4.9, 4.7], reached=[None, None, None]),
        sarsa=_arm([10.0, 9.9, 9.8], reached=[20.5, None, 25.0]),
    )
    text = answer(s)
    assert text[0].startswith("improved_parp: reached the hand-coded 9.60 s on 0 of 3 seeds;")
    assert "50% of hand-coded" in text[0]
    assert "on 2 of 3 seeds, after 20.5–25.0 simulated hours" in text[1]
    assert text[2].endswith("fails.")  # Improved PARP shorter than Sarsa, wholly
    assert any(line.startswith("## The question") for line in checks_markdown(s))
