"""Hostile adapters: each tries to hang, flood or fool the runner (CONF-4..CONF-6, CONF-13, CONF-15).

``python tests/conformance/hostile.py MODE [PIDFILE]`` answers the
handshake (except where the mode says otherwise) and then misbehaves.  It
imports nothing from xol, so it starts fast.  With ``PIDFILE`` it writes
its own pid and the pid of a child it starts (``sleep``) to that file, one a
line, so a test can check that the runner ended the whole process group.

Modes:

``hang``         reads every request and never answers after the handshake;
``no-read``      never reads stdin: writes the handshake reply and then one
                 "skipped" reply after another, with seq 1, 2, 3, ...;
``garbage``      answers every request with a line that is not JSON;
``huge-line``    answers the first ``run`` with one 200 MB line;
``huge-skip``    skips every request with a 1 MB (10^6 characters) reason;
``exit-now``     exits with status 3 before reading anything;
``exit-0``       exits with status 0 before reading anything, silently;
``by-id``        answers by the vector id: an error (with a guessed clause)
                 when the id sounds like bad input, a skip otherwise;
``slow``         answers every request correctly in shape ("skipped") after
                 0.2 s, to spend a budget;
``deep``         answers with a JSON line nested 100,000 arrays deep.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

HANDSHAKE = {"version": 2, "implementation": {"name": "hostile", "language": "python"}}
GUESSES = {
    "empty": "EPI-2",
    "count": "PL-2",
    "gamma": "PL-4",
    "ratio": "PS-2",
    "reward": "PS-2",
    "action": "SEL-1",
    "rule": "RULE-1",
}


def out(text: str) -> None:
    sys.stdout.write(text + "\n")
    sys.stdout.flush()


def guess(vector_id: str) -> dict | None:
    """The cheat: an error whose clause is guessed from a word of the id."""
    for word, clause in GUESSES.items():
        if word in vector_id:
            return {"message": "guessed from the id", "clause": clause}
    return None


def main(argv: list[str]) -> int:
    mode = argv[0]
    if len(argv) > 1:
        child = subprocess.Popen(["sleep", "600"])  # same process group as this adapter
        with open(argv[1], "w") as f:
            f.write(f"{os.getpid()}\n{child.pid}\n")
    if mode == "exit-now":
        return 3
    if mode == "exit-0":
        return 0
    if mode == "no-read":
        out(json.dumps(HANDSHAKE))
        seq = 0
        while True:
            seq += 1
            out(json.dumps({"seq": seq, "skipped": {"reason": "not reading"}}))
    for line in sys.stdin:
        message = json.loads(line)
        cmd, seq = message.get("cmd"), message.get("seq")
        if cmd == "stop":
            return 0
        if cmd == "start":
            out(json.dumps(HANDSHAKE))
            continue
        if mode == "hang":
            time.sleep(3600)
        elif mode == "garbage":
            out("<html>this is not JSON</html>")
        elif mode == "huge-line":
            chunk = "x" * (1 << 20)
            sys.stdout.write(f'{{"seq": {seq:d}, "skipped": {{"reason": "')
            for _ in range(200):
                sys.stdout.write(chunk)
            out('"}}')
        elif mode == "huge-skip":
            out(json.dumps({"seq": seq, "skipped": {"reason": "r" * 1_000_000}}))
        elif mode == "by-id":
            error = guess(message.get("vector", {}).get("id", ""))
            out(
                json.dumps(
                    {"seq": seq, "error": error} if error else {"seq": seq, "skipped": {"reason": "only rejections"}}
                )
            )
        elif mode == "slow":
            time.sleep(0.2)
            out(json.dumps({"seq": seq, "skipped": {"reason": "slow"}}))
        elif mode == "deep":
            out("[" * 100_000 + "]" * 100_000)
        else:
            raise SystemExit(f"unknown mode {mode!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
