"""The JavaScript implementation (conformance/examples/) passes every conformance family.

It is a second implementation of the core and of the seven learners,
written from the spec, behind the protocol; these tests run it as an
outside implementer would, with the ``xol conform`` command line, and
check that each rejection names the clause its vector cites (PROTO-11).
They need ``node``; without it they are skipped, saying so.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ADAPTER = ROOT / "conformance" / "examples" / "xol_adapter.js"
VECTORS = ROOT / "conformance" / "vectors"
NODE = shutil.which("node")
#: The `xol` command line, run by this interpreter (as the installed script would).
XOL = [sys.executable, "-c", "import sys; from xol.cli import main; sys.exit(main())"]

pytestmark = pytest.mark.skipif(NODE is None, reason="node is not installed: the JavaScript implementation cannot run")


def _vectors():
    for path in sorted(VECTORS.glob("*/*.json")):
        yield from json.loads(path.read_text(encoding="utf-8"))["vectors"]


@pytest.mark.spec("CONF-1", "CONF-4", "CONF-10", "PROTO-8", "PROTO-9")
def test_xol_conform_strict_passes_every_family(tmp_path):
    report = tmp_path / "report.json"
    cmd = [*XOL, "conform", "--impl", f'"{NODE}" "{ADAPTER}"', "--strict", "--json", str(report)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    run = json.loads(report.read_text(encoding="utf-8"))
    assert run["implementation"]["language"] == "javascript"
    families = {v["family"] for v in _vectors()}
    assert set(run["families"]) == families, "every family of the suite was run"
    for family, counts in run["families"].items():
        assert counts["pass"] > 0 and counts["fail"] == counts["error"] == counts["skip"] == 0, (family, counts)
    bad = [f"{r['id']} {r['status']}: {r['message']}" for r in run["results"] if r["status"] != "pass"]
    assert not bad


@pytest.mark.spec("PROTO-11", "VEC-6", "ERR-1")
def test_every_rejection_names_the_clause_its_vector_cites():
    rejections = [v for v in _vectors() if "error" in v["expected"]]
    assert rejections
    requests = [{"cmd": "start", "version": 2, "minor": 1}]
    for seq, v in enumerate(rejections, 1):
        x = v["input"]
        if v["operation"] == "run":  # a refused configuration: its create (VEC-20)
            requests.append(
                {"cmd": "create", "seq": seq, "agent": v["id"], "learner": x["learner"], "config": x["config"]}
                | {"actions": x["actions"]}
            )
            continue
        vector = {k: v[k] for k in ("id", "family", "operation", "input")}
        requests.append({"cmd": "run", "seq": seq, "vector": vector})
    requests.append({"cmd": "stop"})
    text = "".join(json.dumps(r) + "\n" for r in requests)
    done = subprocess.run([NODE, str(ADAPTER)], input=text, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    replies = [json.loads(line) for line in done.stdout.splitlines()]
    assert len(replies) == len(rejections) + 1, "one reply per request, none for stop (PROTO-4, PROTO-10)"
    wrong = []
    for v, reply in zip(rejections, replies[1:]):
        want = v["expected"]["error"]["clause"]
        got = reply.get("error", {}).get("clause")
        if got != want:
            wrong.append(f"{v['id']}: wanted an error citing {want}, got {reply}")
    assert not wrong


@pytest.mark.spec("VEC-8", "PROTO-5")
def test_the_string_1_and_the_integer_1_are_different_states_and_bad_atoms_are_refused():
    # States "1", 1, "x": all distinct, so no detour; were "1" and 1 one
    # state, [0, 1) would be a detour and the path [1, 2].
    episode = [["1", "a"], [1, "a"], ["x", "a"]]
    requests = [
        {"cmd": "start", "version": 2},
        {
            "cmd": "run",
            "seq": 1,
            "vector": {"id": "t/1", "family": "detours", "operation": "detours", "input": {"episode": episode}},
        },
        {
            "cmd": "run",
            "seq": 2,
            "vector": {"id": "t/2", "family": "detours", "operation": "detours", "input": {"episode": [[True, "a"]]}},
        },
        {
            "cmd": "run",
            "seq": 3,
            "vector": {"id": "t/3", "family": "detours", "operation": "detours", "input": {"episode": [[1.5, "a"]]}},
        },
        {"cmd": "stop"},
    ]
    text = "".join(json.dumps(r) + "\n" for r in requests)
    done = subprocess.run([NODE, str(ADAPTER)], input=text, capture_output=True, text=True, timeout=60)
    one, boolean, fraction = (json.loads(line) for line in done.stdout.splitlines()[1:])
    assert one == {"seq": 1, "result": {"path": [0, 1, 2], "detours": []}}
    assert boolean["error"]["clause"] == "VEC-8" and fraction["error"]["clause"] == "VEC-8"


@pytest.mark.spec("PARP-7")
def test_the_wilson_interval_has_its_closed_forms_at_the_ends():
    # At p = 0 the interval is [0, z^2/(n + z^2)], at p = 1 [n/(n + z^2), 1]
    # (put p = 0 or 1 in the Wilson formula), and [0, 1] with nothing known.
    script = (
        "const w = require(process.argv[1]);"
        "const z = w.zScore(0.95);"
        "console.log(JSON.stringify({z, zero: w.wilsonInterval(0, 10, 0.95), one: w.wilsonInterval(10, 10, 0.95),"
        " none: w.wilsonInterval(0, 0, 0.95)}));"
    )
    done = subprocess.run(
        [NODE, "-e", script, str(ADAPTER.parent / "js" / "wilson.js")], capture_output=True, text=True, timeout=60
    )
    got = json.loads(done.stdout)
    z2 = got["z"] ** 2
    assert got["z"] == pytest.approx(1.959963984540054, abs=1e-15)
    assert got["zero"][0] == 0 and got["zero"][1] == pytest.approx(z2 / (10 + z2), rel=1e-15)
    assert got["one"][1] == 1 and got["one"][0] == pytest.approx(10 / (10 + z2), rel=1e-15)
    assert got["none"] == [0, 1]


@pytest.mark.spec("PROTO-12", "PROTO-13", "CONF-16")
def test_the_handshake_declares_the_optional_family_under_version_2_only():
    requests = [{"cmd": "start", "version": 2, "minor": 1}, {"cmd": "start", "version": 1}, {"cmd": "stop"}]
    text = "".join(json.dumps(r) + "\n" for r in requests)
    done = subprocess.run([NODE, str(ADAPTER)], input=text, capture_output=True, text=True, timeout=60)
    two, one = (json.loads(line) for line in done.stdout.splitlines())
    assert two["version"] == 2 and two["minor"] == 1 and two["implementation"]["optional_families"] == ["beyond"]
    assert set(one) == {"version", "implementation"} and one["version"] == 1
    assert "minor" not in one and "optional_families" not in one["implementation"]


@pytest.mark.spec("PROTO-13", "GAM-1", "KIND-3")
def test_set_gamma_and_penalty_kinds_over_the_protocol():
    # kinds (a, b), gamma 0: one step at s, a penalty of kind b judges s0 (PL_b = 1/1); set_gamma refuses a
    # mapping without b citing GAM-1, and a penalty without a kind is refused citing KIND-3, changing nothing.
    config = {"gamma": 0.0, "kinds": ["a", "b"]}
    agent = {"agent": "k"}
    requests = [
        {"cmd": "start", "version": 2, "minor": 1},
        {"cmd": "create", "seq": 1, **agent, "learner": "ImprovedPARP", "config": config, "actions": [0, 1]},
        {"cmd": "take", "seq": 2, **agent, "observation": "s", "action": 0},
        {"cmd": "end_episode", "seq": 3, **agent, "outcome": "penalty", "kind": None},
        {"cmd": "end_episode", "seq": 4, **agent, "outcome": "penalty", "kind": "b"},
        {"cmd": "set_gamma", "seq": 5, **agent, "gamma": {"a": 1.0}},
        {"cmd": "policy", "seq": 6, **agent, "observation": "s"},
        {"cmd": "set_gamma", "seq": 7, **agent, "gamma": {"a": 0.0, "b": 1.0}},
        {"cmd": "stop"},
    ]
    text = "".join(json.dumps(r) + "\n" for r in requests)
    done = subprocess.run([NODE, str(ADAPTER)], input=text, capture_output=True, text=True, timeout=60)
    replies = [json.loads(line) for line in done.stdout.splitlines()[1:]]
    assert replies[0] == {"seq": 1, "result": {}} and replies[1] == {"seq": 2, "result": {}}
    assert replies[2]["error"]["clause"] == "KIND-3"
    assert replies[3] == {"seq": 4, "result": {}}
    assert replies[4]["error"]["clause"] == "GAM-1"
    # No rule rational, so the fallback: s0's vector (0, 1) against s1's (0, 0): s1.
    assert replies[5] == {"seq": 6, "result": {"distribution": [0, 1]}}
    assert replies[6] == {"seq": 7, "result": {}}
