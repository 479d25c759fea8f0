"""The intervals and tests behind the verdicts: paired t, Newcombe's difference of proportions, Holm (REP-15 … REP-15c).

Two kinds of difference, each with a 95 % interval clipped to the range a
difference of two percentages can take, ``[-100, +100]`` pp, and with the
one-sided p-values that agree with the interval's ends (REP-15a):

* :class:`Comparison`, the mean of per-seed paired differences ``d = a - b``
  with its Student-t interval (:func:`paired`);
* :class:`Proportions`, the difference of two shares of seeds, ``x_a / n_a -
  x_b / n_b``, with Newcombe's hybrid score interval (his method 10, built
  from two Wilson intervals, :func:`newcombe`), and Fisher's exact test
  beside it.

An interval end and a p-value agree: ``low > θ`` holds exactly when
``p_above(θ) < 0.025``, and ``high < θ`` exactly when ``p_below(θ) < 0.025``.
:func:`holm` adjusts a family of p-values (Holm 1979).

Glossary: ``n`` seeds; ``se`` standard error; ``θ`` a threshold (0 or the
margin δ), in percentage points; ``z`` a standard normal quantile.

References
----------
R. G. Newcombe, "Interval estimation for the difference between independent
proportions: comparison of eleven methods", *Statistics in Medicine* 17
(1998) 873–890 (method 10; its example 56/70 − 48/80 gives [0.0524, 0.3339]).
E. B. Wilson, "Probable inference, the law of succession, and statistical
inference", *J. Am. Stat. Assoc.* 22 (1927) 209–212.
S. Holm, "A simple sequentially rejective multiple test procedure",
*Scand. J. Statist.* 6 (1979) 65–70.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from statistics import NormalDist

import numpy as np

__all__ = [
    "LEVEL",
    "RANGE",
    "Comparison",
    "Proportions",
    "paired",
    "wilson",
    "newcombe",
    "fisher_exact",
    "holm",
]

#: One-sided level of each end of a 95 % two-sided interval, and of Holm's procedure (REP-15a).
LEVEL = 0.025

#: The range of a difference of two percentages: intervals are clipped to it (REP-15c).
RANGE = (-100.0, 100.0)

_Z975 = NormalDist().inv_cdf(1 - LEVEL)


def _clip(x: float) -> float:
    return min(RANGE[1], max(RANGE[0], x))


def _t_ppf(q: float, df: int) -> float:
    try:
        from scipy.stats import t

        return float(t.ppf(q, df))
    except ModuleNotFoundError:  # pragma: no cover - scipy is in the sim extra
        return NormalDist().inv_cdf(q)


def _t_cdf(x: float, df: int) -> float:
    """``P(T <= x)`` for Student's t with ``df`` degrees of freedom (precise in the low tail)."""
    try:
        from scipy.stats import t

        return float(t.cdf(x, df))
    except ModuleNotFoundError:  # pragma: no cover - scipy is in the sim extra
        return NormalDist().cdf(x)


@dataclass(frozen=True)
class Comparison:
    """A paired difference across seeds, ``d = a - b``, with its 95 % t interval (REP-15)."""

    #: Mean of ``a`` over the seeds where both are known (NaN if there are none).
    a: float
    #: Mean of ``b`` over the same seeds (NaN if there are none).
    b: float
    #: Mean of the paired differences ``d`` (NaN if there are none).
    mean: float
    #: Standard error of ``mean`` (NaN with fewer than two seeds; 0 if every ``d`` is the same).
    se: float
    #: Low end of the 95 % t interval of ``mean``, clipped to :data:`RANGE` (its low end with < 2 seeds).
    low: float
    #: High end of the 95 % t interval of ``mean``, clipped to :data:`RANGE` (its high end with < 2 seeds).
    high: float
    #: Number of seeds where both ``a`` and ``b`` are known.
    n: int

    @property
    def degenerate(self) -> bool:
        """True if the interval says nothing about spread: fewer than two seeds, or every ``d`` equal."""
        return self.n < 2 or self.se == 0

    def p_above(self, theta: float) -> float:
        """One-sided p-value of ``H0: mean <= θ`` (the paired t-test); below 0.025 exactly when ``low > θ``."""
        return self._p(theta, above=True)

    def p_below(self, theta: float) -> float:
        """One-sided p-value of ``H0: mean >= θ``; below 0.025 exactly when ``high < θ``."""
        return self._p(theta, above=False)

    def _p(self, theta: float, *, above: bool) -> float:
        if self.n < 2:
            return 1.0
        if self.se == 0:  # every seed gives the same difference: the t statistic is ±∞ (or 0/0)
            holds = self.mean > theta if above else self.mean < theta
            return 0.0 if holds else 1.0
        t = (self.mean - theta) / self.se
        return _t_cdf(-t, self.n - 1) if above else _t_cdf(t, self.n - 1)

    def text(self) -> str:
        """The difference and its interval for tables, e.g. ``+3.2 [+1.0, +5.4] (n=4)``."""
        return f"{self.mean:+.1f} [{self.low:+.1f}, {self.high:+.1f}] (n={self.n})"


