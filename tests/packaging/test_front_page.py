"""What a new user meets first: the docs' front page and the README (issue 31).

The front page's example trains, plots and saves in ten lines, and runs as
shown (``tests/docs/test_code_blocks.py`` runs it too; this test also checks
what it writes); the abbreviations are spelled out where they first appear;
the README says how long its two commands take and where the docs are.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FRONT = ROOT / "docs" / "index.md"
README = ROOT / "README.md"

PYTHON_BLOCK = re.compile(r"^```python[ \t]*\n(.*?)^```[ \t]*$", re.M | re.S)

#: Each abbreviation of the two pages, and the words it stands for.
SPELLED_OUT = {
    "XoL": "Exploitation-oriented Learning",
    "PRJ": "Penalty Rule Judgment",
    "RPM": "Rational Policy Making algorithm",
    "PARP": "Penalty Avoiding Rational Policy Making",
    "PAPS": "Penalty Avoiding Profit Sharing",
}


def first_use_unexplained(text: str, window: int = 120) -> list[str]:
    """The abbreviations whose first use in ``text`` (after the title) has not their words within ``window`` chars."""
    body = text.split("\n", 1)[1]
    missing = []
    for short, words in SPELLED_OUT.items():
        at = re.search(rf"\b{re.escape(short)}\b", body)
        if at is None:
            continue
        near = re.sub(r"\s+", " ", body[max(0, at.start() - window) : at.end() + window])
        if words not in near:
            missing.append(short)
    return missing


def test_first_use_unexplained_finds_a_bare_abbreviation():
    assert first_use_unexplained("# t\nPARP needs O(MN²); the Penalty Avoiding Rational Policy Making algorithm") == []
    text = "# t\n" + "PAPS is quick. " + "x " * 100 + "Penalty Avoiding Profit Sharing (PAPS)"
    assert first_use_unexplained(text) == ["PAPS"]


@pytest.mark.parametrize("page", [FRONT, README], ids=["docs/index.md", "README.md"])
def test_abbreviations_are_spelled_out_where_they_first_appear(page):
    assert first_use_unexplained(page.read_text(encoding="utf-8")) == []


def test_the_front_page_defines_m_and_n_before_the_memory_orders():
    text = FRONT.read_text(encoding="utf-8")
    assert text.index("`M` actions and `N` states") < text.index("O(MN")


def test_the_front_page_shows_a_picture_that_exists():
    text = FRONT.read_text(encoding="utf-8")
    pictures = re.findall(r"^```\{(?:figure|image)\} (\S+)", text, re.M)
    assert pictures, "the front page has a figure"
    for picture in pictures:
        assert (FRONT.parent / picture).is_file(), picture


def test_the_front_page_example_trains_plots_and_saves_in_ten_lines(tmp_path):
    (code,) = PYTHON_BLOCK.findall(FRONT.read_text(encoding="utf-8"))
    lines = [line for line in code.splitlines() if line.strip()]
    assert len(lines) <= 10, code
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["MPLBACKEND"] = "Agg"
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    written = {p.name for p in tmp_path.iterdir()}
    plots = [name for name in written if name.endswith(".png")]
    saved = [name for name in written if name.endswith(".npz")]
    assert len(plots) == 1 and len(saved) == 1, written
    assert (tmp_path / plots[0]).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    from xol import ImprovedPARP, persist

    agent = persist.load(tmp_path / saved[0])
    assert isinstance(agent, ImprovedPARP) and agent.config.gamma == 0.0
    assert agent.n.sum() > 0  # it was trained before it was saved


def test_the_readme_says_how_long_each_quick_start_command_takes():
    text = README.read_text(encoding="utf-8")
    quick = text.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    for command in ("make demo", "make test"):
        rows = [line for line in quick.splitlines() if line.startswith(f"| `{command}`")]
        assert rows and re.search(r"\d+ (minutes?|s)\b", rows[0]), f"{command}: {rows}"


def test_the_readme_points_to_pages_that_exist():
    text = README.read_text(encoding="utf-8")
    links = re.findall(r"\]\(([^)#]+)\)", text)
    assert "docs/index.md" in links
    assert [link for link in links if not (ROOT / link).exists()] == []


def test_the_readme_keeps_a_section_for_what_the_reproduction_finds():
    text = README.read_text(encoding="utf-8")
    assert "\n## What the reproduction finds\n" in text
