"""The study's report: the paper's claims x the variants, with the diagnostics that explain each row (STU-5).

Everything is computed from the variants' job files, like a sweep's report
(REP-11): :func:`variant_rates` collects a variant's block rates (its own
jobs, and the baseline's for the methods it borrows, STU-4),
:func:`~xol.sim.reproduce.analysis.evaluate_claims` judges C1–C6 on them by
REP-15's criteria, unchanged, and :func:`diagnostics` reads the branch
counts and rule counts the jobs recorded (``JobConfig.diagnostics``).

Outputs, in the study's folder: ``study.md`` (the table of verdicts with
each claim's key difference and its 95 % interval, the rows that reproduce
every claim, the claims that hold in every row, the diagnostics, the cost),
``study.csv`` (one line per variant and claim) and ``figures/``:
``study_verdicts.png`` (a heat map of the verdicts), ``study_parameters.png``
(late success against each varied setting) and ``study_seeds.png`` (each
seed's late success per row, Improved PARP γ = 0.8 and PAPS).
"""

from __future__ import annotations

import csv
import io
import json
import math
import textwrap
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .analysis import CLAIMS, Claim, Proportions, Rates, collect, early, evaluate_claims, late, seed_spread
from .beyond_claims import BEYOND_CLAIMS, evaluate_kinds, evaluate_levels, evaluate_schedules, not_tested
from .experiment import PAPER_GAMMA, gamma_text, method_label
from .store import finished_jobs, write_text_atomic
from .study import Study, Variant, borrowed_methods, variant_experiment
from .verdicts import MIN_SEEDS, Part, adjust

__all__ = [
    "VERDICT_MARKS",
    "Row",
    "variant_rates",
    "key_comparison",
    "diagnostics",
    "study_rows",
    "study_csv",
    "build_study_report",
    "write_study_report",
    "STUDY_FIGURES",
]

#: Short marks of the verdicts, for the table.
VERDICT_MARKS = {"confirmed": "✔", "not supported": "✘", "inconclusive": "?", "too few seeds": "∅", "not tested": "–"}

#: The study's figures: file name -> what it shows.
STUDY_FIGURES = {
    "study_verdicts.png": "verdict of each claim in each variant, with the key difference",
    "study_parameters.png": "late success against each varied setting",
    "study_seeds.png": "each seed's late success in each variant (Improved PARP γ = 0.8 and PAPS, or each arm)",
    "study_curves.png": (
        "success, TimeOut, miss and short-pass rates against trials, every arm of every row (beyond the paper)"
    ),
}


@dataclass
class Row:
    """One variant of the study, judged (STU-5)."""

    #: The variant.
    variant: Variant
    #: Its block rates, every method of the baseline (borrowed ones included).
    rates: Rates
    #: The verdicts on C1–C6, in order.
    claims: list
    #: The methods taken from the baseline's folder (STU-4).
    borrowed: tuple
    #: :func:`diagnostics` of the row.
    diagnostics: dict
    #: Jobs finished / jobs of the row (borrowed ones counted where they are).
    finished: int
    #: Jobs of the row.
    total: int
    #: CPU seconds of the row's own jobs.
    cpu_s: float


def variant_rates(st: Study, out: Path | str, v: Variant) -> tuple[Rates, int, float]:
    """The block rates of variant ``v`` from the job files, its finished jobs and their CPU seconds (STU-4).

    The variant's own jobs are read from ``OUT/<variant>/``; the methods it
    borrows, from ``OUT/default/``.
    """
    out = Path(out)
    own = variant_experiment(st, v)
    results = finished_jobs(out / v.name, own)
    cpu = sum(r["timing"]["cpu_s"] for r in results.values())
    borrowed = borrowed_methods(st, v)
    if borrowed:
        base = variant_experiment(st, st.variants[0]).replace(methods=borrowed)
        results.update(finished_jobs(out / st.variants[0].name, base))
    return collect(variant_experiment(st, v, borrowed=False), results), len(results), cpu


def key_comparison(claim: Claim) -> Part | None:
    """The part that decides ``claim``'s verdict: γ = 0.8's mean late success for C2; for a claim of several
    parts, the first not supported, else the first inconclusive, else the one with the lowest interval end."""
    deciding = [p for p in claim.rows if p.decides]
    if not deciding:
        return None
    if claim.id == "C2":
        return deciding[0]
    for wanted in ("not supported", "inconclusive"):
        for p in deciding:
            if p.verdict == wanted:
                return p
    return min(deciding, key=lambda p: p.comparison.low)


