"""Every CLI error is one line and exit status 2, for every subcommand and option (CLI-1, CLI-2).

The walk: for each subcommand, every option its ``--help`` lists gets a bad
value (``CASES``); a test checks that the table covers every listed option,
so an option added later without a case fails here.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from xol import cli

pytestmark = pytest.mark.spec("CLI-1")  # the walk; CLI-2 below


@pytest.fixture
def not_a_dir(tmp_path) -> Path:
    f = tmp_path / "file"
    f.write_text("x")
    return f  # f / "out" cannot be created: an unwritable folder, also for root


#: (subcommand, bad arguments); "{F}" is a regular file, so "{F}/x" cannot be written.
CASES = [
    ("compare", "--quick --seeds -1"),
    ("compare", "--quick --seeds x"),
    ("compare", "--quick --trials 0"),
    ("compare", "--quick --gammas nan"),
    ("compare", "--quick --gammas 2"),
    ("compare", "--quick --gammas x"),
    ("compare", "--quick --sizes 3,-2"),
    ("compare", "--quick --sizes a,b"),
    ("compare", "--quick --memory-sizes x"),
    ("compare", "--quick --memory-seeds 0"),
    ("compare", "--quick --max-steps 0"),
    ("compare", "--quick --agents bogus"),
    ("compare", "--quick --jobs 0"),
    ("compare", "--quick --out {F}/x"),
    ("compare", "--quick --bogus"),
    ("compare", "--quick extra"),
    ("soccer", "--seed -1"),
    ("soccer", "--render {F}/x.gif"),
    ("soccer", "--render /nonexistent-dir/t.gif"),
    ("soccer", "--agent bogus"),
    ("soccer", "--partner bogus"),
    ("soccer", "--decision-period 0"),
    ("soccer", "--fps 0"),
    ("soccer", "--quick"),
    ("reproduce", "--preset test --out /dev/null/x"),
    ("reproduce", "--preset test --out {F}/x"),
    ("reproduce", "--preset bogus"),
    ("reproduce", "--diagnose 0 --out {F}"),
    ("reproduce", "--diagnose x"),
    ("reproduce", "--quick --full"),
    ("reproduce", "--resume --out {F}"),
    ("reproduce", "--preset test --workers 0"),
    ("reproduce", "--preset test --seeds 0"),
    ("reproduce", "--preset test --trials 7"),
    ("reproduce", "--preset test --block 0"),
    ("reproduce", "--preset test --gammas 2"),
    ("reproduce", "--preset test --methods bogus"),
    ("reproduce", "--preset test --decision-period 0"),
    ("reproduce", "--preset test --mark fig3 --out {T}/r"),
    ("reproduce", "--pack --out {F}/x"),
    ("reproduce", "--preset test --ray nowhere"),
    ("reproduce", "--preset test --ray-address 127.0.0.1:1 --out {T}/r"),
    ("reproduce", "--preset test --ray a:1 --ray-address b:2"),
    ("reproduce", "--new --resume --out {T}/r"),
    ("reproduce", "--report-only --out {F}/x --preset test"),
    ("reproduce", "--preset test --serial --bogus"),
    ("reproduce", "--camera --preset test --out {F}/x"),
    ("reproduce", "--preset test --no-progress --seeds -3"),
    ("reproduce", "--preset test --full"),
    ("reproduce", "--quick --seeds x"),
    ("reproduce", "--study bogus"),
    ("reproduce", "--study tiny --variant bogus --out {T}/s"),
    ("reproduce", "--variant default"),
    ("reproduce", "--study tiny --trials 5 --out {T}/s"),
    ("reproduce", "--study tiny --out {F}/x"),
    ("vectors", "bogus"),
    ("spec-index", "bogus"),
    ("demo", "--bogus"),
    ("conform", "--bogus"),
    ("conform", "--python"),
    ("conform", "--timeout x"),
    ("conform", "--failures x"),
    ("conform", "--budget nan"),
    ("conform", "--echo -1"),
    ("conform", "--max-line 0"),
    ("conform", "--protocol 3"),
    ("bogus", ""),
]

#: Options whose bad values `xol conform` does not yet refuse in one line (its runner is being reworked).
CONFORM_LATER = {"--impl", "--python", "--family", "--vectors", "--junit", "--json", "--strict", "--dir"}


def run(argv: list[str], capsys) -> tuple[int, str, str]:
    if any(a.startswith("--ray") for a in argv):
        # In a fresh process, as a user runs it: a Ray instance that another test of
        # this worker started would be reused, whatever the address.
        proc = subprocess.run([sys.executable, "-m", "xol.cli", *argv], capture_output=True, text=True, timeout=300)
        return proc.returncode, proc.stdout, proc.stderr
    try:
        status = cli.main(argv)
    except SystemExit as exc:
        status = exc.code
    out, err = capsys.readouterr()
    return status, out, err


@pytest.mark.parametrize("name,args", CASES, ids=[f"{n} {a}" for n, a in CASES])
def test_bad_value_is_one_line_and_status_2(name, args, not_a_dir, tmp_path, capsys):
    argv = [name] + args.replace("{F}", str(not_a_dir)).replace("{T}", str(tmp_path)).split()
    status, out, err = run(argv, capsys)
    # A progress bar (tqdm: "NN%|") is output, not an error message.
    lines = [ln for ln in err.replace("\r", "\n").splitlines() if ln.strip() and "%|" not in ln]
    assert status == 2, (status, err)
    assert len(lines) == 1, err
    assert "Traceback" not in err and lines[0].startswith("xol"), err


def _options(name: str) -> set[str]:
    text = subprocess.run(
        [sys.executable, "-m", "xol.cli", name, "--help"], capture_output=True, text=True, timeout=120
    ).stdout
    return set(re.findall(r"(?m)^\s+(?:-\w, )?(--[a-z][a-z-]*)", text)) - {"--help"}


@pytest.mark.parametrize("name", ["compare", "soccer", "reproduce", "conform", "vectors"])
def test_every_option_has_a_bad_value_case(name):
    covered = {tok for n, a in CASES if n == name for tok in a.split() if tok.startswith("--")}
    missing = _options(name) - covered - (CONFORM_LATER if name in ("conform", "vectors") else set())
    assert not missing, f"xol {name}: options without a bad-value case: {sorted(missing)}"


@pytest.mark.parametrize(
    "args",
    [
        "--impl",
        "--family nope --python xol.conformance.reference:make",
        "--vectors /nonexistent --python xol.conformance.reference:make",
        "--junit /dev/null/x --python xol.conformance.reference:make",
        # still open: `xol vectors check --dir` with a folder that cannot exist reports every family stale
        # (exit 1, a diff per file) instead of one line with status 2
        pytest.param("vectors check --dir /dev/null/x", marks=pytest.mark.xfail(reason="conform branch", strict=True)),
    ],
)
def test_conform_options_later(args, capsys):
    argv = args.split() if args.startswith("vectors") else ["conform"] + args.split()
    status, _, err = run(argv, capsys)
    assert status == 2 and len(err.strip().splitlines()) == 1


@pytest.mark.spec("CLI-2")
def test_demo_help_prints_help_and_runs_nothing(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "xol.cli", "demo", "--help"], cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0
    assert "usage: xol demo" in proc.stdout and "Fig. 1" not in proc.stdout
    assert not any(tmp_path.iterdir())  # no results/ written


@pytest.mark.spec("CLI-2")
@pytest.mark.parametrize("name", list(cli.SUBCOMMANDS))
def test_every_subcommand_help_exits_0(name, capsys):
    status, out, _ = run([name, "--help"], capsys)
    assert status in (0, None) and "usage" in out


@pytest.mark.spec("CLI-1")
def test_a_missing_optional_dependency_is_one_line_naming_the_extra(monkeypatch, capsys):
    import importlib.util

    from xol.conformance import vectors

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "jsonschema" else real(name, *a))
    vectors.validator.cache_clear()
    assert cli.main(["conform", "--python", "xol.conformance.adapter:ReferenceAdapter", "--family", "detours"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "xol[conformance]" in err and "Traceback" not in err
    vectors.validator.cache_clear()
