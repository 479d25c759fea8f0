"""Save a learner's learned state to a file and load it back, safely from a stranger's file (AG-12 .. AG-12f).

The format is a numpy ``.npz`` archive (``numpy.savez``: a zip of stored,
uncompressed ``.npy`` members), built on the learners' generic table
mechanism: it holds every table of the agent's ``TABLES`` (each a
``(rows, M)`` array), under ``table/<name>``, and one JSON document under
``meta``::

    {"format": "xol-agent", "version": 1,
     "learner": "ImprovedPARP",            # a class of the registry (xol.LEARNERS)
     "actions": [0, 1, 2, 3],              # the action set, in order
     "config": {"gamma": 0.8, ...},        # every field of the configuration
     "observations": {"kind": "count", "n": 48}
                   | {"kind": "declared", "values": [...]}
                   | {"kind": "seen", "values": [...]},   # rows in order
     "rows": 48,                           # rows of every table
     "tables": {"n": "<i4", ...},          # dtype of each saved table
     "rng": {...} | null}                  # bit_generator.state, or null

Actions, observations and configuration values are encoded as JSON values,
a tuple as ``{"tuple": [...]}`` (so the tuples of ``Tuple`` observation
spaces survive) and a mapping as ``{"mapping": [[key, value], ...]}`` in its
order (Improved PARP's per-kind ``gamma``); only ``None``, booleans,
integers, floats, strings and tuples and mappings of them can be saved, no
deeper than :data:`MAX_DEPTH`, and an action or observation cannot be a
mapping.  The generator state is ``bit_generator.state`` with its arrays
(MT19937's ``key``, Philox's and SFC64's words) as lists of integers.

An agent's ``TABLES`` are its class's, except where its configuration
changes them: Improved PARP with penalty kinds holds ``n_penalty_0``,
``n_penalty_1``, ... (one ``Np`` table per kind, in the order of ``kinds``)
instead of ``n_penalty`` (KIND-6).  The episode under way is not saved: a
loaded agent starts with an empty episode, as after
:meth:`~xol.Agent.reset_episode`.  A table is restored into the dtype that
the learner's ``TABLES`` names *now*, so a file stays loadable when a
table's dtype changes, as long as every value survives the cast exactly; a
learner whose learned state is not all in ``TABLES`` (PARP, with its
transition store) is refused rather than saved in part.

:func:`load` is safe on a file from a stranger (AG-12a): it reads the zip
directory and every member's ``.npy`` header first, checks the metadata
against the schema above and every size against the file's own size before
anything is allocated, checks the tables' invariants, and names no code
but the learner classes of the registry and the bit generators of
:data:`BIT_GENERATORS`; every refusal is an :class:`AgentFileError` (a
:class:`~xol.SpecError`) citing its clause and naming the field.  A file
that passes holds a well-formed agent, which is all it promises: the agent
may still have been trained to do anything.  :func:`save` to a path is
atomic (AG-12f).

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
import os
import sys
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import fields
from types import MappingProxyType
from typing import IO, Any

import numpy as np

from .agent import Agent, make_rng
from .agent_file import AgentFileError, Member, array, members, read_bytes, replace
from .errors import SpecError
from .registry import LEARNERS
from .tables import IRRATIONAL, RATIONAL, UNCLASSIFIED

__all__ = [
    "save",
    "load",
    "state",
    "AgentFileError",
    "FORMAT",
    "VERSION",
    "BIT_GENERATORS",
    "MAX_DEPTH",
    "MAX_COLLISIONS",
    "TABLE_MAGNITUDE",
    "MEMORY_FACTOR",
    "MEMORY_BASE",
]

#: The ``format`` field of an agent file's ``meta`` document (AG-12).
FORMAT = "xol-agent"
#: The agent file version written, and the only one :func:`load` accepts (AG-12).
VERSION = 1

#: The bit generators an agent file may name, and the only ones :func:`load` looks up (AG-12e).
BIT_GENERATORS: Mapping[str, type[np.random.BitGenerator]] = MappingProxyType(
    {
        "PCG64": np.random.PCG64,
        "PCG64DXSM": np.random.PCG64DXSM,
        "MT19937": np.random.MT19937,
        "Philox": np.random.Philox,
        "SFC64": np.random.SFC64,
    }
)

# Looked up once, here: load calls no attribute of numpy.random at run time (AG-12a).
_GENERATOR = np.random.Generator
_PROBE_BITS = np.random.PCG64

#: The deepest nesting of tuples and mappings in an action, observation or configuration value (AG-12c).
MAX_DEPTH = 32
#: The most actions or observations of one file that may share one ``hash`` (AG-12c): more is a crafted
#: file whose dict would take quadratic time to build.
MAX_COLLISIONS = 64
#: The largest magnitude of a weight or Q-value in a loaded table (AG-12d): far above what AG-9a's
#: bounded credits reach, and low enough that a sum over a state's actions stays finite.
TABLE_MAGNITUDE = 1e300
#: :func:`load` allocates at most ``MEMORY_FACTOR * size + MEMORY_BASE`` bytes for a file of ``size``
#: bytes (AG-12a); the fuzz suite measures the peak against this bound.
MEMORY_FACTOR = 64
#: The constant part of that bound, in bytes: the tables of an empty agent and the container's index (AG-12a).
MEMORY_BASE = 32 * 2**20

_META_KEYS = ("format", "version", "learner", "actions", "config", "observations", "rows", "tables", "rng")


# --- values: JSON encoding of actions, observations and configuration (AG-12, AG-12c) --------------------


def _encode(value: Any, *, hashable: bool = False, depth: int = 0) -> Any:
    if depth > MAX_DEPTH:
        raise SpecError("AG-12c", f"a value nested deeper than {MAX_DEPTH} cannot be saved", value)
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, float):
        return value
    if isinstance(value, tuple):
        return {"tuple": [_encode(v, hashable=hashable, depth=depth + 1) for v in value]}
    if isinstance(value, Mapping) and not hashable:
        return {
            "mapping": [
                [_encode(k, hashable=True, depth=depth + 1), _encode(v, depth=depth + 1)] for k, v in value.items()
            ]
        }
    raise SpecError(
        "AG-12",
        "only None, booleans, numbers, strings, and tuples (and, in a configuration, mappings) of them, can be saved",
        value,
    )


def _decode(value: Any, field: str, *, hashable: bool = False, depth: int = 0) -> Any:
    """The value that :func:`_encode` encoded as ``value``; anything else is refused (AG-12c)."""
    if depth > MAX_DEPTH:
        raise AgentFileError("AG-12c", field, f"values must not nest deeper than {MAX_DEPTH}", has_value=False)
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        if hashable and value != value:
            raise AgentFileError("AG-12c", field, "an action or observation must not be NaN (RULE-2)", value)
        return value
    if isinstance(value, dict) and len(value) == 1:
        if isinstance(value.get("tuple"), list):
            return tuple(_decode(v, field, hashable=hashable, depth=depth + 1) for v in value["tuple"])
        pairs = value.get("mapping")
        if not hashable and isinstance(pairs, list) and all(isinstance(p, list) and len(p) == 2 for p in pairs):
            keys = _unique([_decode(k, field, hashable=True, depth=depth + 1) for k, _ in pairs], field)
            return dict(zip(keys, (_decode(v, field, depth=depth + 1) for _, v in pairs)))
    raise AgentFileError(
        "AG-12c",
        field,
        "a value must be null, a boolean, a number, a string, {'tuple': [...]}"
        + ("" if hashable else " or {'mapping': [[key, value], ...]}"),
        value,
    )


def _unique(values: list, field: str) -> list:
    """``values`` if no two are equal as dict keys (``1``, ``1.0`` and ``true`` are), else refuse (AG-12c).

    Values that share a ``hash`` more than :data:`MAX_COLLISIONS` times are refused before any dict is
    built: they would make building it quadratic.
    """
    counts = Counter(hash(v) for v in values)  # decoded JSON values: hashing them cannot fail
    if counts and max(counts.values()) > MAX_COLLISIONS:
        raise AgentFileError("AG-12c", field, f"more than {MAX_COLLISIONS} values share one hash", has_value=False)
    seen: dict = {}
    for i, v in enumerate(values):
        if v in seen:
            raise AgentFileError("AG-12c", field, f"entries {seen[v]} and {i} are the same key", v)
        seen[v] = i
    return values


# --- saving (AG-12, AG-12e, AG-12f) ---------------------------------------------------------------------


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


def _rng_state(rng: np.random.Generator) -> dict:
    """The generator's ``bit_generator.state`` as JSON values, arrays as lists (AG-12e)."""
    bg = rng.bit_generator
    name = type(bg).__name__
    if BIT_GENERATORS.get(name) is not type(bg):
        raise SpecError("AG-12e", f"only the bit generators {sorted(BIT_GENERATORS)} can be saved", type(bg))

    def plain(v: Any) -> Any:
        if isinstance(v, dict):
            return {k: plain(x) for k, x in v.items()}
        return v.tolist() if isinstance(v, np.ndarray) else v

    return plain(bg.state)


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
            "values": [_encode(index.observation(r), hashable=True) for r in range(index.capacity)],
        }
    tables = {name: np.asarray(getattr(agent, name)) for name in names}
    meta = {
        "format": FORMAT,
        "version": VERSION,
        "learner": type(agent).__name__,
        "actions": [_encode(a, hashable=True) for a in agent.actions],
        "config": {f.name: _encode(getattr(agent.config, f.name)) for f in fields(agent.config)},
        "observations": observations,
        "rows": int(agent._capacity),
        "tables": {name: t.dtype.str for name, t in tables.items()},
        "rng": _rng_state(agent.rng) if rng else None,
    }
    return meta, tables