def late_means(arm: dict | None) -> dict[str, float]:
    """The mean over seeds of one arm's late success, TimeOut, miss and short-pass rates (nan where none).

    ``arm`` maps each outcome to its per-seed, per-block rates (one row of
    :class:`~xol.sim.reproduce.analysis.Rates`), or is None for an arm not run.
    """
    means = {}
    for name in ("success", "timeout", "miss", "short_pass"):
        v = late(arm[name]) if arm is not None else np.array([])
        v = v[~np.isnan(v)]
        means[name] = float(v.mean()) if len(v) else math.nan
    return means


def diagnostics(rates: Rates) -> dict:
    """What explains a row (STU-5), from its job files.

    Returns
    -------
    dict
        ``paps_all_marked``: share of PAPS's decisions in the last block made
        in its all-marked branch (PAPS-4); ``paps_marked``: share of the rules
        PAPS has selected that are marked at the end; ``iparp_penalty``: share
        of the rules Improved PARP γ = 0.8 has selected that it judges penalty
        rules at the end (``PL > γ``); ``iparp_branches``: shares of its
        last-block decisions per branch (:mod:`~xol.sim.reproduce.watch`);
        ``mix``: Improved PARP γ = 0.8's late success, TimeOut, miss and
        short-pass rates (%); ``spread``: learned / stuck / seeds for
        Improved PARP γ = 0.8 and PAPS (REP-17a).  A value is NaN where the
        jobs recorded no diagnostics.
    """
    out: dict = {}
    branch_counts: dict = {"paps": {}, "improved_parp": {}}
    rules: dict = {"paps": [0, 0], "improved_parp": [0, 0]}
    for job, res in rates.results.items():
        if job.method == "improved_parp" and job.gamma != PAPER_GAMMA:
            continue
        for learner in res.get("diagnostics", {}).values():
            counts = branch_counts.get(job.method)
            if counts is None:
                continue
            for b, c in learner["branches"].items():
                counts[b] = counts.get(b, 0) + c
            rules[job.method][0] += learner["rules"]["penalty"]
            rules[job.method][1] += learner["rules"]["known"]

    def share(counts: dict, key: str) -> float:
        total = sum(counts.values())
        return counts.get(key, 0) / total if total else math.nan

    out["paps_all_marked"] = share(branch_counts["paps"], "all_marked")
    out["paps_marked"] = rules["paps"][0] / rules["paps"][1] if rules["paps"][1] else math.nan
    out["iparp_penalty"] = (
        rules["improved_parp"][0] / rules["improved_parp"][1] if rules["improved_parp"][1] else math.nan
    )
    ip = branch_counts["improved_parp"]
    out["iparp_branches"] = {b: share(ip, b) for b in ("clean", "lax_cut", "strict_cut", "no_rational")}
    arm = rates.arm("improved_parp", PAPER_GAMMA)
    out["mix"] = late_means(arm)
    out["spread"] = {}
    for key, a in (("improved_parp", ("improved_parp", PAPER_GAMMA)), ("paps", ("paps", None))):
        if a in rates.values:
            sp = seed_spread(rates, a)
            out["spread"][key] = (sp.learned, sp.stuck, sp.n)
    return out


def study_rows(st: Study, out: Path | str) -> list[Row]:
    """Every variant with a folder, judged from its job files (STU-5)."""
    out = Path(out)
    rows = []
    for v in st.variants:
        if not (out / v.name / "experiment.json").exists():
            continue
        rates, finished, cpu = variant_rates(st, out, v)
        total = len(variant_experiment(st, v, borrowed=False).jobs())
        claims = evaluate_claims(rates, holm=False) if st.claims == "paper" else []
        rows.append(Row(v, rates, claims, borrowed_methods(st, v), diagnostics(rates), finished, total, cpu))
    if st.claims != "paper" and rows and rows[0].variant.changes_nothing:
        base = rows[0].rates
        for r in rows[1:]:
            if st.claims == "kinds":
                r.claims = evaluate_kinds(base, r.rates, st.base.gammas)
            elif st.claims == "levels":
                r.claims = evaluate_levels(base, r.rates)
            else:
                arm = ("improved_parp", (r.variant.gammas or st.base.gammas)[0])
                r.claims = evaluate_schedules(base, r.rates, arm, st.base.gammas)
        ids = [c.id for c in rows[1].claims] if len(rows) > 1 else []
        rows[0].claims = not_tested(ids, NOTE_BASELINE)
    adjust([c for r in rows for c in r.claims])  # one family: every test of the study (REP-15a)
    return rows


