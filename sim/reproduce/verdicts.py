"""From an interval to a verdict, and a family of verdicts adjusted by Holm's procedure (REP-15, REP-15a).

A *criterion* names two one-sided tests of a difference against thresholds:
the one that confirms the claim and the one that rejects it.  "*a* is
better than *b*" (:data:`BETTER`) is confirmed by ``low > 0`` and rejected
by ``high < δ``; "*a* exceeds *b* by more than δ" (:data:`BY_MARGIN`) is
confirmed by ``low > δ`` and rejected by ``high < δ``; "*a* is no better
than *b*" (:data:`NO_BETTER`) is confirmed by ``high < δ`` and rejected by
``low > 0``.  The confirming test is read first.

Each judged :class:`Part` carries the p-value of the side that decided it
(the confirming side if confirmed, the rejecting side if not supported, the
smaller if inconclusive); :func:`adjust` runs Holm's procedure over every
deciding part of a family of claims at the one-sided level 0.025 and keeps
a part's verdict only if its adjusted p-value is below it, else calls it
inconclusive.

Glossary: ``δ`` the margin, 5 percentage points; ``part`` one tested
difference; ``family`` the tests whose errors Holm bounds together (one
report).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .stats import LEVEL, Comparison, Proportions, holm

#: A difference with its interval: paired t (:class:`~.stats.Comparison`) or Newcombe (:class:`~.stats.Proportions`).
Difference = Comparison | Proportions

__all__ = [
    "MARGIN",
    "MIN_SEEDS",
    "VERDICTS",
    "Criterion",
    "BETTER",
    "BY_MARGIN",
    "NO_BETTER",
    "judge",
    "Part",
    "Claim",
    "combine",
    "agree",
    "adjust",
]

#: δ, in percentage points: differences smaller than this do not count as "better" (REP-15).
MARGIN = 5.0

#: A difference whose seeds all give the same value decides nothing with fewer seeds than this (REP-15c).
MIN_SEEDS = 20

#: Every verdict, in the order of the tables.
VERDICTS = ("confirmed", "not supported", "inconclusive", "too few seeds", "not tested")


@dataclass(frozen=True)
class Criterion:
    """How a difference is judged: the side that confirms and the side that rejects (REP-15).

    A side is ``("low", θ)`` (holds when the interval's low end is above θ)
    or ``("high", θ)`` (holds when its high end is below θ).
    """

    #: Its name in the report.
    name: str
    #: The side that confirms the claim.
    confirm: tuple[str, float]
    #: The side that rejects it (read only if the confirming side does not hold).
    reject: tuple[str, float]


#: "a is better than b": confirmed if the low end is above 0, rejected if the high end is below δ (REP-15).
BETTER = Criterion("better", ("low", 0.0), ("high", MARGIN))
#: "a exceeds b by more than δ": confirmed if the low end is above δ, rejected if the high end is below δ.
BY_MARGIN = Criterion("better by more than δ", ("low", MARGIN), ("high", MARGIN))
#: "a is no better than b": confirmed if the high end is below δ, rejected if the low end is above 0.
NO_BETTER = Criterion("no better", ("high", MARGIN), ("low", 0.0))


def _holds(c: Difference, side: tuple[str, float]) -> bool:
    end, theta = side
    return c.low > theta if end == "low" else c.high < theta


def _p(c: Difference, side: tuple[str, float]) -> float:
    end, theta = side
    return c.p_above(theta) if end == "low" else c.p_below(theta)


def judge(c: Difference, criterion: Criterion, *, v1: bool = False) -> str:
    """The verdict on ``c`` (a :class:`~.stats.Comparison` or :class:`~.stats.Proportions`) by ``criterion``.

    "not tested" without seeds; "too few seeds" if the interval is
    degenerate (fewer than two seeds, or every seed's difference equal) with
    fewer than :data:`MIN_SEEDS` seeds (REP-15c) — unless ``v1``, the rules
    as first fixed, which had no such case (REP-15d).
    """
    if c.n == 0:
        return "not tested"
    if not v1 and c.degenerate and c.n < MIN_SEEDS:
        return "too few seeds"
    if _holds(c, criterion.confirm):
        return "confirmed"
    if _holds(c, criterion.reject):
        return "not supported"
    return "inconclusive"


@dataclass
class Part:
    """One tested difference of a claim, its raw verdict and, once :func:`adjust` ran, Holm's."""

    #: What is compared, e.g. "PAPS − random walk, late success (pp)".
    description: str
    #: The difference with its interval.
    comparison: Difference
    #: How it is judged.
    criterion: Criterion
    #: False for a difference shown beside the claim that does not decide it (C2's other γ).
    decides: bool = True
    #: Holm's verdict (:func:`adjust`); "" until adjusted, and for a part that does not decide.
    holm: str = ""
    #: Holm's adjusted p-value (NaN until adjusted or without a p-value).
    p_holm: float = math.nan

    @property
    def verdict(self) -> str:
        """The raw verdict (REP-15)."""
        return judge(self.comparison, self.criterion)

    @property
    def p(self) -> float:
        """The p-value of the side that decided :attr:`verdict` (NaN for too few seeds or not tested)."""
        v = self.verdict
        if v == "confirmed":
            return _p(self.comparison, self.criterion.confirm)
        if v == "not supported":
            return _p(self.comparison, self.criterion.reject)
        if v == "inconclusive":
            return min(_p(self.comparison, self.criterion.confirm), _p(self.comparison, self.criterion.reject))
        return math.nan


@dataclass
class Claim:
    """One claim, its criterion, the parts behind it, the raw and Holm verdicts, and the verdict as first judged."""

    #: The claim's key, ``"C1"`` to ``"C6"`` (or ``"K1@0.8"`` … beyond the paper).
    id: str
    #: The claim in words.
    text: str
    #: Where the paper makes it (section and figures).
    source: str
    #: How it is judged.
    criterion: str
    #: The parts behind the verdict.
    rows: list
    #: The raw verdict (one of :data:`VERDICTS`).
    verdict: str
    #: Why the claim was not (fully) tested, or when its parts disagree, or ``""``.
    note: str = ""
    #: How the parts combine: ``"all"`` (:func:`combine`) or ``"agree"`` (:func:`agree`).
    rule: str = "all"
    #: The verdict under Holm's procedure across the report's family (:func:`adjust`); "" until then.
    holm: str = ""
    #: The verdict by the criterion fixed before the runs (REP-15d), None where it has not changed.
    v1: str | None = None
    #: The parts of that verdict.
    v1_rows: list = field(default_factory=list)


def combine(verdicts: list[str]) -> str:
    """All parts confirmed: confirmed; any part not supported: not supported; else inconclusive.

    "not tested" parts are left out; if every part left has too few seeds, so has the claim.
    """
    tested = [v for v in verdicts if v != "not tested"]
    if not tested:
        return "not tested"
    if all(v == "too few seeds" for v in tested):
        return "too few seeds"
    if all(v == "confirmed" for v in tested):
        return "confirmed"
    if any(v == "not supported" for v in tested):
        return "not supported"
    return "inconclusive"


def agree(verdicts: list[str]) -> str:
    """The parts' common verdict if they agree, else inconclusive: two metrics of one claim (C2, REP-15b)."""
    tested = {v for v in verdicts if v != "not tested"}
    if not tested:
        return "not tested"
    return tested.pop() if len(tested) == 1 else "inconclusive"


def _rule(rule: str, verdicts: list[str]) -> str:
    return agree(verdicts) if rule == "agree" else combine(verdicts)


def verdict_of(rows: list[Part], rule: str = "all") -> str:
    """A claim's raw verdict from its deciding parts."""
    return _rule(rule, [p.verdict for p in rows if p.decides])


def adjust(claims: list[Claim]) -> int:
    """Holm's procedure over every deciding part with a p-value in ``claims``: set each part's and claim's
    ``holm`` verdict (REP-15a).  Returns the size of the family.

    A part keeps its raw verdict if its Holm-adjusted p-value is below
    :data:`~.stats.LEVEL`, else it is inconclusive; a part without a p-value
    (too few seeds, not tested) keeps its verdict.  The claim's Holm verdict
    combines its parts' as its raw verdict does.
    """
    family = [p for c in claims for p in c.rows if p.decides and not math.isnan(p.p)]
    for part, q in zip(family, holm([p.p for p in family])):
        part.p_holm = q
        part.holm = part.verdict if q < LEVEL else "inconclusive"
    for c in claims:
        for p in c.rows:
            if p.decides and not p.holm:
                p.holm = p.verdict
        deciding = [p.holm for p in c.rows if p.decides]
        c.holm = _rule(c.rule, deciding) if deciding else c.verdict
    return len(family)
