"""Reports of a conformance run: the table, JUnit XML, JSON and the exit code.

Spec: ``spec/conformance.md`` section *Runner* (CONF-3, CONF-4).
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from collections import Counter
from pathlib import Path

from .vectors import family_order

__all__ = ["format_table", "write_junit", "write_json", "exit_code", "family_counts", "REPORT_FORMAT"]

REPORT_FORMAT = "xol-conformance-report"


def family_counts(run) -> dict[str, Counter]:
    """``{family: Counter(status)}`` in report order."""
    counts: dict[str, Counter] = {}
    for r in run.results:
        counts.setdefault(r.family, Counter())[r.status] += 1
    return {f: counts[f] for f in family_order(counts)}


def _verdict(c: Counter) -> str:
    if c["fail"] or c["error"]:
        return "FAIL"
    if c["pass"] and c["skip"]:
        return "PARTIAL"
    if c["skip"]:
        return "SKIP"
    return "PASS"


def format_table(run, max_failures: int = 20) -> str:
    """A pass/fail table per family, the skip reasons and the first failures."""
    impl = run.implementation or {}
    head = f"implementation: {impl.get('name', '?')} ({impl.get('language', '?')}) {impl.get('version', '')}".rstrip()
    rows = [("family", "pass", "fail", "error", "skip", "total", "verdict")]
    totals: Counter = Counter()
    for family, c in family_counts(run).items():
        totals.update(c)
        rows.append((family, *(str(c[s]) for s in ("pass", "fail", "error", "skip")), str(sum(c.values())), _verdict(c)))
    rows.append(("all", *(str(totals[s]) for s in ("pass", "fail", "error", "skip")), str(sum(totals.values())), _verdict(totals)))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = [head]
    for k, row in enumerate(rows):
        lines.append("  ".join(cell.ljust(w) if i == 0 else cell.rjust(w) for i, (cell, w) in enumerate(zip(row, widths))))
        if k == 0 or k == len(rows) - 2:
            lines.append("  ".join("-" * w for w in widths))
    reasons = Counter((r.family, r.message) for r in run.results if r.status == "skip")
    for (family, reason), n in sorted(reasons.items()):
        lines.append(f"skipped {family} ({n}): {reason}")
    bad = [r for r in run.results if r.status in ("fail", "error")]
    for r in bad[:max_failures]:
        optional = "" if r.required else " (optional)"
        lines.append(f"{r.status.upper()}{optional} {r.file} {r.vector_id or '-'} {r.path or '$'}: {r.message}")
    if len(bad) > max_failures:
        lines.append(f"... and {len(bad) - max_failures} more")
    lines.append(f"{sum(totals.values())} vectors in {run.seconds:.2f} s")
    return "\n".join(lines)


def exit_code(run, strict: bool = False) -> int:
    """0 only if every required vector passed or was skipped, and at least one passed (CONF-4).

    With ``strict`` a skipped vector fails the run too.
    """
    for r in run.results:
        if r.required and r.status in ("fail", "error"):
            return 1
        if strict and r.status == "skip":
            return 1
    return 0 if any(r.status == "pass" for r in run.results) else 1


def write_json(run, path: str | Path) -> None:
    """The run as JSON (``schemas/report.json``): implementation, per-family counts, one entry per vector."""
    doc = {
        "format": REPORT_FORMAT,
        "version": 1,
        "implementation": run.implementation,
        "seconds": run.seconds,
        "exit_code": exit_code(run),
        "families": {f: {s: c[s] for s in ("pass", "fail", "error", "skip")} for f, c in family_counts(run).items()},
        "results": [
            {
                "family": r.family,
                "id": r.vector_id,
                "file": r.file,
                "status": r.status,
                "required": r.required,
                "message": r.message,
                "path": r.path,
                "seconds": r.seconds,
            }
            for r in run.results
        ],
    }
    Path(path).write_text(json.dumps(doc, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")


def write_junit(run, path: str | Path) -> None:
    """The run as JUnit XML: one testsuite per family, one testcase per vector."""
    root = ET.Element("testsuites", name="xol conformance", time=f"{run.seconds:.3f}")
    impl = (run.implementation or {}).get("name", "implementation")
    by_family: dict[str, list] = {}
    for r in run.results:
        by_family.setdefault(r.family, []).append(r)
    for family in family_order(by_family):
        results = by_family[family]
        c = Counter(r.status for r in results)
        suite = ET.SubElement(
            root, "testsuite", name=family, tests=str(len(results)), failures=str(c["fail"]),
            errors=str(c["error"]), skipped=str(c["skip"]), time=f"{sum(r.seconds for r in results):.3f}",
        )
        for r in results:
            case = ET.SubElement(suite, "testcase", classname=f"{impl}.{family}", name=r.vector_id or r.file, file=r.file, time=f"{r.seconds:.4f}")
            text = f"{r.path or '$'}: {r.message}"
            if r.status == "fail":
                ET.SubElement(case, "failure", message=r.message).text = text
            elif r.status == "error":
                ET.SubElement(case, "error", message=r.message).text = text
            elif r.status == "skip":
                ET.SubElement(case, "skipped", message=r.message)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