def save(agent: Agent, file: str | os.PathLike | IO[bytes], *, rng: bool = True) -> None:
    """Write ``agent``'s learned state to ``file`` (a path or a binary file), AG-12.

    A path is used exactly as given (no ``.npz`` is appended) and replaced
    atomically (AG-12f): the file is written to a temporary file beside it,
    flushed to disk and renamed over it, so the path holds the old file or
    the whole new one at every moment, even if the process is killed.  A
    binary file object is written at its position, and is not atomic.

    Parameters
    ----------
    agent : xol.Agent
    file : str, os.PathLike or binary file
    rng : bool
        Also save the state of the agent's generator (default), so that the
        loaded agent draws the same actions from there on (AG-12e).

    Raises
    ------
    SpecError
        AG-12 for a learner with learned state outside ``TABLES`` or a value
        that cannot be encoded, AG-12c for one nested too deep, AG-12e for a
        generator outside :data:`BIT_GENERATORS`.
    OSError
        If the file cannot be written; the old file at the path is kept.
    """
    meta, tables = state(agent, rng=rng)
    arrays = {"meta": np.array(json.dumps(meta)), **{f"table/{k}": v for k, v in tables.items()}}

    def write(f: IO[bytes]) -> None:
        # numpy's stubs let mypy match the ** of arrays against savez's allow_pickle: bool keyword.
        np.savez(f, **arrays)  # type: ignore[arg-type]

    if isinstance(file, (str, os.PathLike)):
        replace(os.fspath(file), write)
    else:
        write(file)


