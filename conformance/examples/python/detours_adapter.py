"""A conformance adapter for one family, detours, in plain Python written from the spec (no xol import).

xol conform --impl "python3 conformance/examples/python/detours_adapter.py" --family detours
"""

import json
import sys


class SpecError(Exception):
    """A bad input and the clause it breaks, which the error reply names (PROTO-11)."""

    def __init__(self, clause, message):
        super().__init__(message)
        self.clause = clause


def states_of(episode):
    """The states of an episode (EPI-2, RULE-1, VEC-8), keyed by their JSON text so that "1" is not 1."""
    if not isinstance(episode, list) or not episode:
        raise SpecError("EPI-2", "an episode must be a non-empty array of rules")
    if not all(isinstance(r, list) and len(r) == 2 for r in episode):
        raise SpecError("RULE-1", "a rule must be the 2-array [state, action]")
    whole = [[int(x) if isinstance(x, float) and x.is_integer() else x for x in r] for r in episode]  # VEC-17
    if any(isinstance(x, bool) or not isinstance(x, (str, int)) for r in whole for x in r):
        raise SpecError("VEC-8", "a state or an action must be a string or an integer")
    return [json.dumps(s) for s, _ in whole]


def detours(states):
    """DET-1..DET-4: jump to the last position of each next state; the runs jumped over are the detours."""
    last = {s: i for i, s in enumerate(states)}
    path = [last[states[0]]]
    while path[-1] != len(states) - 1:
        path.append(last[states[path[-1] + 1]])
    starts = [0] + [p + 1 for p in path]
    return {"path": path, "detours": [[a, p] for a, p in zip(starts, path) if p > a]}


def answer(request):
    if request["cmd"] == "start":  # PROTO-2; PROTO-7: send me the family detours only
        return {"version": 2, "implementation": {"name": "detours-py", "language": "python", "families": ["detours"]}}
    seq, vector = request.get("seq", 0), request.get("vector", {})
    if vector.get("operation") != "detours":
        return {"seq": seq, "skipped": {"reason": "only the family detours is implemented"}}
    try:
        return {"seq": seq, "result": detours(states_of(vector["input"]["episode"]))}
    except SpecError as e:
        return {"seq": seq, "error": {"message": str(e), "clause": e.clause}}


for line in sys.stdin:  # PROTO-1: one JSON object a line, each way; stop ends it without a reply (PROTO-10)
    request = json.loads(line)
    if request["cmd"] == "stop":
        break
    print(json.dumps(answer(request)), flush=True)
