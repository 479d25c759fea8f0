"""The Sphinx site builds with -W, and every spec clause has an anchor in it (issue 7).

One build of the whole site, shared by the tests of this module, into a
temporary folder; it takes a few seconds to a minute.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
from docutils.nodes import make_id

import xol.clauses

from .ext import load_ext

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"

# One group: under `-n 2 --dist loadgroup` the build runs once, on one worker.
pytestmark = pytest.mark.xdist_group("docs")

_ID = re.compile(r'\bid="([^"]+)"')


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """Build the site as `make docs` does (warnings are errors) into a temp dir."""
    out = tmp_path_factory.mktemp("docs") / "html"
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", str(DOCS), str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, f"sphinx -W failed:\n{proc.stdout}\n{proc.stderr}"
    return out


def _ids(page: Path) -> set[str]:
    return set(_ID.findall(page.read_text(encoding="utf-8")))


def test_every_clause_has_an_anchor(site):
    """Each id of xol.clauses.load() is an HTML id on the page of its spec file."""
    clauses = xol.clauses.load()
    assert clauses
    missing = []
    for cid, c in clauses.items():
        page = site / "reference" / "spec" / (Path(c["file"]).stem + ".html")
        anchor = make_id(cid)  # what docutils/Sphinx emit for the target `(DET-1)=`: "det-1"
        if not page.exists() or anchor not in _ids(page):
            missing.append(f"{cid} (#{anchor} in {page.relative_to(site)})")
    assert not missing, "clauses without an anchor: " + ", ".join(missing)


def test_clause_anchor_is_the_clause(site):
    """The anchor sits on the clause's own paragraph, which opens with its bold id."""
    html = (site / "reference" / "spec" / "core.html").read_text(encoding="utf-8")
    assert re.search(r'<p class="xol-clause" id="det-1"><strong>DET-1</strong> \(MUST\)', html)


def test_the_four_sections_are_in_the_site(site):
    for page in ("index", "tutorials/index", "howto/index", "explanation/index", "reference/index"):
        assert (site / f"{page}.html").exists(), page


def test_search_index_is_written(site):
    text = (site / "searchindex.js").read_text(encoding="utf-8")
    assert "detour" in text.lower()


def _results_module():
    return load_ext("xol_results")


def test_results_pages_are_read_from_the_committed_runs():
    """The results pages list every committed run, the largest first, with the report's own verdicts.

    Nothing on them is hand-written (issue 17): the job counts are the job
    files in each folder, the expected count follows from experiment.json
    (Improved PARP once per γ, every other method once, per seed), and the
    verdicts are the rows of the run's report.md.
    """
    results = _results_module()
    runs = results.runs()
    folders = {r.path for r in runs}
    example = ROOT / "sim" / "reproduce" / "example"
    assert example in folders, "the quick example (make demo's run) is a committed run"
    assert all((f / "experiment.json").exists() for f in folders)
    decisions = [r.decisions for r in runs]
    assert decisions == sorted(decisions, reverse=True), "the largest run comes first"
    quick = next(r for r in runs if r.path == example)
    exp = quick.experiment
    others = [m for m in exp["methods"] if m != "improved_parp"]
    assert quick.expected == len(exp["seeds"]) * (len(exp["gammas"]) + len(others))
    from xol.sim.reproduce.store import stored_results

    assert len(quick.jobs) == len(stored_results(example)) == quick.expected  # loose or packed (REP-10b)
    for run in runs:
        page = results.page(run)
        report = (run.path / "report.md").read_text(encoding="utf-8")
        for cid, verdict in re.findall(r"^\| (C\d)\. .*\| \*\*([a-z ]+)\*\* \|$", report, flags=re.M):
            assert re.search(rf"^\| {cid}\. .*\| \*\*{verdict}\*\* \|$", page, flags=re.M), (run.slug, cid)
        assert f"{len(run.jobs)} of {run.expected}" in page
    table = results.table(runs)
    rows = [line for line in table.splitlines() if line.startswith("| {doc}")]
    assert [r.slug for r in runs] == [re.search(r"<runs/([^>]+)>", line).group(1) for line in rows]


