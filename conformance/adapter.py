"""The reference implementation behind the conformance protocol.

``python -m xol.conformance.adapter`` reads one JSON request per line on
stdin and writes one reply per line on stdout (``spec/conformance.md``,
*Protocol*).  :func:`factory` makes the same adapter for in-process runs
(``xol conform --python xol.conformance.adapter:factory``).

The adapter answers ``run`` with :mod:`xol.conformance.operations` and the
learner requests with the learners of :mod:`xol`; a :class:`xol.SpecError`
becomes an ``error`` reply naming its clause, an unknown family or learner a
``skipped`` reply.  The mutants of the test suite subclass
:class:`ReferenceAdapter` and replace one core function or learner.
"""

from __future__ import annotations

import json
import sys
from typing import Any

import xol

from .encoding import decode_atom, decode_atoms, decode_config
from .operations import OPERATIONS, reference_core
from .protocol import PROTOCOL_MINOR, PROTOCOL_VERSION, encode_line

__all__ = ["ReferenceAdapter", "OPTIONAL_FAMILIES", "factory", "main"]

#: The optional families (VEC-19) the reference offers, declared in its handshake (PROTO-12).
OPTIONAL_FAMILIES = ("beyond",)


class ReferenceAdapter:
    """The reference core and learners, answering protocol messages.

    Parameters
    ----------
    core : namespace, optional
        The core functions the operations call (:func:`reference_core` by
        default).
    learners : mapping, optional
        Learner name -> factory ``(actions, config) -> agent``; by default
        every learner of :data:`xol.registry.LEARNERS` under its class's name, as
        registered when the adapter is made.
    name : str
        The implementation name reported in the handshake.
    optional_families : sequence of str
        The optional families (VEC-19) declared in the handshake (PROTO-12):
        by default :data:`OPTIONAL_FAMILIES`, every one the reference offers.
    """

    def __init__(
        self,
        core: Any = None,
        learners: dict | None = None,
        name: str = "xol-reference",
        optional_families=None,
    ) -> None:
        self.core = core if core is not None else reference_core()
        self.learners = learners if learners is not None else default_learners()
        self.name = name
        #: The optional families declared in the handshake reply (PROTO-12).
        self.optional_families = list(OPTIONAL_FAMILIES if optional_families is None else optional_families)
        #: The learners made by ``create`` requests, by the agent name the runner gave them.
        self.agents: dict[str, Any] = {}

    def handle(self, message: dict) -> dict | None:
        """The reply to one request, or None for ``stop``."""
        cmd = message.get("cmd")
        if cmd == "start":
            return self._start(message)
        if cmd == "stop":
            return None
        seq = message.get("seq", 0)
        try:
            return {"seq": seq, **self._answer(cmd, message)}
        except xol.SpecError as exc:
            return {"seq": seq, "error": {"message": str(exc), "clause": exc.clause}}
        except (KeyError, TypeError, ValueError) as exc:
            return {"seq": seq, "error": {"message": f"malformed input: {exc!r}"}}

    def _start(self, message: dict) -> dict:
        """The handshake reply: version 2 and, for ``--protocol 1``, version 1 (CONF-16); minor 1 (PROTO-12)."""
        version = message.get("version") if message.get("version") in (1, PROTOCOL_VERSION) else PROTOCOL_VERSION
        implementation: dict[str, Any] = {
            "name": self.name,
            "language": "python",
            "version": xol.__version__,
            "homepage": "spec/conformance.md",
        }
        if version == 1:
            return {"version": version, "implementation": implementation}
        if self.optional_families:
            implementation["optional_families"] = list(self.optional_families)
        return {"version": version, "minor": PROTOCOL_MINOR, "implementation": implementation}

    def _answer(self, cmd: object, message: dict) -> dict:
        if cmd == "run":
            v = message["vector"]
            op = OPERATIONS.get((v["family"], v["operation"]))
            if op is None:
                return {"skipped": {"reason": f"no operation {v['family']}/{v['operation']}"}}
            return {"result": op(self.core, v["input"])}
        if cmd == "create":
            make = self.learners.get(message["learner"])
            if make is None:
                return {"skipped": {"reason": f"learner {message['learner']!r} is not available"}}
            actions = decode_atoms(message["actions"], "$.actions")
            self.agents[message["agent"]] = make(actions, decode_config(message["config"]))
            self.agents[message["agent"]].reset_episode()
            return {"result": {}}
        agent = self.agents[message["agent"]]
        if cmd == "policy":
            dist = agent.policy(decode_atom(message["observation"], "$.observation"))
            return {"result": {"distribution": [float(p) for p in dist.values()]}}
        if cmd == "take":
            agent.take(decode_atom(message["observation"], "$.observation"), decode_atom(message["action"], "$.action"))
            return {"result": {}}
        if cmd == "end_episode":
            agent.end_episode(message["outcome"], kind=message.get("kind"))
            return {"result": {}}
        if cmd == "set_gamma":  # PROTO-13
            set_gamma = getattr(agent, "set_gamma", None)
            if set_gamma is None:
                return {"error": {"message": f"{type(agent).__name__} has no gamma to set", "clause": "PROTO-13"}}
            set_gamma(message["gamma"])
            return {"result": {}}
        return {"error": {"message": f"unknown command {cmd!r}"}}


def default_learners() -> dict:
    """The learners of :data:`xol.registry.LEARNERS`, by class name, as ``(actions, config) -> agent``."""
    from . import learner_families

    return learner_families.reference_learners()


def factory() -> ReferenceAdapter:
    """A fresh reference adapter (the ``--python`` entry point)."""
    return ReferenceAdapter()


def main(argv: list[str] | None = None) -> int:
    """Serve the protocol on stdin/stdout until ``stop`` or end of input."""
    adapter = factory()
    for line in sys.stdin:
        if not line.strip():
            continue
        try:
            message = json.loads(line)
        except json.JSONDecodeError as exc:
            message = {"cmd": "invalid", "seq": 0, "error": str(exc)}
        reply = adapter.handle(message)
        if reply is None:
            break
        sys.stdout.write(encode_line(reply))
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
