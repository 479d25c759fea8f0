"""The questions of the beyond-the-paper experiments, judged row against baseline (spec/beyond.md BEX-3, BEX-4).

Two studies ask what the paper's §4.2 could not try:

* ``kinds``: do penalty kinds kept apart (KIND-1 … KIND-7) lower the miss
  and short-pass rates while the success rate holds?  Each row (an order of
  importance) is set against the baseline, the paper's learner with the
  three penalties merged, at every γ of the sweep (the paper's 0.8 and the
  full run's best, 0.5): K1 (miss), K2 (short pass), K3 (success holds).
* ``parp-level`` (a reading, not beyond the paper; spec/reproduce.md STU-8):
  does PARP's level as the Wilson lower bound (L-3 (c)) do worse (L1) or
  better (L2) than the point estimate (L-3 (b)) on the paper's task?
* ``schedules``: does a γ that falls while learning (GAM-1 … GAM-4) learn
  faster than a constant γ, and end as well?  Each row (a schedule) is set
  against every constant γ of the baseline: S1 (early success), S2 (late
  success holds).

The criteria are REP-15's, fixed before any run: paired by seed, 95 %
Student-t interval, δ = 5 percentage points; "better" is confirmed when the
interval's low end is above 0 and not supported when its high end is below
δ; "no better" is confirmed when the high end is below δ and not supported
when the low end is above 0.  A study adjusts them across its rows by
Holm's procedure, as it does the paper's claims (REP-15a).
"""

from __future__ import annotations

from .analysis import Claim, Rates, early, late, paired
from .experiment import gamma_text
from .verdicts import BETTER, NO_BETTER, Part

__all__ = ["BEYOND_CLAIMS", "evaluate_kinds", "evaluate_levels", "evaluate_schedules", "not_tested"]

_KINDS_SOURCE = "§4.2: “we should not give the same penalty to the different types of behaviors”"
_LEVEL_SOURCE = "§2.2: “The penalty level is estimated by interval estimation of transition probability”"
_GAMMA_SOURCE = "§4.2: “we should change γ dynamically … set γ large to get a goal in the initial phase”"

#: The questions, each ``(text, source, criterion)``, fixed before any run (BEX-3, BEX-4).
BEYOND_CLAIMS = {
    "K1": (
        "Penalty kinds kept apart lower the miss rate.",
        _KINDS_SOURCE,
        "late miss rate, one kind (the baseline) − kinds apart, paired by seed: confirmed if the 95 % "
        "interval's low end is above 0; not supported if its high end is below δ = 5 pp.",
    ),
    "K2": (
        "Penalty kinds kept apart lower the short-pass rate.",
        _KINDS_SOURCE,
        "late short-pass rate, one kind − kinds apart, judged as K1.",
    ),
    "K3": (
        "With kinds kept apart the success rate holds.",
        _KINDS_SOURCE,
        "late success rate, one kind − kinds apart: confirmed if the interval's high end is below δ (success "
        "does not fall by δ or more); not supported if its low end is above 0.",
    ),
    "S1": (
        "A γ schedule learns faster than a constant γ.",
        _GAMMA_SOURCE,
        "early success rate (mean of the first half of the blocks), schedule − constant γ: confirmed if the "
        "interval's low end is above 0; not supported if its high end is below δ.",
    ),
    "S2": (
        "With a γ schedule the final success rate holds.",
        _GAMMA_SOURCE,
        "late success rate, constant γ − schedule: confirmed if the interval's high end is below δ; not "
        "supported if its low end is above 0.",
    ),
    "L1": (
        "PARP under the Wilson lower bound does no worse than under the point estimate.",
        _LEVEL_SOURCE,
        "late success rate, point − Wilson lower, paired by seed: confirmed if the interval's high end is below "
        "δ; not supported if its low end is above 0.",
    ),
    "L2": (
        "PARP under the Wilson lower bound does no better than under the point estimate.",
        _LEVEL_SOURCE,
        "late success rate, Wilson lower − point: judged as L1.  L1 and L2 both confirmed: the readings are "
        "equal within δ and behaviour does not decide between them.",
    ),
}


def _claim(cid: str, suffix: str, rows: list, note: str = "") -> Claim:
    """The question ``cid`` at ``suffix`` judged on its one part (or not tested without one)."""
    text, source, criterion = BEYOND_CLAIMS[cid]
    verdict = rows[0].verdict if rows else "not tested"
    return Claim(f"{cid}@{suffix}", text, source, criterion, rows, verdict, note)


def not_tested(ids: list[str], note: str) -> list[Claim]:
    """Every claim of ``ids`` (``"K1@0.8"`` …) as not tested, with ``note``: the baseline row, set against itself."""
    out = []
    for cid in ids:
        base, _, suffix = cid.partition("@")
        out.append(_claim(base, suffix, [], note))
    return out


def evaluate_kinds(base: Rates, row: Rates, gammas: tuple) -> list[Claim]:
    """K1–K3 at each γ of ``gammas``: the baseline's Improved PARP (one kind) against the row's (kinds apart)."""
    out = []
    for g in gammas:
        one, apart = base.arm("improved_parp", g), row.arm("improved_parp", g)
        suffix = gamma_text(g)
        if one is None or apart is None:
            for cid in ("K1", "K2", "K3"):
                out.append(_claim(cid, suffix, [], f"needs Improved PARP γ = {suffix} in both rows"))
            continue
        for cid, rate, criterion in (
            ("K1", "miss", BETTER),
            ("K2", "short_pass", BETTER),
            ("K3", "success", NO_BETTER),
        ):
            c = paired(late(one[rate]), late(apart[rate]))
            what = f"one kind − kinds apart, γ={suffix}, late {rate.replace('_', '-')} rate (pp)"
            out.append(_claim(cid, suffix, [Part(what, c, criterion)]))
    return out


def evaluate_schedules(base: Rates, row: Rates, arm: tuple, gammas: tuple) -> list[Claim]:
    """S1 and S2 against each constant γ of ``gammas``: the row's scheduled ``arm`` against the baseline's arms."""
    out = []
    scheduled = row.arm(*arm)
    for g in gammas:
        constant = base.arm("improved_parp", g)
        suffix = gamma_text(g)
        if constant is None or scheduled is None:
            for cid in ("S1", "S2"):
                out.append(_claim(cid, suffix, [], "needs the scheduled arm and the constant γ"))
            continue
        c = paired(early(scheduled["success"]), early(constant["success"]))
        out.append(_claim("S1", suffix, [Part(f"schedule − γ={suffix}, early success (pp)", c, BETTER)]))
        c = paired(late(constant["success"]), late(scheduled["success"]))
        out.append(_claim("S2", suffix, [Part(f"γ={suffix} − schedule, late success (pp)", c, NO_BETTER)]))
    return out


def evaluate_levels(base: Rates, row: Rates) -> list[Claim]:
    """L1 and L2: the baseline's PARP (the point estimate) against the row's (the Wilson lower bound), STU-8."""
    point, lower = base.arm("parp"), row.arm("parp")
    if point is None or lower is None:
        return [_claim(cid, "parp", [], "needs PARP in both rows") for cid in ("L1", "L2")]
    return [
        _claim(
            "L1",
            "parp",
            [
                Part(
                    "point − Wilson lower, late success (pp)",
                    paired(late(point["success"]), late(lower["success"])),
                    NO_BETTER,
                )
            ],
        ),
        _claim(
            "L2",
            "parp",
            [
                Part(
                    "Wilson lower − point, late success (pp)",
                    paired(late(lower["success"]), late(point["success"])),
                    NO_BETTER,
                )
            ],
        ),
    ]
