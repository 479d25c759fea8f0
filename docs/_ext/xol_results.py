"""Results pages generated from the committed reproduction runs.

Every folder under ``sim/reproduce/example/`` that holds an
``experiment.json`` is one run of ``xol reproduce`` kept in the repository
(the folder itself is the ``quick`` run ``make demo`` makes).  When the site
is built, :func:`write_result_pages` writes

* ``docs/reproduction/runs/<slug>.md`` for each run: what was run (read
  from ``experiment.json`` and ``run.json``), how much of it finished and
  what it cost (summed from the job files' ``timing``), the verdicts on the
  paper's claims (read from the run's ``report.md``), every figure of its
  ``figures/`` folder, and the report itself, included verbatim;
* ``docs/reproduction/runs.md``, the table of all runs, the largest first
  (by decisions made), which the results index includes.

Nothing on these pages is written by hand, so they cannot go stale: a run
added, continued or regenerated shows on the next build.  The generated
files are not committed (``.gitignore``).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]
ROOT = DOCS.parent
EXAMPLES = ROOT / "sim" / "reproduce" / "example"
OUT = DOCS / "reproduction" / "runs"
TABLE = DOCS / "reproduction" / "runs.md"

#: What each figure of ``figures/`` shows, for its caption and alt text.
FIGURES = {
    "fig6_paps_success": (
        "Fig. 6 of the paper: success rate (%) of the pass by PAPS.",
        "Success rate of PAPS against trials, mean across seeds with a band of one standard error.",
    ),
    "fig7_improved_parp_success": (
        "Fig. 7: success rate (%) of the pass by Improved PARP, one line per γ.",
        "Success rate of Improved PARP for each gamma against trials.",
    ),
    "fig8_improved_parp_timeout": (
        "Fig. 8: TimeOut rate (%) of Improved PARP.",
        "TimeOut rate of Improved PARP for each gamma against trials.",
    ),
    "fig9_improved_parp_miss": (
        "Fig. 9: miss rate (%) of the pass by Improved PARP (the ball reached the opponent).",
        "Miss rate of Improved PARP for each gamma against trials.",
    ),
    "fig16_success_iparp_q_random": (
        "Fig. 16 (the paper's real-robot figure, here in simulation, RI-8): "
        "Improved PARP γ = 0.8, Q-learning and the random agent.",
        "Success rate of Improved PARP at gamma 0.8, Q-learning and random against trials.",
    ),
    "all_methods_success": (
        "Every method of the sweep on one plot (not a figure of the paper).",
        "Success rate of every method of the sweep against trials.",
    ),
    "late_success_by_seed": (
        "Late success seed by seed (REP-17a; not a figure of the paper): one dot per seed, the mean as a bar "
        "and the median as a diamond, with the seeds that learned and that are stuck counted above each column.",
        "Late success rate of every seed, one column per method.",
    ),
}

_CLAIM_ROW = re.compile(r"^\| (C\d)\. (.*?) \| (.*?) \| \*\*([a-z ]+)\*\* \|$", re.M)
#: The claims table since REP-15's revision (issue 29): the id, the paper, the verdict, Holm's and the first
#: criteria's, with the claims in words in a legend under it (``- C1: PAPS cannot learn.``).
_CLAIM_ROW_REVISED = re.compile(r"^\| (C\d) \| (.*?) \| \*\*([a-z ]+)\*\* \| ([a-z ]*) \| ([a-z ]*) \|$", re.M)
_CLAIM_LEGEND = re.compile(r"^- (C\d): (.*)$", re.M)


@dataclass
class Run:
    """One committed run of ``xol reproduce``, as its folder describes it."""

    path: Path
    experiment: dict
    run: dict
    jobs: list[dict] = field(default_factory=list)

    @property
    def slug(self) -> str:
        rel = self.path.relative_to(EXAMPLES).as_posix()
        return "quick-example" if rel == "." else rel.replace("/", "-")

    @property
    def rel(self) -> str:
        """The folder, relative to the repository root."""
        return self.path.relative_to(ROOT).as_posix()

    @property
    def expected(self) -> int:
        methods = self.experiment.get("methods", [])
        per_seed = sum(len(self.experiment.get("gammas", [])) if m == "improved_parp" else 1 for m in methods)
        return per_seed * len(self.experiment.get("seeds", []))

    @property
    def decisions(self) -> int:
        return sum(int(j.get("decisions", 0)) for j in self.jobs)

    @property
    def cpu_s(self) -> float:
        return sum(float((j.get("timing") or {}).get("cpu_s", 0.0)) for j in self.jobs)

    @property
    def wall_s(self) -> float:
        """The jobs' wall times summed (``timing.wall_s``): the elapsed time times the workers, across sessions."""
        return sum(float((j.get("timing") or {}).get("wall_s", 0.0)) for j in self.jobs)

    @property
    def decision_period(self) -> int:
        return int(self.experiment.get("job", {}).get("soccer", {}).get("decision_period", 1))

    def claims(self) -> list[tuple[str, str, str, str]]:
        """``(id, claim, paper, verdict)`` rows of the report's claims table."""
        report = self.path / "report.md"
        if not report.exists():
            return []
        text = report.read_text(encoding="utf-8")
        revised = _CLAIM_ROW_REVISED.findall(text)
        if not revised:
            return _CLAIM_ROW.findall(text)
        words = dict(_CLAIM_LEGEND.findall(text))
        return [(cid, words.get(cid, ""), paper, verdict) for cid, paper, verdict, _, _ in revised]