def family_size(rows: list[Row]) -> int:
    """The tests that Holm's procedure took as one family: every deciding part with a p-value (REP-15a)."""
    return sum(1 for r in rows for c in r.claims for p in c.rows if p.decides and math.isfinite(p.p))


#: The note of the baseline row's claims in a study that sets every row against the baseline.
NOTE_BASELINE = "the baseline: every other row is set against it"


def claim_texts(st: Study, rows: list[Row]) -> dict[str, tuple[str, str]]:
    """``{claim id: (text, source)}`` of the study's claims, in column order."""
    if st.claims == "paper":
        return {cid: (text, source) for cid, (text, source, _) in CLAIMS.items()}
    out: dict[str, tuple[str, str]] = {}
    for r in rows:
        for c in r.claims:
            out.setdefault(c.id, (c.text, c.source))
    return out


def _num(x: float) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return ""
    return f"{x:.4g}" if 0 < abs(x) < 1e-3 else f"{x:.4f}"


def study_csv(rows: list[Row]) -> str:
    """One line per variant, claim and deciding part: the claim's raw, Holm and first-criteria verdicts, and
    the part's difference, interval, seeds, verdict and p-values (STU-5, REP-15a, REP-15d)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(
        [
            "variant",
            "claim",
            "verdict",
            "verdict_holm",
            "verdict_first_criteria",
            "comparison",
            "difference",
            "low",
            "high",
            "n_seeds",
            "part_verdict",
            "p",
            "part_verdict_holm",
            "p_holm",
        ]
    )
    for r in rows:
        for c in r.claims:
            head = [r.variant.name, c.id, c.verdict, c.holm, c.v1 or ""]
            parts = [p for p in c.rows if p.decides]
            if not parts:
                w.writerow([*head, "", "", "", "", 0, "", "", "", ""])
            for p in parts:
                cmp = p.comparison
                w.writerow(
                    [
                        *head,
                        p.description,
                        _num(cmp.mean),
                        _num(cmp.low),
                        _num(cmp.high),
                        cmp.n,
                        p.verdict,
                        _num(p.p),
                        p.holm,
                        _num(p.p_holm),
                    ]
                )
    return buf.getvalue()


def _pct(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{100 * x:.1f} %"


def _rate(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{x:.1f}"


def _seeds(spread: dict, key: str) -> str:
    return "–" if key not in spread else " / ".join(str(x) for x in spread[key])


def _marks(c: Claim) -> str:
    """The raw verdict's mark, Holm's, and the first criteria's where they changed: ``✘ ? (✘)``."""
    text = f"{VERDICT_MARKS[c.verdict]} {VERDICT_MARKS[c.holm or c.verdict]}"
    return text + (f" ({VERDICT_MARKS[c.v1]})" if c.v1 is not None else "")


def _difference(p: Part | None) -> str:
    """A part's difference and clipped interval, ``-8.4 [-24.1, +7.3]``, or a dash."""
    if p is None or not math.isfinite(p.comparison.mean):
        return "–"
    cmp = p.comparison
    return f"{cmp.mean:+.1f} [{cmp.low:+.1f}, {cmp.high:+.1f}]"


def _groups(verdicts: dict[str, str]) -> str:
    """``{variant: verdict}`` in words, the commonest verdict last: "inconclusive in a, b; confirmed in the
    other 19" (or "confirmed in every variant")."""
    by: dict[str, list[str]] = {}
    for name, v in verdicts.items():
        by.setdefault(v, []).append(name)
    if len(by) == 1:
        return f"{next(iter(by))} in every variant"
    kinds = sorted(by, key=lambda k: (-len(by[k]), k))
    most, rest = kinds[0], kinds[1:]
    said = [f"{k} in {', '.join(by[k])}" for k in sorted(rest, key=lambda k: len(by[k]))]
    rest_of = f"the other {len(by[most])}" if len(by[most]) > 3 else ", ".join(by[most])
    return "; ".join(said) + f"; {most} in {rest_of}"


