"""The examples in xol's docstrings and in the docs pages run and show what they say (issue 7).

Every module of the ``xol`` package is imported and its doctests run with
:func:`doctest.testmod`; the soccer modules are left to
``tests/sim/test_soccer_doctests.py``, which runs them already.  The pages
under ``docs/`` that hold ``>>>`` examples (tutorials, explanations) are run
with :func:`doctest.testfile`, so the site's code stays true.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE

#: Packages whose doctests another test file runs already.
COVERED_ELSEWHERE = ("xol.sim.soccer",)


def _modules() -> list[str]:
    # xol.sim and xol.conformance live in their own folders (setup.py), so
    # they are walked as packages of their own, not found under xol.__path__.
    names = set()
    for package in ("xol", "xol.sim", "xol.conformance"):
        mod = importlib.import_module(package)
        names.add(package)
        for info in pkgutil.walk_packages(mod.__path__, prefix=package + "."):
            names.add(info.name)
    return sorted(n for n in names if not n.startswith(COVERED_ELSEWHERE))


def _pages() -> list[Path]:
    pages = sorted((ROOT / "docs").rglob("*.md"))
    return [p for p in pages if "_build" not in p.parts and ">>> " in p.read_text(encoding="utf-8")]


@pytest.mark.parametrize("name", _modules())
def test_module_doctests(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=FLAGS, report=True)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"


@pytest.mark.parametrize("page", _pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_page_doctests(page):
    result = doctest.testfile(str(page), module_relative=False, optionflags=FLAGS, report=True, encoding="utf-8")
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {page}"
