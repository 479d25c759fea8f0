"""Adapters that leave the runner's process group or bend JSON (CONF-15a, PROTO-1a).

``python tests/reliab/leaving_adapter.py MODE [PIDFILE]`` answers the
handshake and then, by mode:

``setsid``        before the handshake, starts a grandchild that calls
                  ``setsid()`` (its parent exits at once, so it is nobody's
                  child in the group) and sleeps; writes its pid to PIDFILE;
                  then answers every request with garbage, so the runner
                  restarts it;
``setsid-env``    the same, but the grandchild clears its environment
                  (``execve`` with an empty one): the limit CONF-15a states;
``reply:KIND``    answers every request after the handshake with one line
                  that is JSON only to a lax reader: ``utf8`` (a byte that
                  is not UTF-8 in a string), ``nan``, ``infinity``, ``twice``
                  (``seq`` given twice), ``surrogate`` (a lone ``\\ud800``).

It imports nothing from xol, so it starts fast.
"""

from __future__ import annotations

import json
import os
import sys

HANDSHAKE = {"version": 2, "implementation": {"name": "leaving", "language": "python"}}
#: The reply lines of the ``reply:KIND`` modes, with ``SEQ`` standing for the request's seq.
REPLIES = {
    "utf8": b'{"seq":SEQ,"skipped":{"reason":"caf\xe9"}}',
    "nan": b'{"seq":SEQ,"result":{"x":NaN}}',
    "infinity": b'{"seq":SEQ,"result":{"x":-Infinity}}',
    "twice": b'{"seq":SEQ,"seq":SEQ,"skipped":{"reason":"r"}}',
    "surrogate": b'{"seq":SEQ,"skipped":{"reason":"\\ud800"}}',
}


def leave(pidfile: str, clean_env: bool) -> None:
    """Start a grandchild in a session of its own, write its pid, and let its parent exit."""
    r, w = os.pipe()
    if os.fork() == 0:  # the child: a new session, then the grandchild, then exit
        os.setsid()
        pid = os.fork()
        if pid == 0:
            os.close(r)
            os.close(w)
            argv = ["sleep", "600"]
            if clean_env:
                os.execve("/bin/sleep", argv, {})
            os.execvp("sleep", argv)
        os.write(w, f"{pid}\n".encode())
        os._exit(0)
    os.close(w)
    with os.fdopen(r) as fh, open(pidfile, "a") as out:
        out.write(fh.read())


def main(argv: list[str]) -> int:
    mode = argv[0]
    if mode in ("setsid", "setsid-env"):
        leave(argv[1], clean_env=mode == "setsid-env")
    out = sys.stdout.buffer
    for line in sys.stdin.buffer:
        message = json.loads(line)
        if message.get("cmd") == "stop":
            return 0
        if message.get("cmd") == "start":
            out.write(json.dumps(HANDSHAKE).encode() + b"\n")
        elif mode.startswith("reply:"):
            out.write(REPLIES[mode.split(":", 1)[1]].replace(b"SEQ", str(message["seq"]).encode()) + b"\n")
        else:
            out.write(b"not json\n")
        out.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
