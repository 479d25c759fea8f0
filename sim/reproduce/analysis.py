"""From the per-job results to block rates, the summary CSV and the verdicts on the paper's claims (REP-6, REP-15).

Everything here is regenerated from the job files alone, so a resumed run,
a rerun and an uninterrupted run give the same tables (REP-11).

Glossary: ``arm`` a (method, gamma) pair; ``B`` blocks per job; ``late``
the mean of a seed's last ``K = max(1, ceil(B / 4))`` blocks, ``early`` the
mean of its first ``max(1, ceil(B / 2))`` blocks; ``d`` a per-seed paired
difference; ``δ`` the margin of 5 percentage points.
"""

from __future__ import annotations

import csv
import io
import math
import warnings
from dataclasses import dataclass

import numpy as np

from .experiment import Experiment, gamma_text, method_label
from .jobs import OUTCOME_KINDS

__all__ = [
    "RATES",
    "Rates",
    "collect",
    "summary_csv",
    "blocks_csv",
    "late",
    "early",
    "paired",
    "Comparison",
    "MARGIN",
    "CLAIMS",
    "SeedSpread",
    "seed_spread",
    "LEARNED",
    "evaluate_claims",
    "Claim",
    "final_table",
    "throughput",
    "memory_table",
]

#: The rates of each block, by their name in tables and plots, and the outcome counted (REP-6).
#: "miss" is the paper's miss of pass behaviour (Fig. 9): the ball reached the opponent.
RATES = {"success": "success", "timeout": "timeout", "miss": "intercept", "short_pass": "short_pass"}

#: δ, in percentage points: differences smaller than this do not count as "better" (REP-15).
MARGIN = 5.0


@dataclass
class Rates:
    """Block rates of every arm: ``values[arm][rate]`` is an ``(n_seeds, B)`` array in percent.

    Rows follow ``seeds``; a seed without a finished job, and the blocks a
    PARP job did not reach (REP-9), are NaN.
    """

    #: The sweep the rates were collected for.
    exp: Experiment
    #: The sweep's seeds, one row of each array per seed, in this order.
    seeds: tuple
    #: ``{(method, gamma): {rate name: (n_seeds, B) array of percentages}}``, one entry per arm.
    values: dict
    #: The ``{job: result}`` mapping the rates were computed from.
    results: dict

    @property
    def blocks(self) -> int:
        """Number of blocks per job, ``B`` (the arrays' second dimension)."""
        return self.exp.job.blocks

    def arm(self, method: str, gamma: float | None = None) -> dict | None:
        """The ``{rate name: array}`` of the arm ``(method, gamma)``; None if the sweep has no such arm.

        ``gamma`` is None for the methods that take no gamma.
        """
        return self.values.get((method, gamma))

    def x(self) -> np.ndarray:
        """The trial count at the end of each block (the paper's horizontal axis)."""
        return np.arange(1, self.blocks + 1) * self.exp.job.block


def collect(exp: Experiment, results: dict) -> Rates:
    """Block rates from ``{job: result}`` (REP-6)."""
    seeds = exp.seeds
    row = {s: i for i, s in enumerate(seeds)}
    B = exp.job.blocks
    values = {}
    for arm in exp.arms():
        values[arm] = {name: np.full((len(seeds), B), np.nan) for name in RATES}
    for job, res in results.items():
        arm = (job.method, job.gamma)
        if arm not in values or job.seed not in row:
            continue
        for b, block in enumerate(res["blocks"]):
            for name, kind in RATES.items():
                values[arm][name][row[job.seed], b] = 100.0 * block[kind] / block["trials"]
    return Rates(exp, seeds, values, results)


def _fmt(v: float) -> str:
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.4f}"