def test_a_run_page_says_its_verdicts_in_one_plain_sentence():
    results = _results_module()
    claims = [
        ("C1", "t", "p", "not supported"),
        ("C2", "t", "p", "inconclusive"),
        ("C3", "t", "p", "not supported"),
        ("C4", "t", "p", "confirmed"),
    ]
    assert results.verdict_sentence(claims) == (
        "In short: it confirms C4; it does not support C1 and C3; C2 stays inconclusive."
    )
    assert results.verdict_sentence([("C5", "t", "p", "inconclusive"), ("C6", "t", "p", "inconclusive")]) == (
        "In short: C5 and C6 stay inconclusive."
    )


def test_a_committed_study_has_a_page_and_its_rows_are_not_runs():
    """Each committed study (a folder with study.json) gets a page of its own; its rows stay off the runs table."""
    results = _results_module()
    studies = results.studies()
    assert studies, "at least one study is committed under sim/reproduce/example/"
    run_folders = {r.path for r in results.runs()}
    for folder in studies:
        assert not any(p.parent == folder for p in run_folders), folder
        page = results.study_page(folder)
        assert f"{folder.relative_to(ROOT).as_posix()}/study.md" in page
        jobs = len(list(folder.glob("*/jobs/*.json")))
        assert f"{jobs} job files" in page


def test_intersphinx_inventories_are_current():
    """docs/_intersphinx/*.inv are exactly what make_inventories.py writes from its table."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_inventories", DOCS / "_intersphinx" / "make_inventories.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    for key, (project, version, entries) in module.ENTRIES.items():
        committed = (DOCS / "_intersphinx" / f"{key}.inv").read_bytes()
        assert committed == module.render(project, version, entries), (
            f"run docs/_intersphinx/make_inventories.py ({key})"
        )


def test_every_module_has_an_api_page_in_a_group():
    """Each module of xol, xol.sim and xol.conformance is in a group of the API reference (issue 17)."""
    module = load_ext("xol_api")
    assert module.ungrouped() == [], "add these modules to a group of docs/_ext/xol_api.py GROUPS"
    for group in module.GROUPS:
        mods = module.modules_of(group)
        assert len(mods) == len(set(mods))
    assert "xol.penalty_level" in module.modules_of("core")


def test_each_module_has_its_own_page(site):
    """One page per module, with the module's objects on it (the API is not one long page)."""
    page = site / "reference" / "api" / "xol.penalty_level.html"
    html = page.read_text(encoding="utf-8")
    assert 'id="xol.penalty_level.penalty_level"' in html
    assert 'id="xol.prj.prj"' not in html


def test_the_bibtex_on_the_front_page_agrees_with_citation_cff():
    """Title, authors and year of the paper are the same in CITATION.cff and the front page's BibTeX."""
    import yaml

    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    paper = cff["preferred-citation"]
    index = (DOCS / "index.md").read_text(encoding="utf-8")
    entry = re.search(r"@incollection\{[^,]+,(.*?)\n\}", index, re.S).group(1)
    assert re.search(r"title\s*=\s*\{" + re.escape(paper["title"]) + r"\}", entry)
    assert f"year      = {{{paper['year']}}}" in entry
    authors = " and ".join(f"{a['family-names']}, {a['given-names']}" for a in paper["authors"])
    assert f"{{{authors}}}" in entry
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"


def test_every_page_links_its_source(site):
    """A source link on every page (issue 17): furo's view button, to the repository or the copied source."""
    missing = []
    for page in site.rglob("*.html"):
        rel = page.relative_to(site).as_posix()
        if rel.startswith(("_", "search", "genindex", "py-modindex")):
            continue
        text = page.read_text(encoding="utf-8")
        if 'class="view-this-page"' not in text and "_sources/" not in text:
            missing.append(rel)
    assert not missing, missing[:5]


_ENTRY = re.compile(r'<dl class="py (\w+)">\s*<dt class="sig[^"]*" id="([^"]+)">.*?</dt>\s*<dd>(.*?)</dd>', re.S)


def test_no_api_entry_is_empty(site):
    """Every attribute, constant, property, function and class of the API reference has a description (issue 17)."""
    empty = []
    for page in sorted((site / "reference" / "api").glob("*.html")):
        for kind, name, body in _ENTRY.findall(page.read_text(encoding="utf-8")):
            if not re.sub(r"<[^>]+>", "", body).strip():
                empty.append(f"{kind} {name}")
    assert not empty, f"{len(empty)} API entries without a description: {empty[:40]}"
