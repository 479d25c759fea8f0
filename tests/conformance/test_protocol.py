"""The adapter protocol, seen from both ends (PROTO-*)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from xol.conformance.adapter import ReferenceAdapter
from xol.conformance.operations import sample_walk
from xol.conformance.protocol import SubprocessTransport, reply_fault
from xol.conformance.runner import run_suite

from .helpers import SUITE, by_id, faulty_process, in_process


class Recorder(ReferenceAdapter):
    """The reference adapter, keeping every message and reply."""

    def __init__(self, families=None):
        super().__init__(name="recorder")
        self.log: list[tuple[dict, dict | None]] = []
        self.families = families

    def handle(self, message):
        reply = super().handle(message)
        if message["cmd"] == "start" and self.families is not None:
            reply["implementation"]["families"] = self.families
        self.log.append((message, reply))
        return reply


def _record(families=None, only=None):
    rec = Recorder(families)
    run = run_suite(in_process(lambda: rec), families=only, suite=SUITE)
    return rec, run


@pytest.mark.spec("PROTO-1", "PROTO-10")
def test_the_reference_process_writes_only_reply_lines_and_exits_on_stop():
    lines = [
        {"cmd": "start", "version": 2},
        {
            "cmd": "run",
            "seq": 1,
            "vector": {"id": "d/1", "family": "detours", "operation": "detours", "input": {"episode": [["x", "a"]]}},
        },
        {"cmd": "stop"},
    ]
    proc = subprocess.run(
        [sys.executable, "-m", "xol.conformance.adapter"],
        input="".join(json.dumps(m) + "\n" for m in lines),
        capture_output=True,
        text=True,
        timeout=60,
    )
    out = proc.stdout.splitlines()
    assert proc.returncode == 0 and len(out) == 2
    assert all(isinstance(json.loads(line), dict) for line in out)
    assert json.loads(out[1]) == {"seq": 1, "result": {"path": [0], "detours": []}}


@pytest.mark.spec("PROTO-10")
def test_an_implementation_that_ignores_stop_is_killed():
    script = (
        "import sys, time\n"
        "for line in sys.stdin:\n"
        '    print(\'{"version": 1, "implementation": {"name": "n", "language": "py"}}\', flush=True)\n'
        "    time.sleep(600)\n"
    )
    t = SubprocessTransport([sys.executable, "-c", script])
    t.open()
    t.request({"cmd": "start", "version": 2}, 30)
    proc = t.proc
    t.close(grace=0.3)
    assert proc.poll() is not None


@pytest.mark.spec("PROTO-2", "PROTO-3", "PROTO-4")
def test_handshake_first_then_one_vector_per_run_request_without_its_answer():
    rec, run = _record(only=["prj"])
    first, reply = rec.log[0]
    assert first == {"cmd": "start", "version": 2, "minor": 1}
    assert reply["version"] == 2 and {"name", "language"} <= set(reply["implementation"])
    runs = [m for m, _ in rec.log if m["cmd"] == "run"]
    assert len(runs) == len([v for _, v in SUITE.vectors if v["family"] == "prj"])
    assert all(set(m["vector"]) == {"id", "family", "operation", "input"} for m in runs)
    seqs = [m["seq"] for m in runs]
    assert seqs == sorted(set(seqs))
    assert all(r["seq"] == m["seq"] for m, r in rec.log[1:] if m["cmd"] != "stop")


@pytest.mark.spec("PROTO-2", "CONF-6")
def test_a_handshake_of_another_version_fails_every_vector_and_the_run_ends():
    run = run_suite(
        in_process(lambda: __import__("tests.conformance.faulty", fromlist=["Faulty"]).Faulty("bad-start")),
        families=["detours"],
        suite=SUITE,
    )
    assert run.results and all(r.status == "error" for r in run.results)
    assert "handshake" in run.results[0].message


@pytest.mark.spec("PROTO-4", "CONF-7")
def test_a_reply_with_the_wrong_seq_is_an_error_at_dollar_seq():
    run = run_suite(faulty_process("wrong-seq", "prj/empty"), families=["prj"], suite=SUITE)
    r = by_id(run)["prj/empty"]
    assert (r.status, r.path) == ("error", "$.seq")
    assert sum(x.status == "pass" for x in run.results) == len(run.results) - 1


@pytest.mark.spec("PROTO-5")
@pytest.mark.parametrize(
    "reply, ok",
    [
        ({"seq": 1, "result": {}}, True),
        ({"seq": 1, "skipped": {"reason": "not offered"}}, True),
        ({"seq": 1, "error": {"message": "bad", "clause": "PL-2"}}, True),
        ({"seq": 1, "result": {}, "error": {"message": "both"}}, False),
        ({"seq": 1, "skipped": {"reason": ""}}, False),
        ({"seq": 1, "error": {}}, False),
        ({"result": {}}, False),
        ({"seq": True, "result": {}}, False),
    ],
)
def test_a_reply_is_exactly_one_of_result_skipped_error(reply, ok):
    assert (reply_fault(reply, "reply") is None) is ok


@pytest.mark.spec("PROTO-6", "PROTO-8", "PROTO-9")
def test_learner_runs_create_then_policy_take_pairs_sampled_by_the_runner():
    rec, run = _record(only=["learner_improved_parp"])
    assert all(r.status == "pass" for r in run.results)
    vector = next(v for _, v in SUITE.vectors if v["id"] == "learner_improved_parp/default-mdp-6x2")
    msgs = [(m, r) for m, r in rec.log if m.get("agent") == vector["id"]]
    create = msgs[0][0]
    assert create["cmd"] == "create" and create["config"] == vector["input"]["config"]
    assert not {"seed", "rng"} & set(create) and "seed" not in create["config"]
    trace = iter(vector["input"]["trace"])
    i = 1
    for event in trace:
        if "observation" in event:
            (policy, reply), (again, reply2), (take, _) = msgs[i], msgs[i + 1], msgs[i + 2]
            assert policy["cmd"] == again["cmd"] == "policy" and take["cmd"] == "take"
            assert reply2["result"] == reply["result"]
            dist = dict(zip(create["actions"], reply["result"]["distribution"]))
            assert take["action"] == sample_walk(dist, event["u"])
            i += 3
        else:
            assert msgs[i][0]["cmd"] == "end_episode" and msgs[i][0]["outcome"] == event["outcome"]
            i += 1
    assert i == len(msgs)


@pytest.mark.spec("AG-2", "PROTO-8")
def test_policy_does_not_change_the_reference_agent():
    a = ReferenceAdapter()
    a.handle({"cmd": "create", "seq": 1, "agent": "g", "learner": "ImprovedPARP", "config": {}, "actions": [0, 1]})
    a.handle({"cmd": "take", "seq": 2, "agent": "g", "observation": 0, "action": 1})
    first = a.handle({"cmd": "policy", "seq": 3, "agent": "g", "observation": 0})
    again = a.handle({"cmd": "policy", "seq": 4, "agent": "g", "observation": 0})
    assert first["result"] == again["result"]


class ImpurePolicy(ReferenceAdapter):
    """An adapter whose policy drifts each time it is asked (it changes the agent)."""

    def __init__(self):
        super().__init__(name="impure")
        self.asked = 0

    def handle(self, message):
        reply = super().handle(message)
        if message["cmd"] == "policy" and "result" in reply:
            self.asked += 1
            dist = reply["result"]["distribution"]
            if self.asked % 2 == 0 and len(dist) > 1 and dist[0] > 0:
                dist[0], dist[1] = dist[0] - 1e-3, dist[1] + 1e-3
        return reply


@pytest.mark.spec("AG-2", "PROTO-8")
def test_a_policy_that_changes_when_asked_again_fails():
    run = run_suite(in_process(ImpurePolicy), families=["learner_random"], suite=SUITE)
    assert run.results and all(r.status == "fail" and "asking for the policy again" in r.message for r in run.results)


@pytest.mark.spec("PROTO-7")
def test_families_declared_in_the_handshake_limit_what_is_sent():
    rec, run = _record(families=["detours"], only=["detours", "prj"])
    sent = {m["vector"]["family"] for m, _ in rec.log if m["cmd"] == "run"}
    assert sent == {"detours"}
    prj = [r for r in run.results if r.family == "prj"]
    assert prj and all(r.status == "skip" and "handshake" in r.message for r in prj)


@pytest.mark.spec("PROTO-11", "VEC-6")
def test_the_reference_names_the_clause_it_rejects_by():
    reply = ReferenceAdapter().handle(
        {
            "cmd": "run",
            "seq": 7,
            "vector": {
                "id": "penalty_level/x",
                "family": "penalty_level",
                "operation": "penalty_level",
                "input": {"n_penalty": 3, "n_selected": 2, "gamma": 0.5},
            },
        }
    )
    assert reply["seq"] == 7 and reply["error"]["clause"] == "PL-2"


class NamesAnotherClause(ReferenceAdapter):
    """The reference adapter, rejecting with the right error but naming the wrong clause, or none."""

    def __init__(self, clause):
        super().__init__(name="wrong-clause")
        self.clause = clause

    def handle(self, message):
        reply = super().handle(message)
        if reply and "error" in reply:
            error = {"message": reply["error"]["message"]}
            if self.clause:
                error["clause"] = self.clause
            return {**reply, "error": error}
        return reply


@pytest.mark.spec("VEC-6", "PROTO-11", "CONF-16")
@pytest.mark.parametrize("clause", ["PL-4", None])
def test_a_rejection_naming_another_clause_or_none_fails_except_under_protocol_1(clause):
    from xol.conformance.runner import Limits

    run = run_suite(in_process(lambda: NamesAnotherClause(clause)), families=["penalty_level"], suite=SUITE)
    r = by_id(run)["penalty_level/np-over-n"]
    assert (r.status, r.path) == ("fail", "$.error.clause") and "citing PL-2" in r.message
    gamma = by_id(run)["penalty_level/gamma-above-one"]
    assert gamma.status == ("pass" if clause == "PL-4" else "fail")
    legacy = run_suite(
        in_process(lambda: NamesAnotherClause(clause)),
        families=["penalty_level"],
        suite=SUITE,
        limits=Limits(protocol=1),
    )
    assert all(x.status == "pass" for x in legacy.results)


@pytest.mark.spec("CONF-16", "PROTO-2")
def test_protocol_1_sends_version_1_and_a_version_2_reply_fails_it():
    from xol.conformance.runner import Limits

    rec = Recorder()
    run = run_suite(in_process(lambda: rec), families=["detours"], suite=SUITE, limits=Limits(protocol=1))
    assert rec.log[0][0] == {"cmd": "start", "version": 1} and all(r.status == "pass" for r in run.results)
    from xol.conformance import report

    assert "protocol 1 (legacy" in report.format_table(run)