def _meta(members: dict[str, Member]) -> dict:
    """The ``meta`` document: a JSON object in a 0-d unicode array (AG-12c)."""
    if "meta" not in members:
        raise AgentFileError("AG-12c", "meta", "not an xol agent file (no meta)", has_value=False)
    dtype, shape = members["meta"].dtype, members["meta"].shape
    if dtype.kind != "U" or shape != ():
        raise AgentFileError("AG-12c", "meta", "must be a 0-d unicode string array", (dtype.str, shape))
    raw = array(members["meta"], "meta").tobytes()
    order = {"<": "little", ">": "big"}.get(dtype.byteorder, sys.byteorder)
    try:
        text = raw.decode(f"utf-32-{'le' if order == 'little' else 'be'}").rstrip("\x00")
        meta = json.loads(text)
    except (ValueError, RecursionError) as e:  # UnicodeDecodeError and JSONDecodeError are ValueErrors
        raise AgentFileError("AG-12c", "meta", f"not a JSON document ({type(e).__name__})", has_value=False) from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise AgentFileError(
            "AG-12", "meta.format", "not an xol agent file", meta.get("format") if isinstance(meta, dict) else meta
        )
    if type(meta.get("version")) is not int or meta["version"] != VERSION:
        raise AgentFileError(
            "AG-12", "meta.version", f"unsupported agent file version (this is version {VERSION})", meta.get("version")
        )
    if set(meta) != set(_META_KEYS):
        raise AgentFileError("AG-12c", "meta", f"the fields must be exactly {list(_META_KEYS)}", sorted(meta))
    return meta