def summary_csv(rates: Rates) -> str:
    """The summary CSV: per arm and block, each rate's mean, standard error, min and max across seeds."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    head = ["method", "gamma", "block", "trials", "n_seeds"]
    for name in RATES:
        head += [f"{name}_mean", f"{name}_se", f"{name}_min", f"{name}_max"]
    w.writerow(head)
    for (method, gamma), arrays in rates.values.items():
        for b, trials in enumerate(rates.x()):
            col = arrays["success"][:, b]
            n = int(np.sum(~np.isnan(col)))
            line = [method, "" if gamma is None else f"{gamma:g}", b + 1, int(trials), n]
            for name in RATES:
                v = arrays[name][:, b]
                v = v[~np.isnan(v)]
                if len(v):
                    se = float(np.std(v, ddof=1) / math.sqrt(len(v))) if len(v) > 1 else float("nan")
                    line += [_fmt(float(v.mean())), _fmt(se), _fmt(float(v.min())), _fmt(float(v.max()))]
                else:
                    line += ["", "", "", ""]
            w.writerow(line)
    return buf.getvalue()


def blocks_csv(rates: Rates) -> str:
    """Block counts per job: one line per (method, gamma, seed, block)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["method", "gamma", "seed", "block", "trials", *OUTCOME_KINDS, "decisions", "steps"])
    for job in sorted(rates.results, key=lambda j: (j.seed, j.method, j.gamma or 0)):
        res = rates.results[job]
        for b, block in enumerate(res["blocks"]):
            w.writerow(
                [
                    job.method,
                    "" if job.gamma is None else f"{job.gamma:g}",
                    job.seed,
                    b + 1,
                    block["trials"],
                    *(block[k] for k in OUTCOME_KINDS),
                    block["decisions"],
                    block["steps"],
                ]
            )
    return buf.getvalue()


def late(a: np.ndarray) -> np.ndarray:
    """Per seed, the mean of the last ``K = max(1, ceil(B / 4))`` blocks (REP-15)."""
    k = max(1, math.ceil(a.shape[1] / 4))
    return _row_means(a[:, -k:])


@dataclass(frozen=True)
class SeedSpread:
    """How one arm's late success is spread over its seeds (REP-17a).

    Outcomes per seed are close to all-or-nothing in this task, so a mean
    alone hides whether every seed learned a little or some seeds learned
    fully and others not at all.
    """

    #: Seeds with a finished job.
    n: int
    #: Mean of the seeds' late success, in %.
    mean: float
    #: Median of the seeds' late success, in %.
    median: float
    #: Seeds whose late success is at least 90 % (learned).
    learned: int
    #: Seeds whose late success is at most 10 % (stuck).
    stuck: int
    #: ``(seed, late success)`` of every finished seed, in seed order.
    values: tuple


#: A seed's late success at or above this is "learned", at or below 100 minus it "stuck" (REP-17a).
LEARNED = 90.0


def seed_spread(rates: Rates, arm: tuple) -> SeedSpread:
    """The per-seed distribution of ``arm``'s late success (REP-17a).

    >>> import numpy as np
    >>> from xol.sim.reproduce.experiment import PRESETS
    >>> success = np.array([[0., 100.], [0., 0.], [50., 95.]])
    >>> r = Rates(PRESETS["test"], (0, 1, 2), {("random", None): {"success": success}}, {})
    >>> seed_spread(r, ("random", None))
    SeedSpread(n=3, mean=65.0, median=95.0, learned=2, stuck=1, values=((0, 100.0), (1, 0.0), (2, 95.0)))
    """
    v = late(rates.values[arm]["success"])
    known = [(seed, float(x)) for seed, x in zip(rates.seeds, v.tolist()) if not math.isnan(x)]
    xs = np.array([x for _, x in known])
    if not len(xs):
        return SeedSpread(0, math.nan, math.nan, 0, 0, ())
    return SeedSpread(
        len(xs),
        float(xs.mean()),
        float(np.median(xs)),
        int((xs >= LEARNED).sum()),
        int((xs <= 100.0 - LEARNED).sum()),
        tuple(known),
    )


def early(a: np.ndarray) -> np.ndarray:
    """Per seed, the mean of the first ``max(1, ceil(B / 2))`` blocks: the area under the early curve (REP-15)."""
    k = max(1, math.ceil(a.shape[1] / 2))
    return _row_means(a[:, :k])


