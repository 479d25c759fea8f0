"""The §5.3 split as separate processes on loopback: the vision process and the host speak UDP (UDP-3..UDP-7).

Processes (``multiprocessing``, spawn start method):

vision
    The image-processing PC, with the simulated field in front of its
    camera: renders a frame of the simulator's true poses, measures it
    (:class:`~xol.sim.vision.measure.Vision`), sends a ``poses`` datagram,
    then waits up to ``wait`` seconds for the ``actions`` that answer it.
    Without an answer (the datagram or the answer was lost or late) the
    robots repeat their last command, as a real robot would, and the
    simulator steps on.  Stale or malformed answers, and datagrams from
    elsewhere than the host or with another session token (UDP-9), are
    counted and skipped.
host
    :func:`~xol.sim.vision.host.host_main`: the learners.
relay (optional)
    :func:`relay_main`, between vision and host: drops, swaps and
    duplicates ``poses`` datagrams with a seeded generator, and records
    exactly what it did, so a test can check the host's counts (UDP-7).
    It takes datagrams from the vision's address only, and counts and
    skips what does not decode.

:func:`run_split` starts them, connects their ports, hands each process its
peer's address and the run's session token (UDP-9) and collects their
reports; every wait has a timeout and a process still alive at the end is
terminated, so a run never hangs.  ``python -m xol.sim.vision.split --loss 0.1``
runs it once from the command line and prints the reports.
"""

from __future__ import annotations

import multiprocessing
import secrets
import select
import socket
import time
from typing import Any

import numpy as np

from xol.errors import ProtocolError

from .host import drain, host_main
from .protocol import decode, encode, end_message, poses_message

__all__ = ["run_split", "vision_main", "relay_main", "RelayPlan", "main"]

_LOOPBACK = "127.0.0.1"


def _socket() -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind((_LOOPBACK, 0))
    sock.setblocking(False)
    return sock


def vision_main(conn, spec: dict) -> None:
    """The vision process: simulator, camera and vision; poses out, actions in (UDP-3, UDP-6).

    ``spec``: ``trials``, ``seed``, ``soccer`` (config overrides), ``noise``
    (a level of ``NOISE_LEVELS``), ``wait`` (seconds per frame for an
    answer), ``deadline``.  Sends ``("port", port)``, waits for
    ``("go", destination, host, session)``: where to send the poses, the
    only address actions are taken from, and the session token (UDP-9); and
    sends its report at the end.  Trial ``k`` resets the simulator with seed
    ``seed * 1000 + k``; the camera draws from ``default_rng([seed,
    CAMERA_STREAM])``.  After the last trial it sends ``end`` three times.
    """
    from xol.sim.soccer import LEARNERS, SoccerPassEnv, make_config

    from .camera import Camera, camera_config
    from .camera_loop import CAMERA_STREAM
    from .measure import Vision

    config = make_config(**spec.get("soccer", {}))
    env = SoccerPassEnv(config)
    camera = Camera(config, camera_config(spec.get("noise", "none")))
    vision = Vision(camera)
    rng = np.random.default_rng([spec["seed"], CAMERA_STREAM])
    sock = _socket()
    conn.send(("port", sock.getsockname()[1]))
    deadline = time.monotonic() + spec.get("deadline", 60.0)
    if not conn.poll(spec.get("deadline", 60.0)):
        sock.close()
        return
    _, destination, host, session = conn.recv()
    peer = (tuple(host), session)
    wait = spec.get("wait", 0.05)
    seq = 0
    report: dict[str, Any] = {
        "frames": 0,
        "answered": 0,
        "unanswered": 0,
        "stale": 0,
        "malformed": 0,
        "foreign": 0,
        "missing": 0,
        "outcomes": [],
        "complete": False,
    }
    previous = None
    for trial in range(spec["trials"]):
        env.reset(seed=spec["seed"] * 1000 + trial)
        command = {name: 0 for name in LEARNERS}
        while env.agents and time.monotonic() < deadline:
            measured = vision.measure(camera.render(env.poses(), rng))
            report["missing"] += len(measured.missing)
            t = round(env.steps * config.dt, 6)
            sock.sendto(encode(poses_message(seq, t, trial, previous, measured, session=session)), destination)
            answer = _await(sock, seq, wait, report, peer)
            if answer is None:
                report["unanswered"] += 1
            else:
                report["answered"] += 1
                command = answer
            env.step(command)
            seq += 1
            report["frames"] += 1
        if env.agents:
            break
        previous = env.outcome
        report["outcomes"].append(previous)
    else:
        report["complete"] = True
    for i in range(3):  # a lost end would only make the host wait for its deadline
        t = round(env.steps * config.dt, 6)
        sock.sendto(encode(end_message(i, t, len(report["outcomes"]), previous, seq, session=session)), destination)
    sock.close()
    conn.send(report)