def _legend(texts: dict[str, tuple[str, str]]) -> str:
    """The claims in words under a table: the ids of one question together, a source said once if shared."""
    by: dict[tuple[str, str], list[str]] = {}
    for cid, key in texts.items():
        by.setdefault(key, []).append(cid)
    sources = {source for _, source in by}
    shared = len(sources) == 1 and len(by) > 1
    said = [
        f"**{', '.join(ids)}** {text.rstrip('.')}" + ("" if shared else f" ({source})")
        for (text, source), ids in by.items()
    ]
    return "; ".join(said) + (f" ({sources.pop()})." if shared else ".")


def _words(st: Study, rows: list[Row], texts: dict) -> list[str]:
    """Every claim's verdicts over the variants, in words: raw, under Holm, and by the first criteria."""
    judged = [r for r in rows if not all(c.note == NOTE_BASELINE for c in r.claims)]
    full = [r.variant.name for r in judged if r.claims and all(c.verdict == "confirmed" for c in r.claims)]
    holm_full = [r.variant.name for r in judged if r.claims and all(c.holm == "confirmed" for c in r.claims)]
    lead = (
        "Variants that reproduce every claim of the paper" if st.claims == "paper" else "Rows that confirm every claim"
    )
    lines = [
        f"**{lead}:** "
        + (", ".join(full) if full else "none")
        + "; under Holm: "
        + (", ".join(holm_full) if holm_full else "none")
        + ".",
        "",
    ]
    for cid, (text, _) in texts.items():
        claims = {r.variant.name: next(c for c in r.claims if c.id == cid) for r in judged}
        if not claims:
            continue
        raw = _groups({n: c.verdict for n, c in claims.items()})
        holm = _groups({n: c.holm for n, c in claims.items()})
        line = f"- {cid} ({text.rstrip('.')}): {raw}. Under Holm: {holm}."
        if all(c.v1 is not None for c in claims.values()):
            line += " By the first criteria: " + _groups({n: str(c.v1) for n, c in claims.items()}) + "."
        lines.append(line)
    return lines


def _seeds_part(claim: Claim) -> Part | None:
    """C2's second metric: the share of seeds that learned (REP-15b)."""
    return next((p for p in claim.rows if isinstance(p.comparison, Proportions)), None)


