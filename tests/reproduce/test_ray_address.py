"""How a user points the Ray executor at a cluster: --ray, --ray-address, RAY_ADDRESS (REP-13c).

``ray.init`` is replaced by a recorder, so no cluster is started; the local
Ray run itself is ``test_executors.py::test_ray_matches_pool_and_serial``.
"""

from __future__ import annotations

import socket
import time

import pytest

from xol.sim.reproduce import cli as rcli
from xol.sim.reproduce import executors
from xol.sim.reproduce.executors import resolve_ray_address

pytestmark = pytest.mark.spec("REP-13c")

ray = pytest.importorskip("ray")


@pytest.fixture
def listener():
    """A TCP port that accepts connections, standing in for a cluster's head."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen()
    yield f"127.0.0.1:{srv.getsockname()[1]}"
    srv.close()


@pytest.fixture
def recorded(monkeypatch):
    """Replace ray.init with a recorder that then fails, so nothing runs after it."""
    calls = []

    def fake_init(*args, **kwargs):
        calls.append(kwargs)
        raise ConnectionError("recorded, not connecting\nsecond line of Ray's message")

    monkeypatch.setattr(ray, "is_initialized", lambda: False)
    monkeypatch.setattr(ray, "init", fake_init)
    return calls


def test_resolution_order(monkeypatch):
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    assert resolve_ray_address(None) == resolve_ray_address("") == "local"
    monkeypatch.setenv("RAY_ADDRESS", "head:6379")
    assert resolve_ray_address(None) == "head:6379"
    assert resolve_ray_address("ray://other:10001") == "ray://other:10001"  # an explicit address wins


@pytest.mark.parametrize("how", ["--ray", "--ray-address", "env"])
def test_the_address_reaches_ray_init(how, listener, recorded, monkeypatch, tmp_path, capsys):
    argv = ["--preset", "test", "--out", str(tmp_path / "r"), "--no-progress"]
    if how == "env":
        monkeypatch.setenv("RAY_ADDRESS", listener)
        argv.append("--ray")  # a bare --ray takes $RAY_ADDRESS
    else:
        monkeypatch.delenv("RAY_ADDRESS", raising=False)
        argv += [how, listener]
    assert rcli.main(argv) == 2
    assert [c["address"] for c in recorded] == [listener]
    err = capsys.readouterr().err.strip()
    assert err == f"xol reproduce: [REP-13] cannot connect to Ray at {listener}: recorded, not connecting"


def test_local_is_not_an_address(recorded, monkeypatch):
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    with pytest.raises(ConnectionError):
        executors.run_ray([], None, workers=3)
    assert recorded == [{"num_cpus": 3, "include_dashboard": False, "log_to_driver": False, "configure_logging": False}]


def test_an_unreachable_address_gives_up_within_the_bound(recorded, monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(executors, "RAY_CONNECT_TIMEOUT_S", 2.0)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # bound, never listening: refused
    t = time.monotonic()
    assert rcli.main(["--preset", "test", "--out", str(tmp_path / "r"), "--ray", f"127.0.0.1:{port}"]) == 2
    assert time.monotonic() - t < 10
    assert recorded == []  # Ray was never asked, so it cannot retry for ever
    assert "no Ray cluster answers" in capsys.readouterr().err


def test_auto_without_a_cluster_is_one_line(tmp_path):
    import subprocess
    import sys

    if _gcs_running():
        pytest.skip("a Ray instance runs on this machine (another test's?), so `auto` finds one")
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "xol.cli",
            "reproduce",
            "--preset",
            "test",
            "--out",
            str(tmp_path / "r"),
            "--ray",
            "auto",
            "--no-progress",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    assert "cannot connect to Ray at auto" in lines[0]


def _gcs_running() -> bool:
    """Whether a Ray GCS server runs on this machine: Ray's `auto` finds such a process and connects."""
    from pathlib import Path

    for proc in Path("/proc").glob("[0-9]*"):
        try:
            if b"gcs_server" in (proc / "cmdline").read_bytes():
                return True
        except OSError:
            continue
    return False