#: Said of a committed run or study whose configuration digest is not the one the code makes today.
STALE = (
    "- **made under an earlier configuration**: its digest is not the one this code makes for the same "
    "settings (`{now}`), so its job files are stale and the code no longer resumes or re-reports them (REP-3). "
    "The learners' defaults changed since: every action at a met state is now a known rule (KNOW-1, "
    'interpretation L-9), where these jobs knew only the rules selected (`known="selected"`). '
    "It is shown as it was made."
)


#: Said of a committed run whose digest is a legacy one (REP-3b): the methods whose default changed since rerun.
LEGACY = (
    "- **made before a learner's default changed** (REP-3b): its digest, `{then}`, is the one this code made "
    "for these settings before {changes}; the jobs of every other method count as they are, and those of "
    "{methods} run again when the run is resumed (their old results kept under `replaced/`)."
)


def current_job(exp: dict):
    """The job configuration of ``exp`` (an ``experiment.json``) as this code reads it, or None if unknown."""
    try:
        from xol.sim.reproduce.experiment import Experiment
    except ImportError:  # the simulator extra is not installed: nothing to compare
        return None
    try:
        return Experiment.from_dict(exp).job
    except Exception:  # an old or foreign format: say nothing rather than guess
        return None


def stale_lines(exp: dict) -> list[str]:
    """One line if ``exp``'s digest is not the one this code makes: :data:`LEGACY` or :data:`STALE`; else nothing."""
    job = current_job(exp)
    then = exp.get("digest")
    if job is None or then == job.digest():
        return []
    if job.accepts(then):
        from xol.sim.reproduce.experiment import LEGACY_DEFAULTS, unstated

        changed = unstated(LEGACY_DEFAULTS, job.learner)
        methods = sorted({m for m, _, _ in changed} & set(exp.get("methods", ())))
        if not methods:
            return []  # no method of this run changed: every job counts
        changes = ", ".join(f"{m}'s `{k}` (then `{old!r}`)" for m, k, old in changed)
        return [LEGACY.format(then=then, changes=changes, methods=", ".join(methods))]
    return [STALE.format(now=job.digest())]


def runs(root: Path = EXAMPLES) -> list[Run]:
    """Every committed run under ``root``, the largest (most decisions) first; a study's rows are not runs here."""
    from xol.sim.reproduce.store import stored_results

    found = []
    for exp in sorted(root.rglob("experiment.json")):
        folder = exp.parent
        if (folder.parent / "study.json").exists():
            continue  # one row of a study: shown on the study's page (:func:`study_page`)
        run_json = folder / "run.json"
        jobs = list(stored_results(folder).values())  # loose and packed (REP-10b); a damaged file is no result
        found.append(
            Run(
                folder,
                json.loads(exp.read_text(encoding="utf-8")),
                json.loads(run_json.read_text(encoding="utf-8")) if run_json.exists() else {},
                jobs,
            )
        )
    return sorted(found, key=lambda r: (-r.decisions, r.slug))