# --- the schema of meta (AG-12c) and the generator (AG-12e) ---------------------------------------------


def _whole(value: Any, field: str, low: int, high: int | None = None) -> int:
    if type(value) is not int or value < low or (high is not None and value > high):
        bound = f"in [{low}, {high}]" if high is not None else f">= {low}"
        raise AgentFileError("AG-12c", field, f"must be a whole number {bound}", value)
    return value


def _learner(name: Any) -> type[Agent]:
    classes = {e.cls.__name__: e.cls for e in LEARNERS.values()}
    if not isinstance(name, str) or name not in classes:
        raise AgentFileError(
            "AG-12c", "meta.learner", f"the file names no learner of the registry {sorted(classes)}", name
        )
    return classes[name]


def _config(cls: type[Agent], saved: Any) -> Any:
    if not isinstance(saved, dict):
        raise AgentFileError("AG-12c", "meta.config", "must be a JSON object", saved)
    names = {f.name for f in fields(cls.Config) if f.init}
    unknown = sorted(set(saved) - names)
    if unknown:  # a field the file leaves out takes its default (a file older than the field)
        raise AgentFileError("AG-12c", "meta.config", f"fields unknown to {cls.Config.__name__}", unknown)
    values = {k: _decode(v, f"meta.config.{k}") for k, v in saved.items()}
    try:
        return cls.Config(**values)
    except SpecError as e:
        raise AgentFileError(
            "AG-12c", "meta.config", f"refused by {cls.Config.__name__} ({e})", has_value=False
        ) from None


def _observations(saved: Any) -> tuple[str, Any]:
    """``(kind, declared)``: ``declared`` is what the learner's ``observations`` takes, or the seen values."""
    if not isinstance(saved, dict) or saved.get("kind") not in ("count", "declared", "seen"):
        raise AgentFileError(
            "AG-12c", "meta.observations", "must be {'kind': 'count' | 'declared' | 'seen', ...}", saved
        )
    kind = saved["kind"]
    key = "n" if kind == "count" else "values"
    if set(saved) != {"kind", key}:
        raise AgentFileError("AG-12c", "meta.observations", f"the fields must be 'kind' and {key!r}", sorted(saved))
    if kind == "count":
        return kind, _whole(saved["n"], "meta.observations.n", 1)
    values = saved["values"]
    if not isinstance(values, list) or (kind == "declared" and not values):
        raise AgentFileError("AG-12c", "meta.observations.values", "must be a list (not empty if declared)", values)
    return kind, _unique(
        [_decode(v, "meta.observations.values", hashable=True) for v in values], "meta.observations.values"
    )


def _actions(saved: Any) -> list:
    if not isinstance(saved, list) or not saved:
        raise AgentFileError("AG-12c", "meta.actions", "must be a non-empty list", saved)
    return _unique([_decode(a, "meta.actions", hashable=True) for a in saved], "meta.actions")


