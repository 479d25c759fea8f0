"""Reports of a conformance run: the table, JUnit XML, JSON and the exit code.

The exit status has one rule, :func:`verdict` (CONF-4); the table's
verdicts and its last line, the JSON report's ``exit_code`` and
:func:`exit_code` all come from it.  Spec: ``spec/conformance.md`` section
*Runner* (CONF-3, CONF-4, interpretation C-8).
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from collections import Counter
from dataclasses import asdict
from pathlib import Path

from .vectors import family_order

__all__ = [
    "format_table",
    "write_junit",
    "write_json",
    "exit_code",
    "verdict",
    "family_counts",
    "unsupported_counts",
    "REPORT_FORMAT",
]

#: The ``format`` field of the JSON report written by :func:`write_json`.
REPORT_FORMAT = "xol-conformance-report"


def family_counts(run) -> dict[str, Counter]:
    """``{family: Counter(status)}`` in report order."""
    counts: dict[str, Counter] = {}
    for r in run.results:
        counts.setdefault(r.family, Counter())[r.status] += 1
    return {f: counts[f] for f in family_order(counts)}


def unsupported_counts(run) -> dict[str, int]:
    """``{family: vectors skipped}`` for each optional family the implementation does not offer (CONF-17)."""
    counts: Counter = Counter(r.family for r in run.results if _unsupported(r))
    return {f: counts[f] for f in family_order(counts)}


def _unsupported(r) -> bool:
    return bool(getattr(r, "unsupported", False))


def _bad(r) -> bool:
    return r.status in ("fail", "error")


def _counts(r) -> bool:
    """Whether ``r`` fails the run without ``--strict`` (CONF-4, VEC-7).

    A required vector that failed or errored; or an optional variant's vector
    that the implementation *answered* wrongly (a result that differs, a
    result where an error was due, or an error naming another clause).  An
    optional vector refused with a plain error, or skipped, is a variant the
    implementation does not offer.
    """
    if r.required:
        return _bad(r)
    return r.status == "fail" and r.path != "$.error"


#: Whether a result fails the run without ``--strict`` (CONF-4, VEC-7): a public name for the mutant tests.
fails_run = _counts


def _family_verdict(results) -> str:
    """FAIL (a required failure), FAIL (optional), PARTIAL, SKIP or PASS: CONF-4 for one family.

    The vectors of an optional family the implementation does not offer are
    left out (CONF-17); a family of nothing else is ``SKIP (optional)``.
    """
    offered = [r for r in results if not _unsupported(r)]
    if results and not offered:
        return "SKIP (optional)"
    results = offered
    if any(_counts(r) for r in results):
        return "FAIL"
    if any(_bad(r) for r in results):
        return "FAIL (optional)"
    c = Counter(r.status for r in results)
    if c["pass"] and c["skip"]:
        return "PARTIAL"
    if c["skip"]:
        return "SKIP"
    return "PASS"


def verdict(run, strict: bool = False) -> tuple[int, str]:
    """The exit status of a run and, when it is not 0, its reason in one line (CONF-4).

    0 if every required vector passed or was skipped, no optional variant's
    vector was answered wrongly (VEC-7), and at least one vector that expects
    a result passed; with ``strict`` also no vector skipped and no optional
    vector failed or was refused.  1 otherwise.
    """
    required = [r for r in run.results if _counts(r)]
    if required:
        first = required[0]
        wrong = sum(not r.required for r in required)
        also = f" (of them {wrong} optional variant(s) answered wrongly, VEC-7)" if wrong else ""
        return (
            1,
            f"{len(required)} required vector(s) failed or errored{also}; "
            f"first: {first.vector_id or first.file}: {first.message}",
        )
    if strict:
        optional = [r for r in run.results if _bad(r)]
        if optional:
            return (
                1,
                f"--strict: {len(optional)} optional vector(s) failed; "
                f"first: {optional[0].vector_id}: {optional[0].message}",
            )
        skipped = [r for r in run.results if r.status == "skip" and not _unsupported(r)]  # CONF-17
        if skipped:
            return 1, f"--strict: {len(skipped)} vector(s) skipped; first: {skipped[0].vector_id}: {skipped[0].message}"
    if not any(r.status == "pass" and not getattr(r, "rejection", False) for r in run.results):
        return 1, "no vector that expects a result passed"
    return 0, "every required vector passed" + ("" if strict else " or was skipped")


def format_table(run, max_failures: int = 20, strict: bool = False) -> str:
    """A pass/fail table per family, the skip reasons, the first failures and the verdict line (CONF-3, CONF-4)."""
    impl = run.implementation or {}
    head = f"implementation: {impl.get('name', '?')} ({impl.get('language', '?')}) {impl.get('version', '')}".rstrip()
    limits = getattr(run, "limits", None)
    rows: list[tuple[str, ...]] = [("family", "pass", "fail", "error", "skip", "total", "verdict")]
    totals: Counter = Counter()
    by_family: dict[str, list] = {}
    for r in run.results:
        by_family.setdefault(r.family, []).append(r)
    for family, c in family_counts(run).items():
        totals.update(c)
        rows.append(
            (
                family,
                *(str(c[s]) for s in ("pass", "fail", "error", "skip")),
                str(sum(c.values())),
                _family_verdict(by_family[family]),
            )
        )
    rows.append(
        (
            "all",
            *(str(totals[s]) for s in ("pass", "fail", "error", "skip")),
            str(sum(totals.values())),
            _family_verdict(run.results),
        )
    )
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = [head]
    if limits is not None:
        lines.append(
            f"limits: --timeout {limits.timeout:g} s, --budget {limits.budget:g} s, "
            f"--max-line {limits.max_line} bytes, --echo {limits.echo} characters, protocol {limits.protocol}"
            + (" (legacy: any error passes a rejection)" if limits.protocol == 1 else "")
        )
    for k, row in enumerate(rows):
        lines.append(
            "  ".join(cell.ljust(w) if i == 0 else cell.rjust(w) for i, (cell, w) in enumerate(zip(row, widths)))
        )
        if k == 0 or k == len(rows) - 2:
            lines.append("  ".join("-" * w for w in widths))
    reasons = Counter((r.family, r.message) for r in run.results if r.status == "skip" and not _unsupported(r))
    for (family, reason), n in sorted(reasons.items()):
        lines.append(f"skipped {family} ({n}): {reason}")
    for family, n in unsupported_counts(run).items():  # never silently (CONF-17)
        lines.append(f"{n} optional vectors skipped: family {family} not supported")
    bad = [r for r in run.results if r.status in ("fail", "error")]
    for r in bad[:max_failures]:
        optional = "" if r.required else " (optional)"
        lines.append(f"{r.status.upper()}{optional} {r.file} {r.vector_id or '-'} {r.path or '$'}: {r.message}")
    if len(bad) > max_failures:
        lines.append(f"... and {len(bad) - max_failures} more")
    lines.append(f"{sum(totals.values())} vectors in {run.seconds:.2f} s")
    code, reason = verdict(run, strict)
    lines.append(f"exit {code}: {'PASS' if code == 0 else 'FAIL'}{' (--strict)' if strict else ''}: {reason}")
    return "\n".join(lines)


def exit_code(run, strict: bool = False) -> int:
    """The exit status of :func:`verdict` (CONF-4)."""
    return verdict(run, strict)[0]


def write_json(run, path: str | Path, strict: bool = False) -> None:
    """The run as JSON (``schemas/report.json``): implementation, per-family counts, one entry per vector."""
    doc = {
        "format": REPORT_FORMAT,
        "version": 1,
        "implementation": run.implementation,
        "seconds": run.seconds,
        "exit_code": exit_code(run, strict),
        "strict": strict,
        "limits": asdict(run.limits) if getattr(run, "limits", None) is not None else {},
        "families": {f: {s: c[s] for s in ("pass", "fail", "error", "skip")} for f, c in family_counts(run).items()},
        "unsupported": unsupported_counts(run),
        "results": [
            {
                "family": r.family,
                "id": r.vector_id,
                "file": r.file,
                "status": r.status,
                "required": r.required,
                "unsupported": _unsupported(r),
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
            root,
            "testsuite",
            name=family,
            tests=str(len(results)),
            failures=str(c["fail"]),
            errors=str(c["error"]),
            skipped=str(c["skip"]),
            time=f"{sum(r.seconds for r in results):.3f}",
        )
        for r in results:
            case = ET.SubElement(
                suite,
                "testcase",
                classname=f"{impl}.{family}",
                name=r.vector_id or r.file,
                file=r.file,
                time=f"{r.seconds:.4f}",
            )
            text = f"{r.path or '$'}: {r.message}"
            if r.status == "fail":
                ET.SubElement(case, "failure", message=r.message).text = text
            elif r.status == "error":
                ET.SubElement(case, "error", message=r.message).text = text
            elif r.status == "skip":
                ET.SubElement(case, "skipped", message=r.message)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