def _hours(seconds: float) -> str:
    if seconds >= 3600:
        return f"{seconds / 3600:.1f} h"
    if seconds >= 60:
        return f"{seconds / 60:.1f} min"
    return f"{seconds:.0f} s"


def describe(run: Run) -> list[str]:
    """The bullet list that says what the run is."""
    exp = run.experiment
    gammas = ", ".join(f"{g:g}" for g in exp.get("gammas", []))
    seeds = exp.get("seeds", [])
    lines = [
        f"- preset `{exp.get('name', '?')}`, configuration digest `{exp.get('digest', '?')}`",
        f"- methods: {', '.join(exp.get('methods', []))}; γ (Improved PARP): {gammas}",
        f"- {len(seeds)} seeds, {exp.get('job', {}).get('trials', '?')} trials each, "
        f"a decision every {run.decision_period} physics step(s) ({3 * run.decision_period} ms)",
        f"- jobs finished: **{len(run.jobs)} of {run.expected}**; {run.decisions:,} decisions in all",
        f"- CPU time of the jobs: {_hours(run.cpu_s)} (the sum of the job files' `timing.cpu_s`); "
        f"their wall times summed: {_hours(run.wall_s)}",
    ]
    if run.run.get("wall_s"):
        lines.append(
            f"- wall time of the last `xol reproduce` on it: {_hours(float(run.run['wall_s']))}, "
            f"{run.run.get('workers', '?')} workers, executor `{run.run.get('executor', '?')}`"
        )
    lines.append(f"- folder: `{run.rel}/`")
    lines += stale_lines(exp)
    return lines


def verdict_sentence(claims: list[tuple[str, str, str, str]]) -> str:
    """The verdicts in one plain sentence: which claims the run confirms, does not support, leaves inconclusive."""

    def ids(verdict: str) -> list[str]:
        return [cid for cid, _, _, v in claims if v == verdict]

    def names(found: list[str]) -> str:
        return found[0] if len(found) == 1 else f"{', '.join(found[:-1])} and {found[-1]}"

    parts = []
    if ids("confirmed"):
        parts.append(f"it confirms {names(ids('confirmed'))}")
    if ids("not supported"):
        parts.append(f"it does not support {names(ids('not supported'))}")
    if ids("inconclusive"):
        parts.append(
            f"{names(ids('inconclusive'))} {'stays' if len(ids('inconclusive')) == 1 else 'stay'} inconclusive"
        )
    return f"In short: {'; '.join(parts)}." if parts else ""


def page(run: Run) -> str:
    """The MyST page of one run."""
    up = "../../../"
    exp = run.experiment
    title = f"Run `{run.slug}`: preset `{exp.get('name', '?')}`, {len(run.jobs)} jobs"
    out = [
        f"# {title}",
        "",
        f"<!-- Generated by docs/_ext/xol_results.py from {run.rel}/ when the site is built; do not edit. -->",
        "",
    ]
    out += describe(run) + [""]
    claims = run.claims()
    if claims:
        out += [
            "## Verdicts on the paper's claims",
            "",
            "As the run's report computes them, by REP-15's criteria as revised after the runs (issue 29; the "
            "report gives the verdicts under Holm's procedure and by the criteria first fixed beside them):",
            "",
            "| claim | paper | verdict |",
            "|---|---|---|",
        ]
        out += [f"| {cid}. {text} | {paper} | **{verdict}** |" for cid, text, paper, verdict in claims]
        out += ["", verdict_sentence(claims), ""]
    figures = sorted(
        (run.path / "figures").glob("*.png"),
        key=lambda p: (list(FIGURES).index(p.stem) if p.stem in FIGURES else 99, p.name),
    )
    if figures:
        out += [
            "## Figures",
            "",
            "The mean across seeds as a line, ±1 standard error as a band; each figure's own caption lists "
            "the departures from the paper's settings.",
            "",
        ]
        for fig in figures:
            caption, alt = FIGURES.get(fig.stem, (fig.stem.replace("_", " "), fig.stem.replace("_", " ")))
            out += [
                f"```{{figure}} {up}{fig.relative_to(ROOT).as_posix()}",
                f":alt: {alt}",
                ":width: 100%",
                "",
                caption,
                "```",
                "",
            ]
    out += ["## Files", ""]
    for name in ("summary.csv", "blocks.csv"):
        if (run.path / name).exists():
            out.append(f"- {{download}}`{name} <{up}{run.rel}/{name}>`")
    out += [f"- the job files: `{run.rel}/jobs/` ({len(run.jobs)} files)", ""]
    if (run.path / "report.md").exists():
        out += _included(f"{up}{run.rel}/report.md", "`report.md` as `xol reproduce` wrote it")
    return "\n".join(out)


