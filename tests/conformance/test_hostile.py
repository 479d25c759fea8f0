"""Hostile adapters: every run ends, in bounded time and memory, non-zero, with a one-line reason.

Each test runs ``xol conform`` as a child process against one of the modes
of :mod:`tests.conformance.hostile`, with small limits so that it is fast,
and measures the runner's wall time, peak memory (``wait4``) and output
(CONF-4, CONF-5, CONF-6, CONF-13, CONF-14, CONF-15).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from xol.conformance import report
from xol.conformance.protocol import SubprocessTransport, TransportFault
from xol.conformance.runner import Limits, run_suite

from .helpers import ROOT, SUITE, in_process

HOSTILE = Path(__file__).with_name("hostile.py")
RUNNER = "import sys; from xol.conformance.runner import main; sys.exit(main(sys.argv[1:]))"
#: Starts the runner from a fresh, small interpreter and writes the runner's peak memory (KiB) to the
#: file named by its first argument.  A process's peak counts its memory before its exec too, so the
#: runner started straight from a pytest worker would report the worker's size (hundreds of MB after
#: heavy tests), not its own.
LAUNCH = (
    "import resource, subprocess, sys; code = subprocess.call(sys.argv[2:]); "
    "open(sys.argv[1], 'w').write(str(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)); "
    "sys.exit(code)"
)
#: A run that is not bounded would take hours or gigabytes; these are generous bounds.  SECONDS
#: is only a safety net for the wall clock of a loaded machine (the runner's own start
#: included); the precise bound is the run's time in its report, which --budget caps.
SECONDS, MEGABYTES, OUTPUT_BYTES = 600, 300, 64 * 1024
BUDGET = 60


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state not in ("Z", "X")


def conform(tmp_path, mode: str, *options: str, pidfile: Path | None = None, family: str | None = "detours"):
    """Run ``xol conform`` on the hostile ``mode``; return (status, seconds, peak MB, stdout, stderr)."""
    impl = f"{sys.executable} {HOSTILE} {mode}" + (f" {pidfile}" if pidfile else "")
    peak = tmp_path / "peak-kib"
    argv = [sys.executable, "-c", LAUNCH, str(peak), sys.executable, "-c", RUNNER]
    argv += ["--impl", impl, "--timeout", "5", "--budget", str(BUDGET), *options]
    if family:
        argv += ["--family", family]
    stdout, stderr = tmp_path / "out.txt", tmp_path / "err.txt"
    t0 = time.monotonic()
    with stdout.open("wb") as o, stderr.open("wb") as e:
        proc = subprocess.Popen(argv, stdout=o, stderr=e, cwd=ROOT)
        while True:
            pid, status, _ = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.monotonic() - t0 > 3 * SECONDS:
                proc.kill()
                pytest.fail(f"xol conform on {mode!r} did not end within {3 * SECONDS} s")
            time.sleep(0.05)
    proc.returncode = os.waitstatus_to_exitcode(status)
    megabytes = int(peak.read_text()) / 1024
    return proc.returncode, time.monotonic() - t0, megabytes, stdout.read_bytes(), stderr.read_bytes()


def _last_line(out: bytes) -> str:
    return out.decode("utf-8").rstrip("\n").splitlines()[-1]


@pytest.mark.spec("CONF-4", "CONF-5", "CONF-6", "CONF-13")
@pytest.mark.parametrize(
    "mode, reason",
    [
        ("hang", "the implementation hung (timeout)"),
        ("garbage", "the implementation wrote garbage"),
        ("huge-line", "more than 1048576 bytes written at once"),
        ("huge-skip", "no vector that expects a result passed"),
        ("exit-now", "crashed during the handshake: exited with code 3"),
        ("exit-0", "crashed during the handshake: exited with code 0"),
        ("by-id", "required vector(s) failed"),
        ("deep", "nested too deeply"),
    ],
)
def test_a_hostile_adapter_ends_bounded_non_zero_with_a_one_line_reason(tmp_path, mode, reason):
    fast = ["--timeout", "2"] if mode == "hang" else []  # the last --timeout counts
    code, seconds, megabytes, out, err = conform(tmp_path, mode, "--json", str(tmp_path / "r.json"), *fast)
    last = _last_line(out)
    assert code == 1, (code, last, err[-500:])
    assert last.startswith("exit 1: FAIL: "), last
    # The reason is the first fault's; on a loaded machine a slow start can come first, so look at every message too.
    messages = [r["message"] for r in json.loads((tmp_path / "r.json").read_text())["results"]]
    assert reason in last or any(reason in m for m in messages), (last, messages[:3])
    assert seconds < SECONDS and megabytes < MEGABYTES, (seconds, megabytes)
    assert len(out) < OUTPUT_BYTES and len(last) < 1000
    assert (tmp_path / "r.json").stat().st_size < 200 * 1024
    doc = json.loads((tmp_path / "r.json").read_text())
    assert doc["exit_code"] == 1 and doc["limits"]["budget"] == BUDGET
    assert doc["seconds"] <= BUDGET + 5, "the run outlasted its budget (a timeout and the stop grace at most)"


@pytest.mark.spec("CONF-5", "CONF-6")
def test_an_adapter_that_never_reads_its_stdin_is_caught_on_the_write(tmp_path):
    """It answers blindly, in order, so the runner goes on until its requests fill the pipe.

    Whichever comes first ends it: the write that cannot finish, or more
    output than one reply line, not asked for.
    """
    code, seconds, megabytes, out, _ = conform(tmp_path, "no-read", family=None)
    last = _last_line(out)
    assert code == 1 and seconds < SECONDS and megabytes < MEGABYTES and len(out) < OUTPUT_BYTES
    assert b"the implementation does not read its stdin" in out or b"lines not asked for" in out, last


@pytest.mark.spec("CONF-13")
def test_huge_skip_reasons_are_cut_to_the_echo_limit_and_say_so(tmp_path):
    code, _, _, out, _ = conform(tmp_path, "huge-skip", "--echo", "40", "--json", str(tmp_path / "r.json"))
    doc = json.loads((tmp_path / "r.json").read_text())
    messages = {r["message"] for r in doc["results"]}
    assert "r" * 40 + f"... [{1_000_000 - 40} more characters]" in messages
    assert all(len(m) < 80 for m in messages)
    assert code == 1 and b"--echo 40 characters" in out


@pytest.mark.spec("CONF-5")
def test_a_spent_budget_ends_the_run_and_says_so(tmp_path):
    code, seconds, _, out, _ = conform(tmp_path, "slow", "--budget", "3", family="detours,prj")
    last = _last_line(out)
    assert code == 1 and "--budget" in last and seconds < SECONDS, (seconds, last)
    assert b"not run: the run's budget of 3 s (--budget) is spent" in out or "budget" in last


@pytest.mark.spec("CONF-15", "CONF-6")
def test_the_adapters_process_group_is_ended_after_the_run(tmp_path):
    pidfile = tmp_path / "pids"
    code, _, _, _, _ = conform(tmp_path, "garbage", pidfile=pidfile)
    pids = [int(x) for x in pidfile.read_text().split()]
    assert code == 1 and len(pids) == 2
    deadline = time.monotonic() + 5
    while any(map(_alive, pids)) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not any(map(_alive, pids)), "the adapter or the child it started outlived the runner"


@pytest.mark.spec("CONF-15")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_to_the_runner_ends_the_adapters_group(tmp_path, sig):
    pidfile = tmp_path / "pids"
    impl = f"{sys.executable} {HOSTILE} hang {pidfile}"
    proc = subprocess.Popen(
        [sys.executable, "-c", RUNNER, "--impl", impl, "--family", "detours", "--timeout", "60"],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        # SIGINT back to its default: a test run started in the background inherits it ignored.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 30
    while not (pidfile.exists() and len(pidfile.read_text().split()) == 2) and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.3)  # the runner is now waiting for a reply that never comes
    proc.send_signal(sig)
    assert proc.wait(timeout=30) != 0  # the stop grace and a busy machine: ending matters here, not speed
    pids = [int(x) for x in pidfile.read_text().split()]
    deadline = time.monotonic() + 5
    while any(map(_alive, pids)) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not any(map(_alive, pids))


@pytest.mark.spec("CONF-5", "CONF-6")
def test_a_write_to_an_implementation_that_never_reads_times_out():
    script = "import json, time\nprint(json.dumps({'version': 2}), flush=True)\ntime.sleep(60)\n"
    t = SubprocessTransport([sys.executable, "-c", script])
    t.open()
    t0 = time.monotonic()
    with pytest.raises(TransportFault) as caught:
        t.request({"cmd": "run", "seq": 1, "vector": {"input": {"x": "y" * (4 << 20)}}}, 0.5)
    assert caught.value.kind == "timeout" and "does not read its stdin" in caught.value.detail
    assert time.monotonic() - t0 < 5
    t.close(grace=0.2)
    assert t.proc is None


@pytest.mark.spec("CONF-14", "CONF-4")
@pytest.mark.parametrize(
    "option, value",
    [
        ("--timeout", "nan"),
        ("--timeout", "-1"),
        ("--timeout", "0"),
        ("--timeout", "inf"),
        ("--budget", "nan"),
        ("--budget", "-5"),
        ("--max-line", "10"),
        ("--max-line", "1.5"),
        ("--echo", "ten"),
        ("--failures", "-1"),
        ("--protocol", "3"),
    ],
)
def test_a_bad_numeric_option_is_one_line_and_exit_2(option, value, capsys):
    from xol.conformance.runner import main

    assert main(["--python", "xol.conformance.adapter:factory", option, value]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("xol conform: ") and option.lstrip("-").split("-")[0] in lines[0]


@pytest.mark.spec("CONF-14")
def test_run_suite_refuses_limits_out_of_range():
    for bad in (Limits(timeout=float("nan")), Limits(budget=-1.0), Limits(max_line=100), Limits(echo=True)):
        with pytest.raises(ValueError):
            run_suite(in_process(lambda: None), suite=SUITE, limits=bad)


class KnowsOnlyRejections:
    """Rejects every rejection vector with exactly its clause (it has read the vectors) and skips the rest."""

    def __init__(self):
        self.clauses = {v["id"]: v["expected"]["error"]["clause"] for _, v in SUITE.vectors if "error" in v["expected"]}

    def handle(self, m):
        if m["cmd"] == "start":
            return {"version": 2, "implementation": {"name": "cheat", "language": "none"}}
        vid = (m.get("vector") or {}).get("id")
        if vid in self.clauses:
            return {"seq": m["seq"], "error": {"message": "bad input", "clause": self.clauses[vid]}}
        return {"seq": m.get("seq", 0), "skipped": {"reason": "only rejections"}}


@pytest.mark.spec("CONF-4", "VEC-6")
def test_passing_rejections_alone_does_not_pass_the_run():
    run = run_suite(in_process(KnowsOnlyRejections), suite=SUITE)
    assert any(r.status == "pass" for r in run.results)
    assert report.verdict(run) == (1, "no vector that expects a result passed")
