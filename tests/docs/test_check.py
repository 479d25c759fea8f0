"""The parts of `make docs-check` (docs/check.py) that need no browser (issue 7)."""

from __future__ import annotations

from docs import check

PAGE = (
    '<html><head><title>PRJ as a fixpoint - xol 0.1.0</title></head><body>'
    '<article id="furo-main-content"><h1>PRJ as a fixpoint<a class="headerlink">¶</a></h1>'
    '<pre>Traceback (most recent call last):\n  ...</pre><p>text</p></article></body></html>'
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
        '<ul role="list" class="search"><li class="kind-object"><a href="reference/api/core.html#x" data-score="2">x</a>'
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