def paired(a: np.ndarray, b: np.ndarray) -> Comparison:
    """``d = a - b`` over the seeds where both are known, with mean, SE and 95 % t interval (REP-15).

    The interval is clipped to :data:`RANGE` (REP-15c); with fewer than two
    seeds it is the whole range.

    The differences 40, 40, 37 have mean 39, SD √3, SE 1; t(0.975, 2) = 4.303:

    >>> paired(np.array([50.0, 52.0, 48.0]), np.array([10.0, 12.0, 11.0])).text()
    '+39.0 [+34.7, +43.3] (n=3)'
    >>> paired(np.array([100.0, 100.0]), np.array([0.0, 1.0])).high  # the t interval reaches +106.5
    100.0
    """
    ok = ~np.isnan(a) & ~np.isnan(b)
    a, b = a[ok], b[ok]
    n = int(len(a))
    if n == 0:
        nan = float("nan")
        return Comparison(nan, nan, nan, nan, RANGE[0], RANGE[1], 0)
    d = a - b
    mean = float(d.mean())
    if n < 2:
        return Comparison(float(a.mean()), float(b.mean()), mean, float("nan"), RANGE[0], RANGE[1], n)
    se = float(d.std(ddof=1) / math.sqrt(n))
    h = _t_ppf(1 - LEVEL, n - 1) * se
    return Comparison(float(a.mean()), float(b.mean()), mean, se, _clip(mean - h), _clip(mean + h), n)


def wilson(x: int, n: int, z: float = _Z975) -> tuple[float, float]:
    """Wilson's score interval of the proportion ``x / n`` (no continuity correction), as fractions.

    >>> [round(v, 4) for v in wilson(56, 70)]
    [0.6918, 0.877]
    """
    p = x / n
    d = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / d
    half = z / d * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def _newcombe_ends(xa: int, na: int, xb: int, nb: int, z: float) -> tuple[float, float]:
    """Newcombe's method 10 at quantile ``z``, as fractions."""
    pa, pb = xa / na, xb / nb
    la, ua = wilson(xa, na, z)
    lb, ub = wilson(xb, nb, z)
    d = pa - pb
    return d - math.sqrt((pa - la) ** 2 + (ub - pb) ** 2), d + math.sqrt((ua - pa) ** 2 + (pb - lb) ** 2)


def newcombe(xa: int, na: int, xb: int, nb: int) -> tuple[float, float]:
    """The 95 % interval of ``xa / na - xb / nb`` by Newcombe's hybrid score method (method 10), as fractions.

    Independent proportions; each end combines the two Wilson intervals'
    distances from their proportions.

    >>> [round(v, 4) for v in newcombe(56, 70, 48, 80)]  # Newcombe (1998), his example (a)
    [0.0524, 0.3339]
    """
    return _newcombe_ends(xa, na, xb, nb, _Z975)


def fisher_exact(xa: int, na: int, xb: int, nb: int) -> float:
    """Two-sided p-value of Fisher's exact test of ``xa / na`` against ``xb / nb`` (scipy's)."""
    from scipy.stats import fisher_exact as fisher

    return float(fisher([[xa, na - xa], [xb, nb - xb]]).pvalue)