def _differences(st: Study, rows: list[Row]) -> list[str]:
    """The differences behind the verdicts, in tables of at most four columns, so that they fit a page."""
    columns: list[tuple[str, str, Callable[[Claim], Part | None]]] = []
    for c in rows[0].claims if rows else []:
        if c.id == "C2" and st.claims == "paper":
            columns += [("C2 mean", "C2", key_comparison), ("C2 seeds", "C2", _seeds_part)]
        else:
            columns.append((c.id, c.id, key_comparison))
    if not columns:
        return []
    what = (
        "C1 and C3: the part that decides; C2 mean: γ = 0.8 − PAPS, mean late success; C2 seeds: the share of "
        "seeds that learned, Newcombe's interval; C4: early success, γ = 0.8 − Q-learning; C5, C6: γ = 0.8's "
        "first block − its late blocks"
        if st.claims == "paper"
        else "each row against the baseline; `K1@0.8` is K1 at γ = 0.8"
    )
    lines = [
        f"The differences behind the verdicts, in percentage points, with their 95 % intervals clipped to ±100 "
        f"({what}):",
        "",
    ]
    for i in range(0, len(columns), 4):
        chunk = columns[i : i + 4]
        lines += ["| variant | " + " | ".join(h for h, _, _ in chunk) + " |", "|---|" + "---|" * len(chunk)]
        for r in rows:
            by_id = {c.id: c for c in r.claims}
            cells = [_difference(pick(by_id[cid])) if cid in by_id else "–" for _, cid, pick in chunk]
            lines.append(f"| {r.variant.name} | " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def _diagnostics_section(rows: list[Row]) -> list[str]:
    """The per-row diagnostics of a study of the paper's claims (STU-5)."""
    lines = [
        "",
        "## What explains each row",
        "",
        "PAPS all-marked: share of PAPS's decisions in the last block taken in its all-marked branch (the least "
        "PS[-] rule, PAPS-4), the branch the paper's argument against PAPS is about. Marked / penalty rules: "
        "share of the rules each learner has selected that it judges penalty rules at the end (PAPS: marked; "
        "Improved PARP γ = 0.8: PL > γ). Branches: Improved PARP γ = 0.8's last-block decisions by branch "
        "(clean, lax cut, strict cut, no rational rule; REP-17b). Mix: its late success, TimeOut, miss and "
        "short-pass rates (%). Seeds: learned (late success ≥ 90 %) / stuck (≤ 10 %) / finished.",
        "",
        "| variant | PAPS all-marked | PAPS marked | IPARP penalty rules | IPARP clean / lax / strict / none "
        "| IPARP success / TimeOut / miss / short | IPARP seeds | PAPS seeds |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        d = r.diagnostics
        br = d["iparp_branches"]
        mix = d["mix"]
        spread = d["spread"]
        lines.append(
            f"| {r.variant.name} | {_pct(d['paps_all_marked'])} | {_pct(d['paps_marked'])} | "
            f"{_pct(d['iparp_penalty'])} | "
            + " / ".join(_pct(br[b]) for b in ("clean", "lax_cut", "strict_cut", "no_rational"))
            + " | "
            + " / ".join(_rate(mix[k]) for k in ("success", "timeout", "miss", "short_pass"))
            + f" | {_seeds(spread, 'improved_parp')} | {_seeds(spread, 'paps')} |"
        )
    return lines


def arm_label(r: Row, arm: tuple) -> str:
    """An arm as a study names it: its label, and the row's schedule or kinds when it has them."""
    label = method_label(*arm)
    if r.variant.gamma_schedule and arm[0] == "improved_parp":
        return f"{r.variant.name}: Improved PARP, γ scheduled from {gamma_text(arm[1])}"
    if not r.variant.changes_nothing:
        return f"{r.variant.name}: {label}"
    return label


def _arms_section(rows: list[Row]) -> list[str]:
    """Per row and arm, the rates the beyond-the-paper questions read (BEX-3, BEX-4)."""
    lines = [
        "",
        "## The arms of each row",
        "",
        "Late rates (%, the last quarter of the blocks) and early success (the first half), mean over the "
        "seeds finished, with the seeds learned (late success ≥ 90 %) / stuck (≤ 10 %) / finished (REP-17a).",
        "",
        "| variant | arm | late success | TimeOut | miss | short pass | early success | seeds |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        for arm, arrays in r.rates.values.items():
            sp = seed_spread(r.rates, arm)
            if not sp.n:
                continue
            cells = [_rate(v) for v in late_means(arrays).values()]
            e = early(arrays["success"])
            cells.append(_rate(float(np.nanmean(e))))
            lines.append(
                f"| {r.variant.name} | {method_label(*arm)} | "
                + " | ".join(cells)
                + f" | {sp.learned} / {sp.stuck} / {sp.n} |"
            )
    return lines


def build_study_report(st: Study, out: Path | str, rows: list[Row], figures: list[Path]) -> str:
    """``study.md``: the verdicts, what reproduces the paper, what holds everywhere, the diagnostics, the cost."""
    out = Path(out)
    base = st.base
    what = {"paper": "the paper's claims under variants", "levels": "a reading's question"}.get(
        st.claims, "questions beyond the paper"
    )
    lines = [f"# Study `{st.name}`: {what}", ""]
    if st.purpose:
        lines += [st.purpose, ""]
    lines += [
        f"Baseline: {', '.join(base.methods)}; "
        + (f"Improved PARP at γ = {', '.join(map(gamma_text, base.gammas))}; " if base.gammas else "")
        + f"{len(base.seeds)} seeds; {base.job.trials} trials per job in blocks of {base.job.block} "
        f"(late = the last {max(1, math.ceil(base.job.blocks / 4))} blocks, early = the first "
        f"{max(1, math.ceil(base.job.blocks / 2))}). Each variant changes what its row says and nothing else. "
        "The verdicts follow REP-15's criteria as revised after the runs (issue 29; the criteria first fixed are "
        "kept beside, REP-15d): paired by seed, 95 % interval clipped to ±100 pp, δ = 5 percentage points; and "
        f"under Holm's procedure, with the study's {family_size(rows)} tests as one family (REP-15a).",
        "",
    ]
    incomplete = [r for r in rows if r.finished < r.total]
    if incomplete:
        lines += [
            f"**In progress:** {len(incomplete)} of {len(rows)} rows are not finished "
            f"({sum(r.finished for r in rows)} of {sum(r.total for r in rows)} jobs, borrowed ones counted in "
            "each row that reads them); their verdicts are on the seeds finished so far.",
            "",
        ]
    texts = claim_texts(st, rows)
    legend = _legend(texts)
    lines += ["## Verdicts in words", ""]
    lines += _words(st, rows, texts)
    lines += ["", "## Verdicts", ""]
    if st.claims != "paper":
        where = "spec/reproduce.md STU-8" if st.claims == "levels" else "spec/beyond.md BEX-3, BEX-4"
        lines += [f"Criteria, fixed before the run ({where}), each row against the baseline:", ""]
        for cid, (_, _, criterion) in BEYOND_CLAIMS.items():
            if any(k.startswith(cid + "@") for k in texts):
                lines.append(f"- {cid}: {criterion}")
        lines.append("")
    lines += ["| variant | seeds | " + " | ".join(texts) + " |", "|---|---|" + "---|" * len(texts)]
    for r in rows:
        seeds = len({j.seed for j in r.rates.results})
        lines.append(f"| {r.variant.name} | {seeds} | " + " | ".join(_marks(c) for c in r.claims) + " |")
    first = " and in brackets the verdict by the first criteria (REP-15d)" if st.claims == "paper" else ""
    lines += [
        "",
        f"Each cell: the verdict, then the verdict under Holm{first}. ✔ confirmed, ✘ not supported, ? inconclusive, "
        f"∅ too few seeds (every seed's difference alike, fewer than {MIN_SEEDS} seeds, REP-15c), – not tested. "
        + legend,
        "",
    ]
    lines += _differences(st, rows)
    lines += [
        "",
        "## The variants",
        "",
        "| variant | what it changes | runs | borrowed from default |",
        "|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.variant.name} | {r.variant.label} | {r.finished}/{r.total} jobs | {', '.join(r.borrowed) or '–'} |"
        )
    lines += _arms_section(rows) if st.claims != "paper" else _diagnostics_section(rows)
    if figures:
        lines += ["", "## Figures", ""]
        for f in figures:
            lines.append(f"- [`{f.name}`](figures/{f.name}): {STUDY_FIGURES.get(f.name, '')}")
    cpu = sum(r.cpu_s for r in rows)
    lines += ["", "## Cost and how to rerun", ""]
    try:
        run = json.loads((out / "run.json").read_text(encoding="utf-8"))
        wall = f"; the last run took {run['wall_s'] / 3600:.2f} h of wall time with {run['workers']} workers"
    except (OSError, ValueError, KeyError):
        wall = ""
    lines += [
        f"The jobs finished so far took {cpu / 3600:.2f} CPU-hours{wall}. Each row is an ordinary sweep in "
        f"its own folder (`{st.name}/<variant>/`, with its own `report.md`).",
        "",
        "Rerun or continue the study, or one row of it (the baseline always runs with it; finished jobs are kept):",
        "",
        "```",
        f"xol reproduce --study {st.name} --out DIR",
        f"xol reproduce --study {st.name} --variant {rows[-1].variant.name if rows else 'NAME'} --out DIR",
        "```",
        "",
    ]
    return "\n".join(lines)


def write_study_report(st: Study, out: Path | str) -> dict:
    """Write ``study.md``, ``study.csv`` and the figures from the job files; return the rows and paths."""
    out = Path(out)
    rows = study_rows(st, out)
    write_text_atomic(out / "study.csv", study_csv(rows))
    figures = write_study_figures(st, rows, out / "figures") if rows else []
    write_text_atomic(out / "study.md", build_study_report(st, out, rows, figures))
    return {"rows": rows, "figures": figures, "report": out / "study.md", "csv": out / "study.csv"}


_VERDICT_COLOURS = {
    "confirmed": "#4c9a4c",
    "not supported": "#c8553d",
    "inconclusive": "#e0c060",
    "too few seeds": "#8fb3d9",
    "not tested": "#cccccc",
}


def label_margin(labels: list[str], width_in: float, fontsize: float) -> float:
    """The left margin, as a fraction of a figure ``width_in`` inches wide, that fits the longest y label.

    A character of DejaVu Sans is at most about 0.62 em wide, so a label of
    ``n`` characters at ``fontsize`` points takes about ``0.62 n fontsize / 72``
    inches; a quarter inch more leaves room for the ticks.  Never less than
    the figures' usual 0.09, never more than half the figure.

    Examples
    --------
    >>> label_margin(["default"], 11, 8)
    0.09
    >>> round(label_margin(["opponent-fast+reaction-fast"], 11, 8), 3)
    0.192
    """
    longest = max((len(s) for s in labels), default=0)
    return min(0.5, max(0.09, (0.62 * longest * fontsize / 72 + 0.25) / width_in))


def write_study_figures(st: Study, rows: list[Row], folder: Path) -> list[Path]:
    """The verdict heat map, late success against each varied setting, and the seeds of each row."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    from .figures import _save

    folder.mkdir(parents=True, exist_ok=True)
    paths: list[Path] = []
    # 1. heat map
    order = list(_VERDICT_COLOURS)
    if not all(r.claims for r in rows):
        return paths
    grid = np.array([[order.index(c.verdict) for c in r.claims] for r in rows])
    cap_lines = textwrap.wrap(
        "Green: confirmed, red: not supported, yellow: inconclusive, blue: too few seeds, grey: not tested "
        "(REP-15). Each cell: the key difference in percentage points and its 95 % interval, and the verdict "
        "under Holm where it differs (H: …; see study.md).",
        110,
    )
    cap = "\n".join(cap_lines)
    h = 0.42 * len(rows) + 1.6
    fig, ax = plt.subplots(figsize=(11, h))
    ax.imshow(grid, cmap=ListedColormap(list(_VERDICT_COLOURS.values())), vmin=0, vmax=len(order) - 1, aspect="auto")
    for i, r in enumerate(rows):
        for j, c in enumerate(r.claims):
            k = key_comparison(c)
            if k is not None and math.isfinite(k.comparison.mean):
                cmp = k.comparison
                text = f"{cmp.mean:+.0f} [{cmp.low:+.0f}, {cmp.high:+.0f}]"
            else:
                text = ""
            if c.holm and c.holm != c.verdict:
                text += f"\nH: {VERDICT_MARKS[c.holm]}"
            ax.text(j, i, text, ha="center", va="center", fontsize=7 if "\n" not in text else 6)
    ids = [c.id for c in rows[-1].claims]
    ax.set_xticks(range(len(ids)), ids, fontsize=8 if len(ids) > 6 else 10)
    names = [r.variant.name for r in rows]
    ax.set_yticks(range(len(rows)), names, fontsize=8)
    ax.set_title(f"Study {st.name}: verdict of each claim per variant", pad=4)
    left = label_margin(names, fig.get_figwidth(), 8)
    paths.append(_save(fig, plt, folder, "study_verdicts.png", cap, 0.55 / h + 0.03, 1 - 0.35 / h, left))
    # 2. success against each varied parameter
    params: dict = {}
    for r in rows:
        if r.variant.parameter and r.variant.value is not None:
            params.setdefault(r.variant.parameter, []).append(r)
    if params:
        base_row = rows[0] if rows[0].variant.changes_nothing else None
        n = len(params)
        fig, axes = plt.subplots(1, n, figsize=(3.2 * n + 0.6, 3.9), squeeze=False)
        arms = [("improved_parp", PAPER_GAMMA), ("paps", None), ("q_learning", None), ("random", None)]
        for ax, (param, prow) in zip(axes[0], params.items()):
            pts = [(r.variant.value, r) for r in prow]
            if base_row is not None and param in st.defaults:
                pts.append((st.defaults[param], base_row))
            pts.sort(key=lambda t: t[0])
            for i, arm in enumerate(arms):
                ys, es, xs = [], [], []
                for x, r in pts:
                    a = r.rates.arm(*arm)
                    if a is None:
                        continue
                    v = late(a["success"])
                    v = v[~np.isnan(v)]
                    if not len(v):
                        continue
                    xs.append(x)
                    ys.append(v.mean())
                    es.append(v.std(ddof=1) / math.sqrt(len(v)) if len(v) > 1 else 0.0)
                if xs:
                    ax.errorbar(xs, ys, yerr=es, marker="o", ms=4, capsize=2, label=method_label(*arm), color=f"C{i}")
            ax.set_xlabel(param)
            ax.set_ylim(-2, 102)
            ax.grid(alpha=0.3)
        axes[0][0].set_ylabel("late success rate (%)")
        axes[0][0].legend(fontsize=7)
        cap = (
            "Late success (mean ± 1 standard error across seeds) against the setting each variant changes; "
            "the baseline's value included."
        )
        paths.append(_save(fig, plt, folder, "study_parameters.png", "\n".join(textwrap.wrap(cap, 120)), 0.3, 0.95))
    # 3. seeds per row
    panels: list[tuple[str, list[tuple[str, Row, tuple]]]]
    if st.claims == "paper":
        panels = [
            ("Improved PARP γ=0.8", [(r.variant.name, r, ("improved_parp", PAPER_GAMMA)) for r in rows]),
            ("PAPS", [(r.variant.name, r, ("paps", None)) for r in rows]),
        ]
    else:
        panels = [("Improved PARP", [(arm_label(r, a), r, a) for r in rows for a in r.rates.values])]
    n_lines = max(len(entries) for _, entries in panels)
    fig_h = 0.3 * n_lines + 2.2
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels) + 1, fig_h), sharey=True, squeeze=False)
    golden = (math.sqrt(5) - 1) / 2
    for ax, (title, entries) in zip(axes[0], panels):
        for i, (_, r, arm) in enumerate(entries):
            if arm not in r.rates.values:
                continue
            sp = seed_spread(r.rates, arm)
            late_values = np.array([v for _, v in sp.values])
            offsets = np.array([((j * golden) % 1.0 - 0.5) * 0.5 for j in range(sp.n)])
            colour = "C0" if arm[0] == "paps" else "C3"
            ax.scatter(late_values, i + offsets, s=10, alpha=0.7, linewidths=0, color=colour)
            if sp.n:
                ax.plot([sp.mean], [i], marker="|", ms=12, color="black")
        ax.set_title(title, fontsize=9)
        ax.set_xlim(-2, 102)
        ax.grid(alpha=0.3, axis="x")
        ax.set_xlabel("late success rate (%)")
    names = [name for name, _, _ in panels[0][1]]
    axes[0][0].set_yticks(range(n_lines), names, fontsize=8)
    axes[0][0].invert_yaxis()
    cap = "Each dot is one seed's late success in that variant; the bar is the mean."
    left = label_margin(names, fig.get_figwidth(), 8)
    paths.append(_save(fig, plt, folder, "study_seeds.png", cap, 0.75 / fig_h + 0.05, 1 - 0.35 / fig_h, left))
    # 4. learning curves of the arms, for the questions beyond the paper (they compare curves)
    if st.claims != "paper":
        fig, axes = plt.subplots(2, 2, figsize=(11, 8.0), squeeze=False)
        panels_of = (
            ("success", "success rate (%)"),
            ("timeout", "TimeOut rate (%)"),
            ("miss", "miss rate (%)"),
            ("short_pass", "short-pass rate (%)"),
        )
        for panel, (rate, ylabel) in enumerate(panels_of):
            ax = axes[panel // 2][panel % 2]
            line = 0
            for r in rows:
                for arm, arrays in r.rates.values.items():
                    v = arrays[rate]
                    if not np.any(~np.isnan(v)):
                        continue
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore", RuntimeWarning)
                        mean = np.nanmean(v, axis=0)
                    style = "-" if r.variant.changes_nothing else "--"
                    colour = f"C{line % 10}"
                    ax.plot(r.rates.x(), mean, style, marker="o", ms=3, label=arm_label(r, arm), color=colour)
                    line += 1
            ax.set_xlabel("trials")
            ax.set_ylabel(ylabel)
            ax.set_ylim(-2, 102)
            ax.grid(alpha=0.3)
        axes[0][1].legend(fontsize=7, loc="upper right")
        for ax in (axes[1][0], axes[1][1]):
            ax.set_ylim(-1, 41)  # the penalty rates stay low once learned: a closer scale
        cap = (
            "Mean across seeds per block. Solid: the baseline's arms; dashed: the rows'. The band of ±1 standard "
            "error is left out to keep the lines apart; the tables of study.md give the intervals."
        )
        paths.append(_save(fig, plt, folder, "study_curves.png", "\n".join(textwrap.wrap(cap, 120)), 0.13, 0.97))
    return paths
