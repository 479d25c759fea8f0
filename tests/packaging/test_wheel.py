"""The wheel is a library: no packaging warnings, no committed results, what the installed package runs (issue 31).

One build of the wheel, shared by the tests of this module, from a copy of the
checkout as a fresh clone would hold it (the files git tracks or would track,
so no ``xol.egg-info/`` of an older install and no ``build/``): ``pip wheel
--no-deps`` with the build backend's output (``-v``), about 15 s.  The last
test, marked ``wheel`` and left out of ``make test`` (``make wheel-test`` runs
it, in a few minutes), installs that wheel into a fresh venv, with its
dependencies from the package registry, and runs ``xol demo --no-reproduce``
and ``xol conform`` from it.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path, PurePosixPath

import pytest

ROOT = Path(__file__).resolve().parents[2]

# One group: under `-n 2 --dist loadgroup` the wheel is built once, on one worker.
pytestmark = pytest.mark.xdist_group("packaging")

#: A library's size: the code, the conformance vectors and schemas, the example adapters.
MAX_WHEEL_BYTES = 2_000_000

#: Lines of a build log that say the packaging is wrong (setuptools' warnings about it).
PACKAGING_WARNINGS = (
    "Package would be ignored",
    "SetuptoolsDeprecationWarning",
    "SetuptoolsWarning",
    "warning: no previously-included",
    "warning: no files found matching",
    "warning: manifest_maker",
)

#: The results committed beside the code: the docs read them from the repository, the wheel holds none.
RESULTS = ("xol/sim/reproduce/example/", "xol/sim/vision/experiment_results.jsonl", "xol/sim/vision/accuracy.md")


def packaging_warnings(log: str) -> list[str]:
    """The lines of ``log`` that hold one of :data:`PACKAGING_WARNINGS`."""
    return [line.strip() for line in log.splitlines() if any(w in line for w in PACKAGING_WARNINGS)]


#: Left out of the copy when ``root`` is no git checkout: what installs, builds and test runs write.
NOT_SOURCE = {".git", ".venv", "build", "dist", "results", "_build", "__pycache__", ".pytest_cache", ".hypothesis"}


def source_files(root: Path = ROOT) -> list[str]:
    """The files a fresh clone of ``root`` would hold once committed: tracked or untracked, not ignored.

    Outside a git checkout (an unpacked archive), every file but those under :data:`NOT_SOURCE` and
    ``*.egg-info`` folders."""
    proc = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=root,
        capture_output=True,
        text=True,
    )
    if proc.returncode == 0 and (root / ".git").exists():
        return [name for name in proc.stdout.split("\0") if name and (root / name).is_file()]
    return [
        path.relative_to(root).as_posix()
        for path in root.rglob("*")
        if path.is_file()
        and not any(part in NOT_SOURCE or part.endswith(".egg-info") for part in path.relative_to(root).parts)
    ]


def copy_checkout(target: Path, root: Path = ROOT) -> Path:
    """Copy the files of :func:`source_files` to ``target``; return it."""
    for name in source_files(root):
        dest = target / name
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(root / name, dest)
    return target


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> tuple[Path, str]:
    """``(wheel, build log)``: the wheel built from a clean copy of the checkout."""
    base = tmp_path_factory.mktemp("wheel")
    src = copy_checkout(base / "src")
    proc = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-v", "--no-deps", "-w", str(base / "dist"), str(src)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    log = proc.stdout + proc.stderr
    assert proc.returncode == 0, log[-4000:]
    (wheel,) = (base / "dist").glob("xol-*.whl")
    return wheel, log


def names(wheel: Path) -> list[str]:
    with zipfile.ZipFile(wheel) as z:
        return z.namelist()


def test_the_build_log_has_no_packaging_warning(built):
    _, log = built
    assert "running build_py" in log  # the backend's own output is in the log, so its warnings would be
    assert packaging_warnings(log) == []


def test_packaging_warnings_are_found_in_a_log():
    log = "  running build_py\n  !!\n  ***** Package would be ignored *****\n  copying xol/a.py\n"
    assert packaging_warnings(log) == ["***** Package would be ignored *****"]


def test_the_wheel_has_the_size_of_a_library(built):
    wheel, _ = built
    size = wheel.stat().st_size
    assert size < MAX_WHEEL_BYTES, f"{wheel.name}: {size:,} bytes"
    assert len(names(wheel)) < 400, f"{wheel.name}: {len(names(wheel))} files"


def test_the_wheel_holds_no_committed_results(built):
    wheel, _ = built
    results = [
        n
        for n in names(wheel)
        if n.startswith(RESULTS) or "/example/" in n or n.endswith((".gif", ".png", ".csv", ".jsonl"))
    ]
    assert results == []


def test_the_wheel_holds_what_the_installed_package_reads(built):
    """Every vector, schema and example adapter of conformance/, and the clause index."""
    wheel, _ = built
    inside = set(names(wheel))
    needed = {"xol/clauses.json", "xol/py.typed", "xol/conformance/scope.json"}
    for folder in ("vectors", "schemas", "examples"):
        for path in (ROOT / "conformance" / folder).rglob("*"):
            if path.is_file() and path.suffix in (".json", ".js", ".py") and "__pycache__" not in path.parts:
                needed.add(str(PurePosixPath("xol/conformance") / path.relative_to(ROOT / "conformance").as_posix()))
    assert any(n.startswith("xol/conformance/vectors/") for n in needed)
    assert sorted(needed - inside) == []


def test_the_install_log_of_make_has_no_packaging_warning():
    """``make venv`` (the first step of ``make test`` and ``make demo``) writes the install's log (pip -v)."""
    log = ROOT / ".venv" / "install.log"
    if not log.exists():
        pytest.skip(f"{log} is written by the Makefile when it installs .venv; this one was installed otherwise")
    assert packaging_warnings(log.read_text(encoding="utf-8", errors="replace")) == []


def _run(argv: list[str], cwd: Path, timeout: int) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


@pytest.mark.wheel
def test_the_wheel_in_a_fresh_venv_runs_the_demo_and_conform(built, tmp_path):
    """A fresh venv (no site packages) with the wheel and the ``conformance`` extra: the demo without the
    reproduction, and the suite against the reference adapter, both from the installed package."""
    wheel, _ = built
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=300)
    python = venv / "bin" / "python"
    install = _run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",
            str(python),
            "install",
            "--quiet",
            f"xol[conformance] @ {wheel.as_uri()}",
        ],
        tmp_path,
        900,
    )
    assert install.returncode == 0, install.stdout + install.stderr
    where = _run([str(python), "-c", "import xol; print(xol.__file__)"], tmp_path, 60)
    assert Path(where.stdout.strip()).is_relative_to(venv), where.stdout + where.stderr

    demo = _run([str(venv / "bin" / "xol"), "demo", "--no-reproduce"], tmp_path, 900)
    assert demo.returncode == 0, demo.stdout[-4000:] + demo.stderr[-4000:]
    assert "Fig. 1" in demo.stdout and "reference adapter" in demo.stdout
    assert "quick reproduction" not in demo.stdout
    assert not (tmp_path / "results").exists()

    adapter = f"{python} -m xol.conformance.adapter"
    conform = _run([str(venv / "bin" / "xol"), "conform", "--impl", adapter], tmp_path, 900)
    assert conform.returncode == 0, conform.stdout[-4000:] + conform.stderr[-4000:]
    total = [line.split() for line in conform.stdout.splitlines() if line.startswith("all ")]
    assert total and total[0][-1] == "PASS" and int(total[0][1]) > 0 and int(total[0][2]) == 0, conform.stdout[-2000:]