@dataclass(frozen=True)
class Proportions:
    """The difference of two shares of seeds, ``a - b`` in percentage points, with Newcombe's 95 % interval.

    The seeds of the two arms are treated as independent samples (each
    arm's learners draw from their own streams, REP-4).
    """

    #: Seeds counted in ``a`` (e.g. that learned).
    xa: int
    #: Seeds of ``a``.
    na: int
    #: Seeds counted in ``b``.
    xb: int
    #: Seeds of ``b``.
    nb: int

    @property
    def n(self) -> int:
        """The seeds of the smaller arm."""
        return min(self.na, self.nb)

    @property
    def a(self) -> float:
        """The share of ``a``, in %."""
        return 100.0 * self.xa / self.na if self.na else math.nan

    @property
    def b(self) -> float:
        """The share of ``b``, in %."""
        return 100.0 * self.xb / self.nb if self.nb else math.nan

    @property
    def mean(self) -> float:
        """``a - b`` in percentage points."""
        return self.a - self.b

    @property
    def low(self) -> float:
        """Low end of Newcombe's 95 % interval, in pp (the whole range with < 2 seeds in an arm)."""
        return 100.0 * newcombe(self.xa, self.na, self.xb, self.nb)[0] if not self.degenerate else RANGE[0]

    @property
    def high(self) -> float:
        """High end of Newcombe's 95 % interval, in pp."""
        return 100.0 * newcombe(self.xa, self.na, self.xb, self.nb)[1] if not self.degenerate else RANGE[1]

    @property
    def degenerate(self) -> bool:
        """True with fewer than two seeds in an arm."""
        return self.n < 2

    def p_above(self, theta: float) -> float:
        """One-sided p-value of ``a - b <= θ`` read off Newcombe's interval: the level whose interval's low
        end is θ.  Below 0.025 exactly when ``low > θ``; capped at 0.5 (the difference itself is not above θ)."""
        return self._invert(theta, end=0)

    def p_below(self, theta: float) -> float:
        """One-sided p-value of ``a - b >= θ``: the level whose interval's high end is θ (capped at 0.5)."""
        return self._invert(theta, end=1)

    def _invert(self, theta: float, end: int) -> float:
        if self.degenerate:
            return 1.0
        target = theta / 100.0
        sign = 1 if end == 0 else -1  # the low end falls with z, the high end rises

        def beyond(z: float) -> bool:
            return sign * (_newcombe_ends(self.xa, self.na, self.xb, self.nb, z)[end] - target) > 0

        if not beyond(0.0):
            return 0.5
        lo, hi = 0.0, 40.0
        for _ in range(200):  # the end is monotone in z: bisect to the z where it meets θ
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if beyond(mid) else (lo, mid)
        return NormalDist().cdf(-lo)

    def fisher(self) -> float:
        """Fisher's exact two-sided p-value of the two shares (shown beside the interval, not a verdict)."""
        return fisher_exact(self.xa, self.na, self.xb, self.nb)

    def text(self) -> str:
        """E.g. ``-2.0 [-11.8, +7.7] (84/100 vs 86/100 seeds)``."""
        return (
            f"{self.mean:+.1f} [{self.low:+.1f}, {self.high:+.1f}] ({self.xa}/{self.na} vs {self.xb}/{self.nb} seeds)"
        )


def holm(ps: list[float]) -> list[float]:
    """Holm's step-down adjusted p-values, in the order given (Holm 1979).

    Sorted ascending, the ``j``-th of ``m`` is multiplied by ``m - j + 1``
    (``j`` from 1), capped at 1 and made non-decreasing; a hypothesis is
    rejected at level α when its adjusted p-value is below α.

    >>> [round(p, 3) for p in holm([0.01, 0.04, 0.03, 0.005])]
    [0.03, 0.06, 0.06, 0.02]
    """
    m = len(ps)
    order = sorted(range(m), key=lambda i: ps[i])
    out = [1.0] * m
    running = 0.0
    for j, i in enumerate(order):
        running = max(running, min(1.0, (m - j) * ps[i]))
        out[i] = running
    return out