def _included(path: str, what: str) -> list[str]:
    """The section that includes a report verbatim, its links and images made relative to its folder."""
    return [
        "## The report",
        "",
        f"{what}, included verbatim.",
        "",
        f"```{{include}} {path}",
        ":start-line: 1",
        ":relative-docs: figures/",
        ":relative-images:",
        "```",
        "",
    ]


def table(all_runs: list[Run]) -> str:
    """The table of every run, the largest first, with its verdicts."""
    out = [
        "| run | preset | seeds × trials | decision every | jobs | CPU | C1 | C2 | C3 | C4 | C5 | C6 |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for run in all_runs:
        exp = run.experiment
        verdicts = {cid: verdict for cid, _, _, verdict in run.claims()}
        cells = " | ".join(verdicts.get(f"C{i}", "–") for i in range(1, 7))
        out.append(
            f"| {{doc}}`{run.slug} <runs/{run.slug}>` | `{exp.get('name', '?')}` | "
            f"{len(exp.get('seeds', []))} × {exp.get('job', {}).get('trials', '?')} | "
            f"{3 * run.decision_period} ms | {len(run.jobs)} of {run.expected} | {_hours(run.cpu_s)} | {cells} |"
        )
    out += ["", "```{toctree}", ":hidden:", "", *(f"runs/{run.slug}" for run in all_runs), "```"]
    return "\n".join(out) + "\n"


def _write(path: Path, text: str) -> None:
    if not path.exists() or path.read_text(encoding="utf-8") != text:  # unchanged files keep Sphinx's cache
        path.write_text(text, encoding="utf-8")


#: What each figure of a study's ``figures/`` shows (STU-5), for its caption and alt text.
STUDY_FIGURES = {
    "study_verdicts": (
        "The verdict on each claim in each variant (green confirmed, red not supported, yellow inconclusive, "
        "grey not tested), with the key difference and its 95 % interval in percentage points.",
        "Heat map of verdicts, claims C1 to C6 across, variants down.",
    ),
    "study_parameters": (
        "Late success against each setting a variant changes, the baseline's value included "
        "(mean ± 1 standard error across seeds).",
        "Late success rate of each method against each varied simulator setting.",
    ),
    "study_curves": (
        "Success, TimeOut, miss and short-pass rates against trials for every arm of every row (mean across "
        "seeds per block; solid the baseline's arms, dashed the rows').",
        "Learning curves of success and miss rate, one line per arm.",
    ),
    "study_seeds": (
        "Each seed's late success in each variant, Improved PARP γ = 0.8 and PAPS; the bar is the mean.",
        "Dots of per-seed late success, one row per variant.",
    ),
}

STUDIES_OUT = DOCS / "reproduction" / "studies"
STUDIES_TABLE = DOCS / "reproduction" / "studies.md"


def studies(root: Path = EXAMPLES) -> list[Path]:
    """Every committed study folder (one with a ``study.json``) under ``root``."""
    return sorted(p.parent for p in root.rglob("study.json"))


def study_page(folder: Path) -> str:
    """The MyST page of one committed study: what it cost, its figures and its report, included verbatim."""
    up = "../../../"
    rel = folder.relative_to(ROOT).as_posix()
    st = json.loads((folder / "study.json").read_text(encoding="utf-8"))
    from xol.sim.reproduce.store import stored_results

    cpu = 0.0
    jobs = 0
    for row in sorted(p.parent for p in folder.glob("*/experiment.json")):
        if (row / "jobs.jsonl.gz").is_symlink():
            continue  # a baseline borrowed from another run (the marks study's): counted there
        for result in stored_results(row).values():  # loose and packed (REP-10b)
            try:
                cpu += float(result.get("timing", {}).get("cpu_s", 0.0))
                jobs += 1
            except (AttributeError, TypeError, ValueError):
                continue
    out = [
        f"# Study `{st.get('name', '?')}`",
        "",
        f"<!-- Generated by docs/_ext/xol_results.py from {rel}/ when the site is built; do not edit. -->",
        "",
        f"- {len(st.get('variants', []))} variants, {len(st.get('base', {}).get('seeds', []))} seeds per arm",
        f"- {jobs} job files; CPU time of the jobs: {_hours(cpu)} (the sum of their `timing.cpu_s`)",
        f"- folder: `{rel}/`; rerun one row with `xol reproduce --study {st.get('name', '?')} --variant NAME`",
    ]
    base = folder / "default" / "experiment.json"
    if not base.exists():
        base = next(iter(sorted(folder.glob("*/experiment.json"))), base)
    if base.exists():
        out += stale_lines(json.loads(base.read_text(encoding="utf-8")))
    out.append("")
    # The verdicts in words come first (the report opens with them), the figures after (issue 31).
    if (folder / "study.md").exists():
        out += _included(f"{up}{rel}/study.md", "`study.md` as `xol reproduce --study` wrote it")
    figures = sorted((folder / "figures").glob("*.png"))
    if figures:
        out += ["", "## Figures", ""]
    for fig in figures:
        caption, alt = STUDY_FIGURES.get(fig.stem, (fig.stem.replace("_", " "), fig.stem.replace("_", " ")))
        out += [f"```{{figure}} {up}{fig.relative_to(ROOT).as_posix()}", f":alt: {alt}", ":width: 100%", "", caption]
        out += ["```", ""]
    return "\n".join(out)


def _study_slug(folder: Path) -> str:
    return folder.relative_to(EXAMPLES).as_posix().replace("/", "-")


def _write_pages(folder: Path, pages: dict[str, str]) -> None:
    """Write ``{file name: text}`` into ``folder`` and remove the pages there that are no longer made."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, text in pages.items():
        _write(folder / name, text)
    for stale in folder.glob("*.md"):
        if stale.name not in pages:
            stale.unlink()


#: The per-reading sentences of what the reproduction finds (REP-21), included by the front page and the results.
HEADLINE = DOCS / "reproduction" / "headline.md"


def write_headline() -> None:
    """Write :data:`HEADLINE` from the ``marks`` study's job files (``xol.sim.reproduce.headline``)."""
    from xol.sim.reproduce.headline import markdown

    _write(HEADLINE, markdown() + "\n")


def write_result_pages(app=None) -> list[Run]:
    """Write a page per committed run and study and their tables; remove pages of runs that are gone."""
    write_headline()
    all_runs = runs()
    _write_pages(OUT, {f"{run.slug}.md": page(run) for run in all_runs})
    _write(TABLE, table(all_runs))
    found = studies()
    _write_pages(STUDIES_OUT, {f"{_study_slug(f)}.md": study_page(f) for f in found})
    lines = ["No study is committed yet: `xol reproduce --study sensitivity` makes one.", ""] if not found else []
    lines += [f"- {{doc}}`{_study_slug(f)} <studies/{_study_slug(f)}>`" for f in found]
    if found:
        lines += ["", "```{toctree}", ":hidden:", "", *(f"studies/{_study_slug(f)}" for f in found), "```"]
    _write(STUDIES_TABLE, "\n".join(lines) + "\n")
    return all_runs
