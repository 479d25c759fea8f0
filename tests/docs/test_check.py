"""The parts of `make docs-check` (docs/check.py) that need no browser (issue 7)."""

from __future__ import annotations

from docs import check

PAGE = (
    "<html><head><title>PRJ as a fixpoint - xol 0.1.0</title></head><body>"
    '<article id="furo-main-content"><h1>PRJ as a fixpoint<a class="headerlink">¶</a></h1>'
    "<pre>Traceback (most recent call last):\n  ...</pre><p>text</p></article></body></html>"
)


def test_a_rendered_page_passes():
    assert check.check_page(PAGE) == []


def test_a_traceback_in_prose_or_a_raw_directive_fails():
    bad = PAGE.replace("<p>text</p>", "<p>Traceback (most recent call last): boom</p><p>```{automodule}</p>")
    problems = check.check_page(bad)
    assert any("Traceback" in p for p in problems) and any("```{" in p for p in problems)


def test_a_page_without_its_article_or_heading_fails():
    assert "no main article" in check.check_page("<html><h1>x</h1></html>")
    assert "no first heading" in check.check_page('<article id="furo-main-content"></article>')


def test_search_results_are_read_from_the_result_list():
    dom = (
        '<ul class="bd-toc"><li class="kind-text"><a href="nav.html">nav</a></li></ul>'
        '<ul role="list" class="search"><li class="kind-object">'
        '<a href="reference/api/core.html#x" data-score="2">x</a>'
        '</li><li class="kind-text"><a href="explanation/rationality-detours.html">R</a></li></ul>'
    )
    assert check.search_results(dom) == ["reference/api/core.html#x", "explanation/rationality-detours.html"]
    assert check.search_results("<p>no results</p>") == []


def test_missing_chromium_is_reported_with_the_apt_command(monkeypatch, capsys):
    monkeypatch.setattr(check, "find_chromium", lambda: None)
    assert check.main([]) == 2
    assert "apt-get install -y chromium" in capsys.readouterr().err


def test_missing_assets_are_found(tmp_path):
    (tmp_path / "_static").mkdir()
    (tmp_path / "_static" / "a.png").write_bytes(b"")
    (tmp_path / "tutorials").mkdir()
    dom = '<img src="../_static/a.png"><img src="../_static/b.gif"><script src="https://x/y.js"></script>'
    assert check.missing_assets(tmp_path, "tutorials/page.html", dom) == ["missing ../_static/b.gif"]


def test_the_page_measurements_are_read_from_the_probe_meta():
    """The probe's figures come back through the dumped DOM's <meta name="xol-check">."""
    dom = (
        '<head><meta name="xol-check" content="{&quot;width&quot;: 400, &quot;scrollWidth&quot;: 612, '
        '&quot;wide&quot;: [&quot;table.docutils&quot;], &quot;blocks&quot;: 3, &quot;buttons&quot;: 2}"></head>'
    )
    figures = check.probe(dom)
    assert figures == {"width": 400, "scrollWidth": 612, "wide": ["table.docutils"], "blocks": 3, "buttons": 2}
    assert check.copy_problems(figures) == ["1 of 3 code blocks have no copy button"]
    assert check.overflow_problems(figures) == ["overflows at 400 px: 612 px wide (table.docutils)"]
    fine = {"width": 400, "scrollWidth": 400, "wide": [], "blocks": 2, "buttons": 2}
    assert check.copy_problems(fine) == [] and check.overflow_problems(fine) == []
    # A page where the probe never ran is a failure, not a pass.
    assert check.probe("<head></head>") is None
    assert check.copy_problems(None) and check.overflow_problems(None)


def test_clause_ids_in_prose_must_be_links():
    """A clause id in a paragraph that is no link is reported; code, links, headings and the clause's own id are not."""
    page = (
        '<article id="furo-main-content"><h2>DET-1 in a heading</h2>'
        '<p class="xol-clause" id="det-1"><strong>DET-1</strong> (MUST). The first position …</p>'
        '<p>See <a href="core.html#det-2">DET-2</a> and <code>DET-3</code>, but PRJ-1 is bare; '
        "so is REP-7a, and NOT-9 is no clause.</p>"
        '<div class="highlight"><pre>PRJ-2</pre></div></article>'
    )
    ids = {"DET-1", "DET-2", "DET-3", "PRJ-1", "PRJ-2", "REP-7a"}
    assert check.unlinked_clauses(page, ids) == ["PRJ-1", "REP-7a"]