def _row_means(a: np.ndarray) -> np.ndarray:
    """Each row's mean over its known blocks; NaN for a row with none (a seed not finished)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # "mean of empty slice" for such a row
        return np.nanmean(a, axis=1)


@dataclass(frozen=True)
class Comparison:
    """A paired difference across seeds, ``d = a - b``, with its 95 % t interval."""

    #: Mean of ``a`` over the seeds where both are known (NaN if there are none).
    a: float
    #: Mean of ``b`` over the same seeds (NaN if there are none).
    b: float
    #: Mean of the paired differences ``d`` (NaN if there are none).
    mean: float
    #: Standard error of ``mean`` (NaN with fewer than two seeds).
    se: float
    #: Low end of the 95 % t interval of ``mean`` (-inf with fewer than two seeds).
    low: float
    #: High end of the 95 % t interval of ``mean`` (+inf with fewer than two seeds).
    high: float
    #: Number of seeds where both ``a`` and ``b`` are known.
    n: int

    def text(self) -> str:
        """The difference and its interval for tables, e.g. ``+3.2 [+1.0, +5.4] (n=4)``."""
        return f"{self.mean:+.1f} [{self.low:+.1f}, {self.high:+.1f}] (n={self.n})"


def _t975(df: int) -> float:
    try:
        from scipy.stats import t

        return float(t.ppf(0.975, df))
    except ModuleNotFoundError:  # pragma: no cover - scipy is in the sim extra
        return 1.96


def paired(a: np.ndarray, b: np.ndarray) -> Comparison:
    """``d = a - b`` over the seeds where both are known, with mean, SE and 95 % t interval (REP-15).

    With fewer than two seeds the interval is infinite.
    """
    ok = ~np.isnan(a) & ~np.isnan(b)
    a, b = a[ok], b[ok]
    n = int(len(a))
    if n == 0:
        nan = float("nan")
        return Comparison(nan, nan, nan, nan, -math.inf, math.inf, 0)
    d = a - b
    mean = float(d.mean())
    if n < 2:
        return Comparison(float(a.mean()), float(b.mean()), mean, float("nan"), -math.inf, math.inf, n)
    se = float(d.std(ddof=1) / math.sqrt(n))
    h = _t975(n - 1) * se
    return Comparison(float(a.mean()), float(b.mean()), mean, se, mean - h, mean + h, n)


def better(c: Comparison) -> str:
    """Verdict on "a is better than b" (REP-15): confirmed if the interval's low end is above 0;
    not supported if its high end is below δ; inconclusive otherwise."""
    if c.n == 0:
        return "not tested"
    if c.low > 0:
        return "confirmed"
    if c.high < MARGIN:
        return "not supported"
    return "inconclusive"


def no_gain(c: Comparison) -> str:
    """Verdict on "a is no better than b" (REP-15): confirmed if the interval's high end is below δ;
    not supported if its low end is above 0; inconclusive otherwise."""
    if c.n == 0:
        return "not tested"
    if c.high < MARGIN:
        return "confirmed"
    if c.low > 0:
        return "not supported"
    return "inconclusive"


def combine(verdicts: list[str]) -> str:
    """All parts confirmed: confirmed; any part not supported: not supported; else inconclusive."""
    tested = [v for v in verdicts if v != "not tested"]
    if not tested:
        return "not tested"
    if all(v == "confirmed" for v in tested):
        return "confirmed"
    if any(v == "not supported" for v in tested):
        return "not supported"
    return "inconclusive"


@dataclass
class Claim:
    """One claim of the paper, its criterion, the comparisons behind it and the verdict."""

    #: The claim's key in :data:`CLAIMS`, ``"C1"`` to ``"C6"``.
    id: str
    #: The claim in words.
    text: str
    #: Where the paper makes it (section and figures).
    source: str
    #: How it is judged, fixed before any run.
    criterion: str
    #: The comparisons behind the verdict, as ``(description, Comparison, verdict)`` tuples.
    rows: list  # (description, Comparison, verdict)
    #: ``"confirmed"``, ``"not supported"``, ``"inconclusive"`` or ``"not tested"``.
    verdict: str
    #: Why the claim was not (fully) tested, or ``""``.
    note: str = ""


#: The paper's claims and how each is judged, fixed before any run (REP-15).
CLAIMS = {
    "C1": (
        "PAPS cannot learn.",
        "§4.2, Fig. 6",
        "PAPS's late success rate minus the random walk's (the random agent's, paired by seed): "
        "confirmed if the 95 % interval's high end is below δ = 5 pp; not supported if its low end is above 0.",
    ),
    "C2": (
        "Improved PARP does better than PAPS.",
        "§4.2, Figs. 6-7",
        "for each γ, Improved PARP's late success rate minus PAPS's: confirmed if the interval's low end "
        "is above 0, not supported if its high end is below δ. The verdict is that of γ = 0.8 (the "
        "paper's chosen value); the other γ are shown.",
    ),
    "C3": (
        "γ = 0.8 is best; γ = 0.9 and 1.0 are worse, and lower γ is worse.",
        "§4.2, Fig. 7",
        "for every other γ in the sweep, Improved PARP γ = 0.8's late success rate minus that γ's, "
        "judged as in C2; confirmed if every part is confirmed, not supported if any part is not supported.",
    ),
    "C4": (
        "Improved PARP learns faster than Q-learning.",
        "§5.4, Fig. 16",
        "Improved PARP γ = 0.8's early success rate (mean of the first half of the blocks, the area under "
        "the early learning curve) minus Q-learning's, judged as in C2.",
    ),
    "C5": (
        "Learning shows in the TimeOut rate.",
        "§4.2, Fig. 8",
        "the random walk's late TimeOut rate minus Improved PARP γ = 0.8's, judged as in C2.",
    ),
    "C6": (
        "Learning does not show in the miss rate.",
        "§4.2, Fig. 9",
        "the random walk's late miss rate minus Improved PARP γ = 0.8's, judged as in C1 "
        "(confirmed if it does not fall by δ or more).",
    ),
}


def evaluate_claims(rates: Rates, best_gamma: float = 0.8) -> list[Claim]:
    """Judge every claim of :data:`CLAIMS` on ``rates`` (REP-15)."""
    out = []
    ip = lambda g: rates.arm("improved_parp", g)  # noqa: E731

    def ip_swept(g: float) -> dict:
        """The Improved PARP arm at a gamma of the sweep, which a sweep with Improved PARP has."""
        arm = ip(g)
        if arm is None:
            raise KeyError(("improved_parp", g))
        return arm

    paps, rnd, ql = rates.arm("paps"), rates.arm("random"), rates.arm("q_learning")
    best = ip(best_gamma)

    def claim(cid, rows, verdict, note=""):
        text, source, criterion = CLAIMS[cid]
        out.append(Claim(cid, text, source, criterion, rows, verdict, note))

    # C1
    if paps and rnd:
        c = paired(late(paps["success"]), late(rnd["success"]))
        claim("C1", [("PAPS − random walk, late success (pp)", c, no_gain(c))], no_gain(c))
    else:
        claim("C1", [], "not tested", "needs PAPS and random in the sweep")
    # C2
    if paps and rates.exp.gammas and "improved_parp" in rates.exp.methods:
        rows = []
        for g in rates.exp.gammas:
            c = paired(late(ip_swept(g)["success"]), late(paps["success"]))
            rows.append((f"Improved PARP γ={gamma_text(g)} − PAPS, late success (pp)", c, better(c)))
        if best:
            v = better(paired(late(best["success"]), late(paps["success"])))
            claim("C2", rows, v)
        else:
            claim("C2", rows, "not tested", f"γ = {gamma_text(best_gamma)} is not in the sweep")
    else:
        claim("C2", [], "not tested", "needs PAPS and Improved PARP in the sweep")
    # C3
    others = [g for g in rates.exp.gammas if g != best_gamma]
    if best and others:
        rows = []
        for g in others:
            c = paired(late(best["success"]), late(ip_swept(g)["success"]))
            rows.append((f"γ={gamma_text(best_gamma)} − γ={gamma_text(g)}, late success (pp)", c, better(c)))
        from .experiment import PAPER_GAMMAS

        missing = [g for g in PAPER_GAMMAS if g != best_gamma and g not in rates.exp.gammas]
        note = ("not in this run, so not tested: γ = " + ", ".join(map(gamma_text, missing))) if missing else ""
        claim("C3", rows, combine([r[2] for r in rows]), note)
    else:
        claim("C3", [], "not tested", f"needs γ = {gamma_text(best_gamma)} and at least one other γ")
    # C4
    if best and ql:
        c = paired(early(best["success"]), early(ql["success"]))
        claim(
            "C4",
            [(f"Improved PARP γ={gamma_text(best_gamma)} − Q-learning, early success (pp)", c, better(c))],
            better(c),
        )
    else:
        claim("C4", [], "not tested", "needs Improved PARP γ = 0.8 and Q-learning")
    # C5, C6
    if best and rnd:
        c = paired(late(rnd["timeout"]), late(best["timeout"]))
        claim(
            "C5",
            [(f"random walk − Improved PARP γ={gamma_text(best_gamma)}, late TimeOut rate (pp)", c, better(c))],
            better(c),
        )
        c = paired(late(rnd["miss"]), late(best["miss"]))
        claim(
            "C6",
            [(f"random walk − Improved PARP γ={gamma_text(best_gamma)}, late miss rate (pp)", c, no_gain(c))],
            no_gain(c),
        )
    else:
        for cid in ("C5", "C6"):
            claim(cid, [], "not tested", "needs Improved PARP γ = 0.8 and random")
    return out


def final_table(rates: Rates) -> list[tuple[str, int, dict]]:
    """Per arm: label, seeds finished, and each rate's (mean, SE) of the late blocks."""
    rows = []
    for (method, gamma), arrays in rates.values.items():
        n = int(np.sum(~np.isnan(arrays["success"][:, 0])))
        stats = {}
        for name in RATES:
            v = late(arrays[name])
            v = v[~np.isnan(v)]
            se = float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else float("nan")
            stats[name] = (float(v.mean()) if len(v) else float("nan"), se)
        e = early(arrays["success"])
        e = e[~np.isnan(e)]
        stats["early_success"] = (
            float(e.mean()) if len(e) else float("nan"),
            float(e.std(ddof=1) / math.sqrt(len(e))) if len(e) > 1 else float("nan"),
        )
        rows.append((method_label(method, gamma), n, stats))
    return rows


