"""The conformance runner against adapters that leave its process group or bend JSON (CONF-15a, PROTO-1a).

The adapters are the modes of :mod:`tests.reliab.leaving_adapter`.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from xol.conformance.protocol import InProcessTransport, SubprocessTransport, TransportFault
from xol.conformance.runner import Limits, run_suite

from ..reproduce.test_ownership import alive

ADAPTER = Path(__file__).with_name("leaving_adapter.py")
ROOT = Path(__file__).resolve().parents[2]
RUNNER = "import sys; from xol.conformance.runner import main; sys.exit(main(sys.argv[1:]))"
START = {"cmd": "start", "version": 2, "minor": 1}

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")


def gone(pids: list[int], within: float = 5.0) -> bool:
    deadline = time.monotonic() + within
    while any(map(alive, pids)) and time.monotonic() < deadline:
        time.sleep(0.05)
    return not any(map(alive, pids))


def adapter(*args: str) -> SubprocessTransport:
    return SubprocessTransport([sys.executable, str(ADAPTER), *args])


@pytest.mark.spec("CONF-15a", "CONF-15")
def test_a_grandchild_that_calls_setsid_is_ended_with_the_adapter(tmp_path):
    pidfile = tmp_path / "pids"
    t = adapter("setsid", str(pidfile))
    t.open()
    try:
        assert t.request(START, 30)["version"] == 2
        (pid,) = map(int, pidfile.read_text().split())
        assert alive(pid) and os.getsid(pid) == os.getpgid(pid) != t.proc.pid  # in a session of its own
    finally:
        t.close(grace=0.5)
    assert gone([pid]), "the grandchild that called setsid outlived the transport"


@pytest.mark.spec("CONF-15a", "CONF-15", "CONF-6")
def test_no_grandchild_outlives_the_runner_through_its_restarts(tmp_path):
    pidfile = tmp_path / "pids"
    impl = f"{sys.executable} {ADAPTER} setsid {pidfile}"
    argv = [sys.executable, "-c", RUNNER, "--impl", impl, "--family", "detours", "--timeout", "10", "--budget", "120"]
    done = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 1, done.stderr
    pids = [int(x) for x in pidfile.read_text().split()]
    assert len(pids) >= 2  # the adapter was restarted after its garbage, each time with a new grandchild
    assert gone(pids), [p for p in pids if alive(p)]


@pytest.mark.spec("CONF-15a")
def test_a_grandchild_that_clears_its_environment_escapes_as_the_spec_states(tmp_path):
    pidfile = tmp_path / "pids"
    t = adapter("setsid-env", str(pidfile))
    t.open()
    try:
        t.request(START, 30)
        (pid,) = map(int, pidfile.read_text().split())
    finally:
        t.close(grace=0.5)
    try:
        assert alive(pid)  # the stated limit: without the mark, and outside the group, nothing finds it
    finally:
        os.kill(pid, signal.SIGKILL)


@pytest.mark.spec("PROTO-1a", "CONF-6")
@pytest.mark.parametrize(
    "kind, words",
    [
        ("utf8", "a reply must be UTF-8; byte 33 is not"),  # {"seq":1,"skipped":{"reason":"caf\xe9
        ("nan", "the literal NaN is not JSON"),
        ("infinity", "the literal -Infinity is not JSON"),
        ("twice", "the member name 'seq' is given twice in one object"),
        ("surrogate", "a string escapes a lone surrogate"),
    ],
)
def test_a_reply_that_only_a_lax_reader_takes_is_a_fault_citing_proto_1a(kind, words):
    t = adapter(f"reply:{kind}")
    t.open()
    try:
        t.request(START, 30)
        with pytest.raises(TransportFault) as caught:
            t.request({"cmd": "run", "seq": 1, "vector": {}}, 30)
    finally:
        t.close(grace=0.5)
    assert caught.value.kind == "garbage" and caught.value.detail.startswith(f"[PROTO-1a] {words}"), caught.value


@pytest.mark.spec("PROTO-1a", "CONF-6", "CONF-7")
def test_the_runner_reports_the_vector_as_an_error_naming_proto_1a():
    run = run_suite(adapter("reply:twice"), families=["detours"], limits=Limits(timeout=30.0))
    first = run.results[0]
    assert first.status == "error" and "[PROTO-1a]" in first.message and "given twice" in first.message, first


class _LaxText:
    """An in-process adapter whose replies are text a lax reader would take (a NaN)."""

    def handle(self, message: dict):
        if message["cmd"] == "start":
            return {"version": 2, "implementation": {"name": "lax", "language": "python"}}
        if message["cmd"] == "stop":
            return None
        return f'{{"seq": {message["seq"]}, "result": {{"x": NaN}}}}'


@pytest.mark.spec("PROTO-1a", "CONF-1")
def test_in_process_replies_are_read_as_strictly():
    t = InProcessTransport(_LaxText)
    t.open()
    try:
        t.request(START, 10)
        with pytest.raises(TransportFault, match=r"\[PROTO-1a\] the literal NaN"):
            t.request({"cmd": "run", "seq": 1}, 10)
    finally:
        t.close(grace=0.5)
