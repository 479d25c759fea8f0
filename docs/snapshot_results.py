"""Copy a reproduction's report, figures and tables into the docs: ``python -m docs.snapshot_results``.

``xol reproduce`` writes to ``results/reproduce/<preset>/``, which git
ignores; the docs show a committed snapshot of one run instead, so that a
fresh clone builds the same site.  Usage::

    python -m docs.snapshot_results results/reproduce/quick quick

copies ``report.md``, ``summary.csv``, ``blocks.csv`` and ``figures/*.png``
to ``docs/results/quick/`` and records where they came from in
``docs/results/quick/snapshot.json`` (the source folder, the job
configuration digest and the time of the run, read from ``run.json``).
The page ``docs/results/quick.md`` shows them.
"""

from __future__ import annotations

import json
import re
import shutil
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
FILES = ("report.md", "summary.csv", "blocks.csv")


def snapshot(source: Path, name: str) -> Path:
    """Copy the outputs of the run in ``source`` to ``docs/results/<name>/``."""
    if not (source / "report.md").exists():
        raise SystemExit(f"no report.md in {source}: run `xol reproduce` first (or --report-only)")
    target = DOCS / "results" / name
    if target.exists():
        shutil.rmtree(target)
    (target / "figures").mkdir(parents=True)
    for f in FILES:
        if (source / f).exists():
            shutil.copy2(source / f, target / f)
    for png in sorted((source / "figures").glob("*.png")):
        shutil.copy2(png, target / "figures" / png.name)
    report = (source / "report.md").read_text(encoding="utf-8")
    digest = re.search(r"digest: `([0-9a-f]+)`", report)
    run = json.loads((source / "run.json").read_text(encoding="utf-8")) if (source / "run.json").exists() else {}
    info = {
        "source": str(source),
        "preset": name,
        "digest": digest.group(1) if digest else None,
        "run": run,
    }
    (target / "snapshot.json").write_text(json.dumps(info, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    return target


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2:
        print(__doc__.split("Usage::")[0].strip(), file=sys.stderr)
        print("usage: python -m docs.snapshot_results RESULTS_DIR NAME", file=sys.stderr)
        return 2
    print(f"wrote {snapshot(Path(argv[0]), argv[1])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
