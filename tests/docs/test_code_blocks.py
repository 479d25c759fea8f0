"""Every shell and Python block of the docs runs as shown (issue 17).

A reader pastes a block into a terminal at the root of a fresh clone, after
the README's two commands (``make demo``, ``make test``), so ``.venv`` exists
but is not activated.  This test does the same for every ````sh`` and
````python`` block of the pages under ``docs/`` and of ``README.md``:

* a shell block runs in ``bash -e`` in a scratch folder that holds links to
  everything at the root of the checkout (``.venv`` is the environment this
  test runs in), with the ``PATH`` of the test: a bare ``xol`` fails there,
  as it would for the reader, unless the block activates ``.venv`` first;
* the Python blocks of a page run in order in one interpreter, as a reader
  pastes them one after the other into one session (a later block may use
  what an earlier one defined); the test names the first block that fails.

A block that cannot run here says so on the page, in its first line:
``# not run by the docs test: <why>`` (for instance, it takes hours, or it
needs a Ray cluster).  The reason is shown to the reader, who then knows
what to expect; the test checks that the reason is not empty.  Interactive
``>>>`` examples are run by ``test_doctests.py``.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"

# Blocks share nothing, but the soccer and conformance ones use both cores:
# keep them on one worker, beside the docs build.
pytestmark = pytest.mark.xdist_group("docs-blocks")

FENCE = re.compile(r"^```(sh|bash|shell|python)[ \t]*\n(.*?)^```[ \t]*$", re.M | re.S)
NOT_RUN = re.compile(r"^# not run by the docs test:(.*)$")
#: Pages written at build time (generated from code, with no blocks of their own).
GENERATED = ("_build", "_generated", "reference/api/xol", "reproduction/runs")


def pages() -> list[Path]:
    """The pages under ``docs/`` (README.md's Quick start is what runs this test; its Python block is
    in ``test_readme_python_block_runs``)."""
    found = []
    for page in sorted(DOCS.rglob("*.md")):
        rel = page.relative_to(DOCS).as_posix()
        if not any(rel.startswith(g) for g in GENERATED):
            found.append(page)
    return found


def blocks() -> list[tuple[str, str, str]]:
    """``(id, language, code)`` for every runnable block, ``id`` = page:line."""
    out = []
    for page in pages():
        text = page.read_text(encoding="utf-8")
        for m in FENCE.finditer(text):
            line = text[: m.start()].count("\n") + 1
            out.append((f"{page.relative_to(ROOT).as_posix()}:{line}", m.group(1), m.group(2)))
    return out


@pytest.fixture(scope="module")
def scratch(tmp_path_factory) -> Path:
    """A folder that looks like the root of the clone, so writes stay out of the checkout."""
    root = tmp_path_factory.mktemp("clone")
    for entry in ROOT.iterdir():
        if entry.name in (".venv", "results", ".git") or entry.name.startswith(".pytest"):
            continue
        (root / entry.name).symlink_to(entry)
    (root / ".venv").symlink_to(Path(sys.prefix))
    return root


ALL = blocks()
SHELL = [b for b in ALL if b[1] != "python"]
PYTHON_PAGES = sorted({b[0].rsplit(":", 1)[0] for b in ALL if b[1] == "python"})

#: Runs the blocks given as JSON on stdin in one namespace; says which one failed.
DRIVER = """
import json, sys, traceback
ns = {"__name__": "__main__"}
for where, code in json.load(sys.stdin):
    try:
        exec(compile(code, where, "exec"), ns)
    except BaseException:
        traceback.print_exc()
        print("FAILED BLOCK " + where, file=sys.stderr)
        sys.exit(1)
"""


def _skip_reason(code: str) -> str | None:
    first = code.splitlines()[0] if code.strip() else ""
    marker = NOT_RUN.match(first)
    return marker.group(1).strip() if marker else None


def _env() -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH")}
    env["MPLBACKEND"] = "Agg"
    return env


def test_the_pages_have_blocks_to_run():
    """The collector finds the blocks (a wrong pattern would make every test below vacuous)."""
    assert len(SHELL) >= 10
    for where, _, code in ALL:
        reason = _skip_reason(code)
        assert reason is None or reason, f"{where}: say on the page why the block is not run"


@pytest.mark.parametrize(("where", "language", "code"), SHELL, ids=[b[0] for b in SHELL])
def test_shell_block_runs_as_shown(where, language, code, scratch):
    reason = _skip_reason(code)
    if reason is not None:
        pytest.skip(f"the page says: {reason}")
    proc = subprocess.run(
        ["bash", "-e", "-o", "pipefail", "-c", code],
        cwd=scratch,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=300,
        stdin=subprocess.DEVNULL,
    )
    assert proc.returncode == 0, (
        f"{where}: the block exits with {proc.returncode}\n--- block\n{code}\n--- stdout\n{proc.stdout[-2000:]}"
        f"\n--- stderr\n{proc.stderr[-2000:]}"
    )


@pytest.mark.parametrize("page", PYTHON_PAGES)
def test_python_blocks_of_a_page_run_in_order(page, scratch):
    import json

    code = [
        (where, c)
        for where, lang, c in ALL
        if lang == "python" and where.startswith(page + ":") and _skip_reason(c) is None
    ]
    proc = subprocess.run(
        [sys.executable, "-c", DRIVER],
        cwd=scratch,
        env=_env(),
        input=json.dumps(code),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, f"{page}: {proc.stderr[-3000:]}"


def test_readme_python_block_runs(scratch):
    """The Python block of README.md ("Using the core") runs as shown."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    code = [m.group(2) for m in FENCE.finditer(text) if m.group(1) == "python"]
    assert code, "README.md has a Python block"
    for block in code:
        proc = subprocess.run([sys.executable, "-c", block], cwd=scratch, capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
