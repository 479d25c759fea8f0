"""Save a learner's learned state to a file and load it back (AG-12).

The format is a numpy ``.npz`` archive (``numpy.savez``, read back with
``allow_pickle=False``), built on the learners' generic table mechanism: it
holds every table of the agent's ``TABLES`` (each a ``(rows, M)`` array),
under ``table/<name>``, and one JSON document under ``meta``::

    {"format": "xol-agent", "version": 1,
     "learner": "ImprovedPARP",            # a class exported by xol
     "actions": [0, 1, 2, 3],              # the action set, in order
     "config": {"gamma": 0.8, ...},        # every field of the configuration
     "observations": {"kind": "count", "n": 48}
                   | {"kind": "declared", "values": [...]}
                   | {"kind": "seen", "values": [...]},   # rows in order
     "rows": 48,                           # rows of every table
     "tables": {"n": "int64", ...},        # dtype of each saved table
     "rng": {...} | null}                  # bit_generator.state, or null

Actions, observations and configuration values are encoded as JSON values,
a tuple as ``{"tuple": [...]}`` (so the tuples of ``Tuple`` observation
spaces survive) and a mapping as ``{"mapping": [[key, value], ...]}`` in its
order (Improved PARP's per-kind ``gamma``); only ``None``, booleans,
integers, floats, strings and tuples and mappings of them can be saved.

An agent's ``TABLES`` are its class's, except where its configuration
changes them: Improved PARP with penalty kinds holds ``n_penalty_0``,
``n_penalty_1``, ... (one ``Np`` table per kind, in the order of ``kinds``)
instead of ``n_penalty`` (KIND-6), and :func:`load` expects the tables of the
agent that the saved configuration builds.  The episode under way is not saved: a loaded agent
starts with an empty episode, as after :meth:`~xol.Agent.reset_episode`.

A table is restored into the dtype that the learner's ``TABLES`` names
*now*, so a file stays loadable when a table's dtype changes, as long as
every value survives the cast exactly (else AG-12); the tables are written
in place, and a learner that keeps data derived from them is told so
through its ``tables_changed()`` method, if it has one.  A learner whose
learned state is not all in ``TABLES`` (PARP, with its transition store)
is refused rather than saved in part.

Examples
--------
>>> import io, xol
>>> ag = xol.ImprovedPARP(["a", "b"], seed=0)
>>> ag.take("x", "a"); ag.end_episode("penalty")
>>> buf = io.BytesIO(); save(ag, buf); _ = buf.seek(0)
>>> back = load(buf)
>>> back.policy("x") == ag.policy("x"), back.act("x") == ag.act("x")
(True, True)
"""

from __future__ import annotations

import json
import numbers
from collections.abc import Mapping
from dataclasses import fields
from pathlib import Path
from typing import IO, Any

import numpy as np

from .agent import Agent, make_rng
from .errors import SpecError

__all__ = ["save", "load", "state", "FORMAT", "VERSION"]

#: The ``format`` field of an agent file's ``meta`` document (AG-12).
FORMAT = "xol-agent"
#: The agent file version written, and the only one :func:`load` accepts (AG-12).
VERSION = 1


def _encode(value: Any) -> Any:
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, float):
        return value
    if isinstance(value, tuple):
        return {"tuple": [_encode(v) for v in value]}
    if isinstance(value, Mapping):
        return {"mapping": [[_encode(k), _encode(v)] for k, v in value.items()]}
    raise SpecError(
        "AG-12", "only None, booleans, numbers, strings, and tuples and mappings of them, can be saved", value
    )


def _decode(value: Any) -> Any:
    if isinstance(value, dict):
        if "mapping" in value:
            return {_decode(k): _decode(v) for k, v in value["mapping"]}
        return tuple(_decode(v) for v in value["tuple"])
    return value


def _table_names(agent: Agent) -> list[str]:
    # _tables() may name a table otherwise (Improved PARP's n_penalty[<kind>]): compared by identity.
    held = {id(getattr(agent, name)) for name in agent.TABLES}
    extra = [name for name, table in agent._tables() if id(table) not in held]
    if extra:
        raise SpecError(
            "AG-12",
            f"{type(agent).__name__} holds learned state outside its TABLES, which this format does not save",
            extra,
        )
    return list(agent.TABLES)


