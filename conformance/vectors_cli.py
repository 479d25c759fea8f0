"""``xol vectors``: generate, check or list the conformance vectors.

``generate`` writes every generated file (``<family>/generated.json``) from
the reference; ``check`` regenerates them in memory, fails on any
difference with the files on disk, and checks every file, the hand-written
edge cases included, against its schema (VEC-11); ``list`` prints the
families and their vector counts.  Spec: ``spec/conformance.md``, *Vectors*.
"""

from __future__ import annotations

import argparse
import difflib
import sys
from functools import lru_cache
from pathlib import Path

from .vectors import VECTOR_DIR, dump, load_suite

__all__ = ["generated_files", "write_generated", "stale_files", "main"]


@lru_cache(maxsize=1)
def generated_files() -> dict[str, str]:
    """``{relative path: text}`` of every generated vector file (deterministic, so cached)."""
    from .beyond_family import beyond_vector_files
    from .generate import core_vector_files
    from .learner_families import learner_vector_files

    files = {**core_vector_files(), **learner_vector_files(), **beyond_vector_files()}
    return {path: dump(content) for path, content in sorted(files.items())}


def write_generated(directory: Path | str = VECTOR_DIR) -> list[str]:
    """Write the generated files under ``directory``; return their paths."""
    directory = Path(directory)
    written = []
    for rel, text in generated_files().items():
        path = directory / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        written.append(rel)
    return written


def stale_files(directory: Path | str = VECTOR_DIR) -> dict[str, str]:
    """``{relative path: unified diff}`` for each generated file that differs on disk."""
    directory = Path(directory)
    stale = {}
    for rel, text in generated_files().items():
        path = directory / rel
        current = path.read_text(encoding="utf-8") if path.exists() else ""
        if current != text:
            diff = difflib.unified_diff(
                current.splitlines(), text.splitlines(), f"{rel} (on disk)", f"{rel} (regenerated)", lineterm="", n=1
            )
            stale[rel] = "\n".join(list(diff)[:40])
    return stale


def main(argv: list[str] | None = None) -> int:
    """``xol vectors {generate,check,list} [--dir DIR]``."""
    parser = argparse.ArgumentParser(prog="xol vectors", description=__doc__.splitlines()[0])
    parser.add_argument("action", choices=("generate", "check", "list"))
    parser.add_argument("--dir", default=str(VECTOR_DIR), help="the vector directory (default: the shipped one)")
    args = parser.parse_args(argv)
    if args.action == "generate":
        for rel in write_generated(args.dir):
            print(f"wrote {rel}")
        return 0
    suite = load_suite(args.dir)
    if args.action == "list":
        counts: dict[str, int] = {}
        for _, v in suite.vectors:
            counts[v["family"]] = counts.get(v["family"], 0) + 1
        for family, n in counts.items():
            print(f"{family:24s} {n:5d}")
        return 0 if not suite.problems else 1
    code = 0
    for problem in suite.problems:
        print(f"malformed: {problem}", file=sys.stderr)
        code = 1
    for rel, diff in stale_files(args.dir).items():
        print(f"stale: {rel} differs from the reference; run `xol vectors generate`\n{diff}", file=sys.stderr)
        code = 1
    if code == 0:
        print(f"{len(suite.vectors)} vectors well-formed; generated files up to date")
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