def _await(sock: socket.socket, seq: int, wait: float, report: dict, peer: tuple) -> dict | None:
    """The actions answering ``seq``, or None after ``wait`` seconds; older answers are stale.

    ``peer`` is ``(host address, session)``: anything else is foreign (UDP-9).
    """
    until = time.monotonic() + wait
    while True:
        for data, source in drain(sock):
            if source != peer[0]:
                report["foreign"] += 1
                continue
            try:
                message = decode(data)
            except ProtocolError:
                report["malformed"] += 1
                continue
            if message["session"] != peer[1]:
                report["foreign"] += 1
                continue
            if message["kind"] != "actions" or message["ack"] != seq:
                report["stale"] += 1
                continue
            return message["actions"]
        left = until - time.monotonic()
        if left <= 0:
            return None
        select.select([sock], [], [], left)


class RelayPlan:
    """What the lossy relay does to each ``poses`` datagram, drawn from a seeded generator (UDP-7).

    For each datagram in arrival order: with probability ``drop`` it is
    dropped; otherwise, if one is held, this one is forwarded, then the
    held one (a swap: the held one arrives late); otherwise with
    probability ``swap`` it is held; otherwise it is forwarded, and with
    probability ``duplicate`` forwarded twice.  Draws: one uniform per
    datagram for the drop, and one for the swap or duplicate decision when
    it is reached.
    """

    def __init__(
        self, seed: int, drop: float = 0.1, swap: float = 0.1, duplicate: float = 0.05, garbage: float = 0.0
    ) -> None:
        self.rng = np.random.default_rng(seed)
        self.drop, self.swap, self.duplicate, self.garbage = drop, swap, duplicate, garbage
        self.held: tuple[bytes, int] | None = None
        self.log: dict[str, list[Any]] = {
            "dropped": [],
            "swapped": [],
            "duplicated": [],
            "forwarded": [],
            "garbage": [],
        }

    def junk(self) -> bytes | None:
        """With probability ``garbage``, a malformed datagram to send as well (UDP-5), in turn: not JSON,
        too long, a wrong field; else None.  One uniform draw per ``poses`` datagram when ``garbage > 0``."""
        if self.garbage <= 0 or self.rng.random() >= self.garbage:
            return None
        kinds = (b"\xff not json", b"{" + b" " * 2000 + b"}", b'{"kind":"poses","seq":-1}')
        data = kinds[len(self.log["garbage"]) % len(kinds)]
        self.log["garbage"].append(len(data))
        return data

    def on_poses(self, data: bytes, seq: int) -> list[tuple[bytes, int]]:
        """The ``(datagram, seq)`` to forward now, in order, for one incoming ``poses`` datagram ``seq``."""
        if self.rng.random() < self.drop:
            self.log["dropped"].append(seq)
            return []
        if self.held is not None:
            out = [(data, seq), self.held]
            self.log["swapped"].append(self.held[1])
            self.held = None
            return out
        u = self.rng.random()
        if u < self.swap:
            self.held = (data, seq)
            return []
        if u < self.swap + self.duplicate:
            self.log["duplicated"].append(seq)
            return [(data, seq), (data, seq)]
        return [(data, seq)]

    def flush(self) -> list[tuple[bytes, int]]:
        """The held datagram, if any, to forward in order before the ``end``."""
        out = [self.held] if self.held is not None else []
        self.held = None
        return out


def relay_main(conn, spec: dict) -> None:
    """The lossy relay process (UDP-7): ``spec`` has ``seed``, ``drop``, ``swap``, ``duplicate``, ``garbage``,
    ``deadline``.

    Sends ``("port", port)``, gets ``("go", host, vision)``: the host's
    address and the only address datagrams are taken from; forwards until
    the first ``end`` (after flushing a held datagram in order) and reports
    its log, with ``foreign`` and ``malformed``, the datagrams it skipped.
    """
    plan = RelayPlan(
        spec["seed"],
        spec.get("drop", 0.1),
        spec.get("swap", 0.1),
        spec.get("duplicate", 0.05),
        spec.get("garbage", 0.0),
    )
    sock = _socket()
    conn.send(("port", sock.getsockname()[1]))
    if not conn.poll(spec.get("deadline", 60.0)):
        sock.close()
        return
    _, host, vision = conn.recv()
    plan.log["foreign"], plan.log["malformed"] = [], []
    deadline = time.monotonic() + spec.get("deadline", 60.0)
    ended = False
    while not ended and time.monotonic() < deadline:
        for data, source in drain(sock):
            if source != tuple(vision):
                plan.log["foreign"].append(len(data))
                continue
            try:
                message = decode(data)
            except ProtocolError as error:
                plan.log["malformed"].append(error.clause)
                continue
            if message["kind"] == "poses":
                out = plan.on_poses(data, message["seq"])
                junk = plan.junk()
                if junk is not None:
                    out.append((junk, -1))
            else:
                out = plan.flush() + [(data, -1)]
                ended = True
            for d, s in out:
                sock.sendto(d, host)
                if s >= 0:
                    plan.log["forwarded"].append(s)
            if ended:  # the vision sends end more than once; the host needs one
                break
        if not ended:
            select.select([sock], [], [], 0.01)
    sock.close()
    conn.send(plan.log)