#: The schema of each bit generator's state (AG-12e): a dict of fields, a leaf ``(low, high)`` an integer
#: in that range, ``(dtype, length)`` an array of that many integers of the dtype.
_U32, _U64, _U128, _BIT = (0, 2**32 - 1), (0, 2**64 - 1), (0, 2**128 - 1), (0, 1)
_PCG = {"state": {"state": _U128, "inc": _U128}, "has_uint32": _BIT, "uinteger": _U32}
_RNG_SCHEMA: dict[str, dict] = {
    "PCG64": _PCG,
    "PCG64DXSM": _PCG,
    "MT19937": {"state": {"key": (np.uint32, 624), "pos": (0, 624)}},
    "Philox": {
        "state": {"counter": (np.uint64, 4), "key": (np.uint64, 2)},
        "buffer": (np.uint64, 4),
        "buffer_pos": (0, 4),
        "has_uint32": _BIT,
        "uinteger": _U32,
    },
    "SFC64": {"state": {"state": (np.uint64, 4)}, "has_uint32": _BIT, "uinteger": _U32},
}


def _checked_state(saved: Any, schema: dict, field: str) -> dict:
    if not isinstance(saved, dict) or set(saved) != set(schema):
        raise AgentFileError("AG-12e", field, f"the fields must be exactly {sorted(schema)}", saved)
    out: dict[str, Any] = {}
    for key, leaf in schema.items():
        v, where = saved[key], f"{field}.{key}"
        if isinstance(leaf, dict):
            out[key] = _checked_state(v, leaf, where)
        elif isinstance(leaf[0], type):  # (dtype, length)
            dtype, length = leaf
            top = int(np.iinfo(dtype).max)
            if not (isinstance(v, list) and len(v) == length and all(type(x) is int and 0 <= x <= top for x in v)):
                raise AgentFileError("AG-12e", where, f"must be a list of {length} whole numbers in [0, {top}]", v)
            out[key] = np.array(v, dtype=dtype)
        else:
            low, high = leaf
            if type(v) is not int or not low <= v <= high:
                raise AgentFileError("AG-12e", where, f"must be a whole number in [{low}, {high}]", v)
            out[key] = v
    return out


def _generator(saved: Any) -> np.random.Generator | None:
    """The generator of the saved state, looked up in :data:`BIT_GENERATORS` only (AG-12e); None for null."""
    if saved is None:
        return None
    name = saved.get("bit_generator") if isinstance(saved, dict) else None
    if not isinstance(name, str) or name not in BIT_GENERATORS:
        raise AgentFileError("AG-12e", "meta.rng.bit_generator", f"must be one of {sorted(BIT_GENERATORS)}", name)
    fields_ = {k: v for k, v in saved.items() if k != "bit_generator"}
    state_ = {"bit_generator": name, **_checked_state(fields_, _RNG_SCHEMA[name], "meta.rng")}
    if name.startswith("PCG64") and state_["state"]["inc"] % 2 == 0:
        raise AgentFileError("AG-12e", "meta.rng.state.inc", "a PCG increment is odd", state_["state"]["inc"])
    if name == "MT19937" and not (state_["state"]["key"][1:].any() or state_["state"]["key"][0] >> 31):
        raise AgentFileError("AG-12e", "meta.rng.state.key", "an MT19937 state must not be all zero", has_value=False)
    bg = BIT_GENERATORS[name](0)
    bg.state = state_
    return _GENERATOR(bg)


# --- the tables (AG-12d) ----------------------------------------------------------------------------------


def _nonnegative(table: np.ndarray) -> tuple[str, np.ndarray]:
    """Weights are sums of positive credits on a non-negative initial weight (PS-1, PSL-1, PAPS-2)."""
    return f"must be finite, >= 0 and <= {TABLE_MAGNITUDE:g}", np.isfinite(table) & (table >= 0) & (
        table <= TABLE_MAGNITUDE
    )


def _finite(table: np.ndarray) -> tuple[str, np.ndarray]:
    """Q-values, and any float table of a learner: finite (AG-9a keeps them far below the bound)."""
    return f"must be finite with magnitude <= {TABLE_MAGNITUDE:g}", np.isfinite(table) & (
        np.abs(table) <= TABLE_MAGNITUDE
    )


def _count(table: np.ndarray) -> tuple[str, np.ndarray]:
    """``N`` and ``Np`` count selections (PL-5, PL-6)."""
    return "a count must be >= 0 (PL-2)", table >= 0


