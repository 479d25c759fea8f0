"""The keepaway experiment's checks and its answer to the question, each a verdict that can fail (KEEP-20).

The experiment's check is the ordering the keepaway literature publishes
(Stone, Sutton & Kuhlmann 2005, SSK05): always hold about as long as random,
both shorter than the hand-coded policy, the learned policy longer, and
Sarsa's curve rising severalfold over tens of simulated hours.  Each is
judged here on the seeds' end windows (the mean duration of each seed's
last 1000 episodes), with a 95 % interval, as one of

- ``"holds"``: the interval lies on the claimed side;
- ``"fails"``: it lies wholly on the other side;
- ``"undecided"``: it straddles the boundary (or there are too few seeds).

The boundaries, fixed before the full run:

- *about as long* (hold ≈ random): the difference lies within ±1 s, an
  equivalence margin of a tenth of the hand-coded policy's duration (two
  one-sided intervals at 95 %, i.e. the 90 % interval inside the margin);
- *shorter* / *longer*: the Welch interval of the difference excludes 0;
- *severalfold*: Sarsa's end window over its window at the first simulated
  hour is at least 2 (the t interval of the per-seed ratios above 2).

The question (:data:`xol.sim.keepaway.experiment.QUESTION`) is answered
with the same numbers: whether Improved PARP's window reached the
hand-coded duration, on how many seeds and when, against Sarsa's, and its
end window as a share of the hand-coded duration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["MARGIN_SECONDS", "SEVERALFOLD", "Check", "checks", "answer", "checks_markdown"]

#: The equivalence margin of "about as long" (seconds).
MARGIN_SECONDS = 1.0
#: What "severalfold" means: the end window at least this many times the first hour's.
SEVERALFOLD = 2.0


@dataclass(frozen=True)
class Check:
    """One check: what it says, the estimate with its interval, the verdict."""

    #: What is checked, in words.
    says: str
    #: The estimate (seconds, or a ratio).
    estimate: float
    #: The interval's lower end (nan with too few seeds).
    low: float
    #: The interval's upper end (nan with too few seeds).
    high: float
    #: ``"holds"``, ``"fails"`` or ``"undecided"``.
    verdict: str


def _welch(a: list[float], b: list[float], confidence: float) -> tuple[float, float, float]:
    """``mean(a) - mean(b)`` and its Welch interval (nan ends with fewer than two values a side)."""
    from scipy import stats

    est = float(np.mean(a) - np.mean(b))
    if len(a) < 2 or len(b) < 2 or (np.std(a) == 0 and np.std(b) == 0):
        return est, math.nan, math.nan
    ci = stats.ttest_ind(a, b, equal_var=False).confidence_interval(confidence)
    return est, float(ci.low), float(ci.high)


def _greater(says: str, a: list[float], b: list[float]) -> Check:
    """``a`` longer than ``b``: the 95 % Welch interval of the difference above 0."""
    est, lo, hi = _welch(a, b, 0.95)
    verdict = "undecided" if math.isnan(lo) else "holds" if lo > 0 else "fails" if hi < 0 else "undecided"
    return Check(says, est, lo, hi, verdict)


def _about(says: str, a: list[float], b: list[float], margin: float = MARGIN_SECONDS) -> Check:
    """``a`` about as long as ``b``: the 90 % interval inside ``±margin`` (TOST at 5 %); outside it: fails."""
    est, lo, hi = _welch(a, b, 0.90)
    if math.isnan(lo):
        verdict = "undecided"
    elif -margin < lo and hi < margin:
        verdict = "holds"
    elif lo >= margin or hi <= -margin:
        verdict = "fails"
    else:
        verdict = "undecided"
    return Check(says, est, lo, hi, verdict)


def _ratio_at_least(says: str, ratios: list[float], bound: float) -> Check:
    """The mean of ``ratios`` at least ``bound``: the 95 % t interval above it; below it: fails."""
    from .experiment import _interval  # the report's t interval (KEEP-18); imported here: experiment imports us

    est, half = _interval(ratios)
    if math.isnan(half) or half == 0:
        return Check(says, est, math.nan, math.nan, "undecided")
    lo, hi = est - half, est + half
    verdict = "holds" if lo >= bound else "fails" if hi < bound else "undecided"
    return Check(says, est, lo, hi, verdict)


def checks(summary: dict) -> list[Check]:
    """The published ordering's checks on a report's numbers (:func:`~xol.sim.keepaway.experiment.summarise`).

    Only the checks whose arms are in ``summary`` are made.  The learned
    policy is Sarsa's (the literature's learner).
    """
    arms = summary["arms"]
    end = {arm: a["per_seed_end"] for arm, a in arms.items()}
    out = []
    if "hold" in end and "random" in end:
        out.append(_about("always hold about as long as random (within ±1 s)", end["hold"], end["random"]))
    for low in ("hold", "random"):
        if low in end and "hand" in end:
            out.append(_greater(f"hand-coded longer than {low}", end["hand"], end[low]))
    if "sarsa" in end and "hand" in end:
        out.append(_greater("Sarsa (learned) longer than hand-coded", end["sarsa"], end["hand"]))
    if "sarsa" in arms and 1 in arms["sarsa"]["window_by_hour"]:
        first = arms["sarsa"].get("per_seed_first_hour")
        if first:
            ratios = [e / f for e, f in zip(end["sarsa"], first) if f > 0]
            out.append(
                _ratio_at_least(f"Sarsa's window rises at least {SEVERALFOLD:g}-fold from hour 1", ratios, SEVERALFOLD)
            )
    return out


def answer(summary: dict, learner: str = "improved_parp", against: str = "sarsa") -> list[str]:
    """The question's answer, in sentences computed from ``summary`` (KEEP-20)."""
    arms, ref = summary["arms"], summary.get("reference_seconds")
    if learner not in arms or ref is None:
        return [f"Not answered: the report has no {learner} arm or no hand-coded reference."]
    out = []
    for arm in (learner, against):
        if arm not in arms:
            continue
        reached = [h for h in arms[arm]["reached_reference_at_hours"].values() if h is not None]
        n = len(arms[arm]["seeds"])
        when = f", after {min(reached):.1f}–{max(reached):.1f} simulated hours" if reached else ""
        m, half = arms[arm]["window_at_end"]
        share = m / ref
        out.append(
            f"{arm}: reached the hand-coded {ref:.2f} s on {len(reached)} of {n} seeds{when}; "
            f"its end window is {m:.2f} s ± {half:.2f} ({share:.0%} of hand-coded)."
        )
    if against in arms:
        c = _greater(
            f"{learner} longer than {against} at the end", arms[learner]["per_seed_end"], arms[against]["per_seed_end"]
        )
        ends = "too few seeds" if math.isnan(c.low) else f"[{c.low:+.2f}, {c.high:+.2f}]"
        out.append(f"{c.says}: {c.estimate:+.2f} s {ends}, {c.verdict}.")
    return out


def checks_markdown(summary: dict) -> list[str]:
    """The checks and the answer as Markdown lines, for the report."""
    lines = [
        "## The published ordering (SSK05), checked",
        "",
        "End windows per seed; ≈ is a ±1 s equivalence margin (90 % interval inside it), < a 95 % Welch",
        "interval above 0, severalfold a per-seed ratio of at least 2 (sim/keepaway/checks.py, KEEP-20).",
        "",
        "| check | estimate | interval | verdict |",
        "|---|---|---|---|",
    ]
    for c in checks(summary):
        ends = "too few seeds" if math.isnan(c.low) else f"[{c.low:+.2f}, {c.high:+.2f}]"
        lines.append(f"| {c.says} | {c.estimate:+.2f} | {ends} | {c.verdict} |")
    lines += ["", "## The question, answered", ""]
    lines += [f"- {s}" for s in answer(summary)]
    lines.append("")
    return lines