def run_split(
    trials: int = 2,
    *,
    method: str = "random",
    gamma: float | None = None,
    seed: int = 0,
    soccer: dict | None = None,
    noise: str = "none",
    relay: dict | None = None,
    wait: float = 0.05,
    deadline: float = 60.0,
) -> dict[str, Any]:
    """Run vision and host (and a lossy relay) as separate processes and return their reports (UDP-3..UDP-7).

    Parameters
    ----------
    trials : int
        Trials the vision process runs.
    method, gamma, seed
        The host's learners (:func:`~xol.sim.vision.learners.make_learner`).
    soccer : dict, optional
        Simulator overrides, e.g. ``{"decision_period": 40}``.
    noise : str
        The camera's noise level.
    relay : dict, optional
        If given, a lossy relay between vision and host with these
        :class:`RelayPlan` parameters (``seed``, ``drop``, ``swap``,
        ``duplicate``, ``garbage``).
    wait : float
        Seconds the vision waits for an answer per frame.
    deadline : float
        Seconds after which every process stops and reports.

    Returns
    -------
    dict
        ``host``, ``vision`` and (with a relay) ``relay`` reports; a report
        is None if its process did not deliver one in time.
    """
    ctx = multiprocessing.get_context("spawn")
    soccer = dict(soccer or {})
    roles = {
        "host": (host_main, {"method": method, "gamma": gamma, "seed": seed, "soccer": soccer, "deadline": deadline}),
        "vision": (
            vision_main,
            {"trials": trials, "seed": seed, "soccer": soccer, "noise": noise, "wait": wait, "deadline": deadline},
        ),
    }
    if relay is not None:
        roles["relay"] = (relay_main, {**relay, "deadline": deadline})
    pipes, procs, ports = {}, {}, {}
    try:
        for name, (target, spec) in roles.items():
            parent, child = ctx.Pipe()
            proc = ctx.Process(target=target, args=(child, spec), name=f"xol-vision-{name}", daemon=True)
            proc.start()
            pipes[name], procs[name] = parent, proc
        for name, pipe in pipes.items():
            if not pipe.poll(deadline):
                raise TimeoutError(f"the {name} process did not report its port")
            ports[name] = (_LOOPBACK, pipe.recv()[1])
        session = secrets.randbits(52)  # the run's token (UDP-9): a nonce, never part of a result
        # with a relay, the poses go through it: it is the host's peer, and the vision sends to it
        poses_from = ports["relay"] if relay is not None else ports["vision"]
        poses_to = ports["relay"] if relay is not None else ports["host"]
        pipes["host"].send(("address", ports["vision"], poses_from, session))
        if relay is not None:
            pipes["relay"].send(("go", ports["host"], ports["vision"]))
        pipes["vision"].send(("go", poses_to, ports["host"], session))
        reports = {}
        end = time.monotonic() + deadline + 10.0
        for name in ("vision", "relay", "host"):
            if name in pipes:
                pipe = pipes[name]
                reports[name] = pipe.recv() if pipe.poll(max(0.0, end - time.monotonic())) else None
        return reports
    finally:
        for proc in procs.values():
            proc.join(timeout=5.0)
            if proc.is_alive():
                proc.terminate()
                proc.join(timeout=5.0)


def main(argv: list[str] | None = None) -> int:
    """``python -m xol.sim.vision.split``: run the split once and print the three reports as JSON."""
    import argparse
    import json

    parser = argparse.ArgumentParser(prog="python -m xol.sim.vision.split", description=main.__doc__)
    parser.add_argument("--trials", type=int, default=2)
    parser.add_argument("--method", default="improved_parp")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--decision-period", type=int, default=40)
    parser.add_argument("--noise", default="low")
    parser.add_argument("--loss", type=float, default=0.0, help="drop, swap, duplicate and garble this share")
    args = parser.parse_args(argv)
    relay = None
    if args.loss > 0:
        relay = {"seed": args.seed, "drop": args.loss, "swap": args.loss, "duplicate": args.loss, "garbage": args.loss}
    reports = run_split(
        args.trials,
        method=args.method,
        seed=args.seed,
        noise=args.noise,
        relay=relay,
        soccer={"decision_period": args.decision_period},
    )
    if reports.get("relay"):
        reports["relay"] = {k: len(v) for k, v in reports["relay"].items()}
    print(json.dumps(reports, indent=1))
    return 0


if __name__ == "__main__":
    import sys

    sys.exit(main())