def _classes(table: np.ndarray) -> tuple[str, np.ndarray]:
    """A rule's class is one of :mod:`xol.tables`' codes (RAT-4)."""
    return f"a class must be one of {UNCLASSIFIED}, {IRRATIONAL}, {RATIONAL} (RAT-4)", np.isin(
        table, (UNCLASSIFIED, IRRATIONAL, RATIONAL)
    )


#: What each table of the learners may hold (AG-12d), by table name (``n_penalty_<j>``, a kind's ``Np``,
#: as ``n_penalty``); a table not named here (a registered learner's own) gets the cast check, and
#: :func:`_finite` if it holds floats.  Across tables: ``Np <= N`` (summed over the kinds), PL-2.
TABLE_CHECKS: Mapping[str, Callable[[np.ndarray], tuple[str, np.ndarray]]] = MappingProxyType(
    {
        "weights": _nonnegative,
        "weights_minus": _nonnegative,
        "q": _finite,
        "n": _count,
        "n_penalty": _count,
        "cls": _classes,
    }
)


def _cast(name: str, saved: np.ndarray, dtype: Any) -> np.ndarray:
    """``saved`` in the learner's dtype, if every value survives the cast exactly (AG-12d)."""
    target = np.dtype(dtype)
    where = f"table/{name}"
    if saved.dtype.kind not in "biuf" or saved.dtype.itemsize > 8:
        raise AgentFileError("AG-12d", where, "a table must hold booleans, integers or floats", saved.dtype.str)
    if target.kind in "biu" and saved.size:
        low, high = (0, 1) if target.kind == "b" else (int(np.iinfo(target).min), int(np.iinfo(target).max))
        if saved.dtype.kind == "f" and not np.isfinite(saved).all():
            raise AgentFileError("AG-12d", where, f"does not fit the dtype {target} exactly", saved.dtype.str)
        if saved.min() < low or saved.max() > high:
            raise AgentFileError("AG-12d", where, f"values outside [{low}, {high}] do not fit the dtype {target}")
    with np.errstate(all="ignore"):
        cast = saved.astype(target)
        back = cast.astype(saved.dtype)
    if not (np.array_equal(cast, saved, equal_nan=True) and np.array_equal(back, saved, equal_nan=True)):
        raise AgentFileError("AG-12d", where, f"does not fit the dtype {target} exactly", saved.dtype.str)
    return cast


def _check_tables(tables: dict[str, np.ndarray], observation: Callable[[int], Any]) -> None:
    """Every table's values (:data:`TABLE_CHECKS`), then ``Np <= N`` (PL-2) (AG-12d)."""

    def refuse(name: str, message: str, ok: np.ndarray, value: np.ndarray) -> None:
        row, ai = (int(i) for i in np.argwhere(~ok)[0])
        raise AgentFileError(
            "AG-12d", f"table/{name}", f"{message}; at row {row} ({observation(row)!r}), action {ai}", value[row, ai]
        )

    penalties = [k for k in tables if k == "n_penalty" or k.startswith("n_penalty_")]
    for name, table in tables.items():
        check = TABLE_CHECKS.get("n_penalty" if name in penalties else name)
        if check is None and table.dtype.kind == "f":
            check = _finite
        if check is not None:
            message, ok = check(table)
            if not ok.all():
                refuse(name, message, ok, table)
    if penalties and "n" in tables:
        total = np.zeros(tables["n"].shape, dtype=np.int64)
        for k in penalties:
            total += tables[k]
        ok = total <= tables["n"]
        if not ok.all():
            refuse(penalties[0], "Np must be <= N (PL-2; with kinds, summed over the kinds)", ok, total)


# --- loading (AG-12 .. AG-12e) ----------------------------------------------------------------------------


