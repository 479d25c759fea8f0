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

from .experiment import PAPER_GAMMA, PAPER_GAMMAS, Experiment, gamma_text, method_label
from .jobs import OUTCOME_KINDS
from .stats import Comparison, Proportions, paired
from .verdicts import BETTER, BY_MARGIN, NO_BETTER, Claim, Part, adjust, combine, judge, verdict_of

__all__ = [
    "CLAIMED_METHODS",
    "RATES",
    "Rates",
    "collect",
    "summary_csv",
    "blocks_csv",
    "late",
    "early",
    "first",
    "paired",
    "Comparison",
    "Proportions",
    "learned_shares",
    "better",
    "no_gain",
    "combine",
    "CLAIMS",
    "CLAIMS_V1",
    "Part",
    "SeedSpread",
    "seed_spread",
    "LEARNED",
    "evaluate_claims",
    "Claim",
    "final_table",
    "throughput",
    "memory_table",
]

#: The methods the paper's claims C1–C6 read (REP-15): PARP's arm is reported beside them, never judged.
CLAIMED_METHODS = ("improved_parp", "paps", "q_learning", "random")

#: The rates of each block, by their name in tables and plots, and the outcome counted (REP-6).
#: "miss" is the paper's miss of pass behaviour (Fig. 9): the ball reached the opponent.
RATES = {"success": "success", "timeout": "timeout", "miss": "intercept", "short_pass": "short_pass"}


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


def first(a: np.ndarray) -> np.ndarray:
    """Per seed, the rate of the first block: where a learner's own curve starts (REP-15, C1, C5, C6)."""
    return a[:, 0].copy()


def better(c) -> str:
    """Verdict on "a is better than b" (REP-15): confirmed if the interval's low end is above 0;
    not supported if its high end is below δ; inconclusive otherwise (too few seeds, REP-15c)."""
    return judge(c, BETTER)


def no_gain(c) -> str:
    """Verdict on "a is no better than b" (REP-15): confirmed if the interval's high end is below δ;
    not supported if its low end is above 0; inconclusive otherwise (too few seeds, REP-15c)."""
    return judge(c, NO_BETTER)


def learned_shares(a: np.ndarray, b: np.ndarray) -> Proportions:
    """The seeds whose late success is at least :data:`LEARNED`, of ``a`` and of ``b`` (REP-15b).

    Only the seeds where both arms are known count, as for :func:`paired`.
    """
    la, lb = late(a), late(b)
    ok = ~np.isnan(la) & ~np.isnan(lb)
    n = int(ok.sum())
    return Proportions(int((la[ok] >= LEARNED).sum()), n, int((lb[ok] >= LEARNED).sum()), n)


#: The paper's claims and how each is judged (REP-15, revised after the runs: REP-15d keeps the first
#: criteria, :data:`CLAIMS_V1`, beside).
CLAIMS = {
    "C1": (
        "PAPS cannot learn.",
        "§4.2, Fig. 6",
        'two parts, each "no better" (confirmed if the 95 % interval\'s high end is below δ = 5 pp; not '
        "supported if its low end is above 0): PAPS's late success minus the random walk's (paired by seed), and "
        "PAPS's late success minus its own first block's; confirmed if both are, not supported if either is.",
    ),
    "C2": (
        "Improved PARP does better than PAPS.",
        "§4.2, Figs. 6-7",
        'γ = 0.8 (the paper\'s value) against PAPS on two metrics, each "better" (confirmed if the low end is '
        "above 0, not supported if the high end is below δ): the mean late success (paired t interval) and the "
        "share of seeds that learned, late success ≥ 90 % (Newcombe's interval; Fisher's exact p beside); the "
        "verdict is theirs if they agree, else inconclusive, saying so. The other γ are shown.",
    ),
    "C3": (
        "γ = 0.8 is best; γ = 0.9 and 1.0 are worse, and lower γ is worse.",
        "§4.2, Fig. 7",
        "for every other γ in the sweep, Improved PARP γ = 0.8's late success rate minus that γ's, "
        '"better"; confirmed if every part is confirmed, not supported if any part is not supported.',
    ),
    "C4": (
        "Improved PARP learns faster than Q-learning.",
        "§5.4, Fig. 16",
        "Improved PARP γ = 0.8's early success rate (mean of the first half of the blocks, the area under "
        'the early learning curve) minus Q-learning\'s, "better".',
    ),
    "C5": (
        "Learning shows in the TimeOut rate.",
        "§4.2, Fig. 8",
        "Improved PARP γ = 0.8's TimeOut rate in its first block minus its late rate, paired by seed: confirmed "
        "if the interval's low end is above δ (it falls by more than δ), not supported if its high end is below δ.",
    ),
    "C6": (
        "Learning does not show in the miss rate.",
        "§4.2, Fig. 9",
        'Improved PARP γ = 0.8\'s miss rate in its first block minus its late rate, "no better": confirmed if '
        "the high end is below δ (it does not fall by δ or more), not supported if the low end is above 0.",
    ),
}

