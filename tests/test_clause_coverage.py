"""The clause index is current, every cited clause exists, every MUST clause is cited."""

import re
from pathlib import Path

import pytest

from xol import clauses

TESTS = Path(__file__).parent
MARK = re.compile(r"mark\.spec\(([^)]*)\)", re.S)
ID = re.compile(rf"[\"']({clauses.CLAUSE_ID})[\"']")


def cited() -> dict[str, set[str]]:
    """Clause id -> the test files that cite it with ``pytest.mark.spec``."""
    out: dict[str, set[str]] = {}
    for path in TESTS.rglob("*.py"):
        for m in MARK.finditer(path.read_text(encoding="utf-8")):
            for cid in ID.findall(m.group(1)):
                out.setdefault(cid, set()).add(str(path.relative_to(TESTS)))
    return out


def test_index_is_current():
    fresh = clauses.build_index()
    assert clauses.load() == fresh["clauses"], "spec/ changed: run `make spec-index`"


def test_every_cited_clause_exists():
    index = clauses.load()
    unknown = {cid: files for cid, files in cited().items() if cid not in index}
    assert not unknown, f"tests cite clauses that spec/ does not define: {unknown}"


def test_every_must_clause_is_cited_by_a_test():
    index = clauses.load()
    refs = cited()
    missing = sorted(cid for cid, c in index.items() if c["level"] == "MUST" and cid not in refs)
    assert not missing, f"MUST clauses cited by no test: {missing}"


def test_parser_rejects_a_clause_without_its_word():
    with pytest.raises(ValueError, match="does not use the word MUST"):
        clauses.parse("(X-1)=\n**X-1** (MUST). It should be so.\n", "t.md")
    with pytest.raises(ValueError, match="must be followed"):
        clauses.parse("(X-1)=\nno head\n", "t.md")
    got = clauses.parse("# S\n(X-1)=\n**X-1** (MAY). It MAY be so,\nand more.\n", "t.md")
    assert got == [{"id": "X-1", "level": "MAY", "file": "t.md", "section": "S", "text": "It MAY be so, and more."}]
