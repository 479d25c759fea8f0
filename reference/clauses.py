"""The machine-readable index of the spec's clauses.

Every clause in ``spec/*.md`` (but README.md, and outside fenced code) is written as a MyST target line ``(ID)=``
followed by a paragraph that starts ``**ID** (LEVEL).``, where LEVEL is
MUST, SHOULD or MAY (RFC 2119).  This module parses those files into
``reference/clauses.json`` (shipped as ``xol/clauses.json``), which tests and
conformance vectors use to cite clauses.

``python -m xol.clauses write`` regenerates the index; ``check`` fails if the
committed index differs from the Markdown.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

__all__ = ["parse", "load", "build_index", "main", "CLAUSE_ID", "LEVELS"]

#: Regular expression of a clause id: capitals and digits, a hyphen, a number and an optional
#: lower-case letter (``VEC-1``, ``REP-13c``).
CLAUSE_ID = r"[A-Z][A-Z0-9]*-[0-9]+[a-z]?"
#: The RFC 2119 levels a clause can have, as written in its ``**ID** (LEVEL).`` head.
LEVELS = ("MUST", "SHOULD", "MAY")
_TARGET = re.compile(rf"^\(({CLAUSE_ID})\)=\s*$")
_HEAD = re.compile(rf"^\*\*({CLAUSE_ID})\*\* \((MUST|SHOULD|MAY)\)\.\s*(.*)$")
_SECTION = re.compile(r"^(#{1,6})\s+(.*?)\s*$")

_HERE = Path(__file__).resolve().parent
INDEX_PATH = _HERE / "clauses.json"
SPEC_DIR = _HERE.parent / "spec"


def parse(text: str, filename: str) -> list[dict]:
    """The clauses of one spec file, in order, with level, section and text."""
    lines = text.splitlines()
    clauses = []
    section = ""
    i = 0
    in_code = False
    while i < len(lines):
        if lines[i].lstrip().startswith("```"):
            in_code = not in_code
            i += 1
            continue
        if in_code:
            i += 1
            continue
        head = _SECTION.match(lines[i])
        if head:
            section = head.group(2)
        target = _TARGET.match(lines[i])
        if not target:
            i += 1
            continue
        cid = target.group(1)
        j = i + 1
        m = _HEAD.match(lines[j]) if j < len(lines) else None
        if not m or m.group(1) != cid:
            raise ValueError(f"{filename}:{i + 1}: target ({cid})= must be followed by '**{cid}** (LEVEL). ...'")
        body = [m.group(3)]
        j += 1
        while j < len(lines) and lines[j].strip() and not _TARGET.match(lines[j]):
            body.append(lines[j].strip())
            j += 1
        text_ = " ".join(body).strip()
        level = m.group(2)
        if level not in text_:
            raise ValueError(f"{filename}:{i + 1}: clause {cid} is {level} but its text does not use the word {level}")
        clauses.append({"id": cid, "level": level, "file": filename, "section": section, "text": text_})
        i = j
    return clauses


def build_index(spec_dir: Path = SPEC_DIR) -> dict:
    """Parse every ``*.md`` file of ``spec_dir`` into one index; ids must be unique."""
    clauses: dict[str, dict] = {}
    for path in sorted(p for p in spec_dir.glob("*.md") if p.name != "README.md"):
        for c in parse(path.read_text(encoding="utf-8"), f"spec/{path.name}"):
            if c["id"] in clauses:
                raise ValueError(f"clause {c['id']} is defined twice ({clauses[c['id']]['file']}, {c['file']})")
            clauses[c["id"]] = {k: v for k, v in c.items() if k != "id"}
    return {"format": "xol-clause-index", "version": 1, "clauses": clauses}


def _dump(index: dict) -> str:
    return json.dumps(index, indent=1, sort_keys=True, ensure_ascii=False) + "\n"


def load() -> dict[str, dict]:
    """The shipped clause index: ``{id: {level, file, section, text}}``."""
    return json.loads(INDEX_PATH.read_text(encoding="utf-8"))["clauses"]


def main(argv: list[str] | None = None) -> int:
    """``write`` regenerates the index; ``check`` exits 1 if it is stale."""
    argv = sys.argv[1:] if argv is None else argv
    mode = argv[0] if argv else "check"
    if mode in ("-h", "--help"):
        print(
            "usage: xol spec-index [write|check]\n\nwrite regenerates reference/clauses.json from spec/; "
            "check (the default) exits 1 if it is stale"
        )
        return 0
    fresh = _dump(build_index())
    if mode == "write":
        INDEX_PATH.write_text(fresh, encoding="utf-8")
        print(f"wrote {INDEX_PATH} ({len(json.loads(fresh)['clauses'])} clauses)")
        return 0
    if mode == "check":
        current = INDEX_PATH.read_text(encoding="utf-8") if INDEX_PATH.exists() else ""
        if current != fresh:
            print("the clause index is stale: run `make spec-index`", file=sys.stderr)
            return 1
        print("clause index up to date")
        return 0
    print(f"xol spec-index: unknown mode {mode!r}; choose write or check", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