def state(agent: Agent, *, rng: bool = True) -> tuple[dict, dict[str, np.ndarray]]:
    """The ``(meta, tables)`` that :func:`save` writes (AG-12)."""
    if not isinstance(agent, Agent):
        raise SpecError("AG-12", "only an xol.Agent can be saved", agent)
    names = _table_names(agent)
    index = agent.index
    if index._identity:
        observations = {"kind": "count", "n": index._identity}
    else:
        observations = {
            "kind": "declared" if index.declared else "seen",
            "values": [_encode(index.observation(r)) for r in range(index.capacity)],
        }
    tables = {name: np.asarray(getattr(agent, name)) for name in names}
    meta = {
        "format": FORMAT,
        "version": VERSION,
        "learner": type(agent).__name__,
        "actions": [_encode(a) for a in agent.actions],
        "config": {f.name: _encode(getattr(agent.config, f.name)) for f in fields(agent.config)},
        "observations": observations,
        "rows": int(agent._capacity),
        "tables": {name: t.dtype.str for name, t in tables.items()},
        "rng": agent.rng.bit_generator.state if rng else None,
    }
    return meta, tables


def save(agent: Agent, file: str | Path | IO[bytes], *, rng: bool = True) -> None:
    """Write ``agent``'s learned state to ``file`` (a path or a binary file), AG-12.

    Parameters
    ----------
    rng : bool
        Also save the state of the agent's generator (default), so that the
        loaded agent draws the same actions from there on.
    """
    meta, tables = state(agent, rng=rng)
    # numpy's stubs let mypy match the ** of arrays against savez's allow_pickle: bool keyword.
    np.savez(file, meta=np.array(json.dumps(meta)), **{f"table/{k}": v for k, v in tables.items()})  # type: ignore[arg-type]


def _learner(name: Any) -> type[Agent]:
    import xol

    cls = getattr(xol, name, None) if isinstance(name, str) else None
    if not (isinstance(cls, type) and issubclass(cls, Agent)):
        raise SpecError("AG-12", "the file names no learner of xol", name)
    return cls


def load(file: str | Path | IO[bytes], *, seed: Any = None) -> Agent:
    """The agent that :func:`save` wrote to ``file`` (AG-12).

    Parameters
    ----------
    seed : None, int or numpy.random.Generator
        The loaded agent's generator: if None, the saved generator state
        (or a fresh unseeded generator if none was saved); else
        ``make_rng(seed)`` (AG-7).

    Raises
    ------
    SpecError
        AG-12 for a file of another format or version, an unknown learner,
        or tables that do not fit it.
    """
    try:
        archive = np.load(file, allow_pickle=False)
    except (OSError, ValueError) as e:
        raise SpecError("AG-12", f"not an xol agent file ({e})", str(file)) from None
    with archive:
        try:
            meta = json.loads(str(archive["meta"][()]))
        except (KeyError, ValueError):
            raise SpecError("AG-12", "not an xol agent file (no meta)", str(file)) from None
        if not isinstance(meta, dict) or meta.get("format") != FORMAT:
            raise SpecError("AG-12", "not an xol agent file", meta.get("format") if isinstance(meta, dict) else meta)
        if meta.get("version") != VERSION:
            raise SpecError("AG-12", f"unsupported agent file version (this is version {VERSION})", meta.get("version"))
        tables = {name[len("table/") :]: archive[name] for name in archive.files if name.startswith("table/")}
    cls = _learner(meta.get("learner"))
    config = cls.Config(**{k: _decode(v) for k, v in meta["config"].items()})
    obs = meta["observations"]
    declared = (
        obs["n"]
        if obs["kind"] == "count"
        else ([_decode(v) for v in obs["values"]] if obs["kind"] == "declared" else None)
    )
    if seed is None and meta.get("rng") is not None:
        rng = np.random.Generator(getattr(np.random, meta["rng"]["bit_generator"])())
        rng.bit_generator.state = meta["rng"]
    else:
        rng = make_rng(seed)
    agent = cls([_decode(a) for a in meta["actions"]], config, rng, observations=declared)
    if obs["kind"] == "seen":
        for v in obs["values"]:
            agent.index.row(_decode(v))
    rows = int(meta["rows"])
    shape = (rows, agent.n_actions)
    if set(tables) != set(agent.TABLES):
        raise SpecError(
            "AG-12", f"the file's tables do not match {cls.__name__}'s {sorted(agent.TABLES)}", sorted(tables)
        )
    if rows < agent.index.capacity:
        raise SpecError("AG-12", "the file's tables hold fewer rows than its observations", rows)
    agent._grow(rows)
    agent._capacity = rows
    for name, (dtype, _) in agent.TABLES.items():
        saved = tables[name]
        if saved.shape != shape:
            raise SpecError("AG-12", f"table {name} must have shape {shape}", saved.shape)
        cast = saved.astype(dtype)
        if not np.array_equal(cast, saved):
            raise SpecError("AG-12", f"table {name} does not fit the dtype {np.dtype(dtype)} exactly", saved.dtype.str)
        getattr(agent, name)[...] = cast
    changed = getattr(agent, "tables_changed", None)  # a learner with data derived from its tables rebuilds it
    if callable(changed):
        changed()
    return agent