def throughput(results: dict) -> dict:
    """Decisions, physics steps and CPU seconds summed over jobs; decisions per CPU second (REP-16)."""
    decisions = sum(r["decisions"] for r in results.values())
    steps = sum(r["steps"] for r in results.values())
    cpu = sum(r["timing"]["cpu_s"] for r in results.values())
    wall = sum(r["timing"]["wall_s"] for r in results.values())
    return {
        "jobs": len(results),
        "decisions": decisions,
        "steps": steps,
        "cpu_s": cpu,
        "job_wall_s": wall,
        "decisions_per_cpu_s": decisions / cpu if cpu else float("nan"),
        "steps_per_cpu_s": steps / cpu if cpu else float("nan"),
    }


def memory_table(results: dict) -> dict:
    """Per method: the largest learner memory seen at the end of a job (bytes, entries, and the
    transition-store entries of PARP), and how many PARP jobs stopped at the memory limit (REP-9)."""
    out: dict = {}
    for job, res in results.items():
        m = out.setdefault(
            job.method, {"bytes": 0, "entries": 0, "transitions": 0, "rules": 0, "jobs": 0, "memory_exceeded": 0}
        )
        m["jobs"] += 1
        m["memory_exceeded"] += res["status"] == "memory_exceeded"
        for mem in res["memory"].values():
            m["bytes"] = max(m["bytes"], mem["bytes"])
            m["entries"] = max(m["entries"], mem["entries"])
            m["rules"] = max(m["rules"], mem["rules"])
            m["transitions"] = max(m["transitions"], mem["tables"].get("transitions", 0))
    return out