def load(file: str | os.PathLike | IO[bytes], *, seed: Any = None) -> Agent:
    """The agent that :func:`save` wrote to ``file`` (AG-12), safe on a file from a stranger (AG-12a).

    Parameters
    ----------
    file : str, os.PathLike or binary file
        A path, used exactly as given, or a binary file read from its
        position to its end.
    seed : None, int or numpy.random.Generator
        The loaded agent's generator: if None, the saved generator state
        (or a fresh unseeded generator if none was saved); else
        ``make_rng(seed)`` (AG-7).  The saved state is checked either way.

    Returns
    -------
    xol.Agent
        An agent of the saved class whose tables equal the saved ones.

    Raises
    ------
    AgentFileError
        A :class:`~xol.SpecError`, for every file that is refused: AG-12
        another format or version, or tables that are not the learner's;
        AG-12b not a readable file, a damaged zip
        or ``.npy`` member, a size that does not match; AG-12c metadata that
        does not fit the schema (an unknown learner, configuration field or
        observation kind, a refused configuration, equal observations, too
        few rows); AG-12d a table of the wrong shape or dtype, or a
        value no learner can hold (``Np > N``, a negative or infinite
        weight, an unknown class); AG-12e a generator outside
        :data:`BIT_GENERATORS` or a state outside its schema.
    ConfigError
        AG-7 for a bad ``seed``.

    Notes
    -----
    Nothing is allocated in proportion to a size the file declares before
    that size is checked against the bytes the file holds, so the peak
    memory is at most ``MEMORY_FACTOR * size + MEMORY_BASE`` bytes for a
    file of ``size`` bytes (AG-12a).
    """
    found = members(read_bytes(file))
    meta = _meta(found)
    cls = _learner(meta["learner"])
    actions = _actions(meta["actions"])
    config = _config(cls, meta["config"])
    kind, declared = _observations(meta["observations"])
    rows = _whole(meta["rows"], "meta.rows", 0)
    held = declared if kind == "count" else len(declared)
    if rows < held:
        raise AgentFileError("AG-12c", "meta.rows", f"fewer rows than the {held} observations held", rows)
    saved_rng = _generator(meta["rng"])
    rng = saved_rng if seed is None and saved_rng is not None else make_rng(seed)

    def built(acts: list, observations: Any, generator: np.random.Generator) -> Agent:
        try:
            return cls(acts, config, generator, observations=observations)
        except SpecError as e:
            raise AgentFileError(
                "AG-12c", "meta", f"{cls.__name__} refuses the saved agent ({e})", has_value=False
            ) from None

    # A probe of one action and no observations: the tables the saved configuration builds, and the rows an
    # agent starts with, at a cost that does not grow with the action set (nothing else is allocated yet).
    probe = built(actions[:1], None, _GENERATOR(_PROBE_BITS(0)))
    try:
        _table_names(probe)
    except SpecError as e:
        raise AgentFileError("AG-12c", "meta.learner", str(e), has_value=False) from None
    expected = probe.TABLES
    if kind == "seen" and rows < probe._capacity:
        raise AgentFileError("AG-12c", "meta.rows", f"an agent starts with {probe._capacity} rows", rows)
    saved = {name[len("table/") :]: m for name, m in found.items() if name != "meta"}
    if set(saved) != set(expected):
        raise AgentFileError(
            "AG-12", "tables", f"the file's tables do not match {cls.__name__}'s {sorted(expected)}", sorted(saved)
        )
    described = meta["tables"]
    if not isinstance(described, dict) or described != {name: m.dtype.str for name, m in saved.items()}:
        raise AgentFileError("AG-12c", "meta.tables", "must give each table's dtype as its member has it", described)
    shape = (rows, len(actions))
    for name, member in saved.items():
        if member.shape != shape:
            raise AgentFileError("AG-12d", f"table/{name}", f"must have shape {shape}", member.shape)
    # Every table's shape is (rows, M) and its data is in the file: rows * M is now bounded by the file's size.
    tables = {name: _cast(name, array(saved[name], f"table/{name}"), expected[name][0]) for name in expected}
    _check_tables(tables, (lambda r: r) if kind == "count" else (lambda r: declared[r] if r < len(declared) else None))

    agent = built(actions, declared if kind != "seen" else None, rng)
    if kind == "seen":
        for v in declared:
            agent.index.row(v)
    agent._grow(rows)
    agent._capacity = rows
    for name, table in tables.items():
        getattr(agent, name)[...] = table
    agent.tables_changed()  # a learner with data derived from its tables rebuilds it
    return agent