#: The criteria as fixed before the first run (REP-15d): kept, and their verdicts shown, beside the revision.
CLAIMS_V1 = {
    "C1": "PAPS's late success rate minus the random walk's, \"no better\".",
    "C2": 'late success, Improved PARP γ = 0.8 minus PAPS, "better".',
    "C3": "as now.",
    "C4": "as now.",
    "C5": "the random walk's late TimeOut rate minus Improved PARP γ = 0.8's, \"better\".",
    "C6": "the random walk's late miss rate minus Improved PARP γ = 0.8's, \"no better\".",
}


def evaluate_claims(rates: Rates, best_gamma: float = PAPER_GAMMA, *, holm: bool = True) -> list[Claim]:
    """Judge every claim of :data:`CLAIMS` on ``rates`` (REP-15), with the verdicts by the first criteria,
    :data:`CLAIMS_V1` (REP-15d), and, with ``holm``, Holm's verdicts across these claims (REP-15a); a study
    adjusts across all its rows instead."""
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
    bt = f"γ={gamma_text(best_gamma)}"

    def claim(cid, rows, note="", rule="all", v1_rows=None):
        text, source, criterion = CLAIMS[cid]
        v1_rows = rows if v1_rows is None else v1_rows
        verdict = verdict_of(rows, rule) if rows else "not tested"
        v1 = _rule_v1(v1_rows) if v1_rows else "not tested"
        out.append(Claim(cid, text, source, criterion, rows, verdict, note, rule, "", v1, v1_rows))

    # C1
    if paps and rnd:
        vs_random = Part(
            "PAPS − random walk, late success (pp)", paired(late(paps["success"]), late(rnd["success"])), NO_BETTER
        )
        own = Part(
            "PAPS late − PAPS first block, success (pp)",
            paired(late(paps["success"]), first(paps["success"])),
            NO_BETTER,
        )
        claim("C1", [vs_random, own], v1_rows=[vs_random])
    else:
        claim("C1", [], "needs PAPS and random in the sweep")
    # C2
    if paps and rates.exp.gammas and "improved_parp" in rates.exp.methods:
        rows = []
        for g in rates.exp.gammas:
            c = paired(late(ip_swept(g)["success"]), late(paps["success"]))
            rows.append(
                Part(f"Improved PARP γ={gamma_text(g)} − PAPS, mean late success (pp)", c, BETTER, g == best_gamma)
            )
        if best:
            mean_row = next(p for p in rows if p.decides)
            shares = learned_shares(best["success"], paps["success"])
            rows.append(Part(f"Improved PARP {bt} − PAPS, seeds learned (pp)", shares, BETTER))
            mean_v, share_v = mean_row.verdict, rows[-1].verdict
            note = (
                ""
                if mean_v == share_v
                else f"the metrics disagree: mean late success {mean_v}, seeds learned {share_v}"
            )
            claim("C2", rows, note, rule="agree", v1_rows=[mean_row])
        else:
            claim("C2", [], f"γ = {gamma_text(best_gamma)} is not in the sweep")
    else:
        claim("C2", [], "needs PAPS and Improved PARP in the sweep")
    # C3
    others = [g for g in rates.exp.gammas if g != best_gamma]
    if best and others:
        rows = [
            Part(
                f"{bt} − γ={gamma_text(g)}, late success (pp)",
                paired(late(best["success"]), late(ip_swept(g)["success"])),
                BETTER,
            )
            for g in others
        ]
        missing = [g for g in PAPER_GAMMAS if g != best_gamma and g not in rates.exp.gammas]
        note = ("not in this run, so not tested: γ = " + ", ".join(map(gamma_text, missing))) if missing else ""
        claim("C3", rows, note)
    else:
        claim("C3", [], f"needs γ = {gamma_text(best_gamma)} and at least one other γ")
    # C4
    if best and ql:
        c = paired(early(best["success"]), early(ql["success"]))
        claim("C4", [Part(f"Improved PARP {bt} − Q-learning, early success (pp)", c, BETTER)])
    else:
        claim("C4", [], f"needs Improved PARP γ = {gamma_text(best_gamma)} and Q-learning")
    # C5, C6: the learner's own rates, first block against late blocks; v1 set them against the random walk
    if best:
        for cid, rate, name, criterion, v1_criterion in (
            ("C5", "timeout", "TimeOut", BY_MARGIN, BETTER),
            ("C6", "miss", "miss", NO_BETTER, NO_BETTER),
        ):
            c = paired(first(best[rate]), late(best[rate]))
            row = Part(f"Improved PARP {bt}, first block − late, {name} rate (pp)", c, criterion)
            v1_rows = []
            if rnd:
                c1 = paired(late(rnd[rate]), late(best[rate]))
                v1_rows = [Part(f"random walk − Improved PARP {bt}, late {name} rate (pp)", c1, v1_criterion)]
            claim(cid, [row], v1_rows=v1_rows or [])
    else:
        for cid in ("C5", "C6"):
            claim(cid, [], f"needs Improved PARP γ = {gamma_text(best_gamma)}")
    if holm:
        adjust(out)
    return out


def _rule_v1(rows: list[Part]) -> str:
    """The verdict by the first rules (REP-15d): no "too few seeds", parts combined as :func:`combine`."""
    return combine([judge(p.comparison, p.criterion, v1=True) for p in rows if p.decides])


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
