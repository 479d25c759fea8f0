"""Crafted agent files for :func:`xol.persist.load`, with an oracle and a tally (AG-12a .. AG-12e).

Every example starts from a valid agent file (:func:`bases`: each saveable
learner, each kind of observation space, penalty kinds, every bit generator
of :data:`xol.persist.BIT_GENERATORS`) and applies one *mutation* drawn with
a seeded generator: byte damage (truncation, flipped, zeroed or inserted
bytes), container damage (compressed, duplicated, missing or extra members,
a plain ``.npy``, ``.npy`` headers declaring a huge shape or an odd dtype),
metadata damage (a field deleted, or replaced by a random JSON value at a
random place, deep nesting, huge counts, equal observations, every name of
``numpy.random`` as the bit generator) and table damage (negative ``N``,
``Np > N``, unknown class codes, infinite or negative weights, wrong
shapes and dtypes).  A mutation knows whether the file it makes must be
refused.

An example *fails* if :func:`~xol.persist.load`

- raises anything but a :class:`xol.SpecError` (a *foreign* exception),
- returns an agent from a file that must be refused, or an agent that
  breaks an invariant :func:`violations` checks independently (a *silent
  acceptance*), or
- allocates more than ``MEMORY_FACTOR * size + MEMORY_BASE`` bytes at its
  peak (``tracemalloc``; a *blow-up*).

Run ``python -m tests.reliab.fuzz_agent_files [EXAMPLES]`` for the tally:
outcomes by clause, failures by signature, the largest peak-to-size ratio.
``tests/reliab/test_agent_files.py`` runs ``XOL_FUZZ_EXAMPLES`` examples
(default 300) under ``make test``; for a large run::

    XOL_FUZZ_EXAMPLES=5000 .venv/bin/python -m pytest -q -p no:xdist tests/reliab/test_agent_files.py -k fuzz
    .venv/bin/python -m tests.reliab.fuzz_agent_files 5000
"""

from __future__ import annotations

import io
import json
import math
import sys
import tracemalloc
import warnings
import zipfile
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache

import numpy as np
from numpy.lib import format as npy

import xol
from xol import persist

#: Examples run by the pytest suite; the module docstring says how to run more.
DEFAULT_EXAMPLES = 300

# --- building files --------------------------------------------------------------------------------------


def npy_bytes(array: np.ndarray) -> bytes:
    """``array`` as a ``.npy`` member, as numpy writes it."""
    buf = io.BytesIO()
    npy.write_array(buf, np.asanyarray(array), allow_pickle=False)
    return buf.getvalue()


def npy_header(descr: str, shape: tuple, data: bytes = b"", *, fortran: bool = False, version=(1, 0)) -> bytes:
    """A ``.npy`` member with any header (a shape the data does not fill, any dtype string) and ``data``."""
    buf = io.BytesIO()
    header = {"descr": descr, "fortran_order": fortran, "shape": shape}
    if version == (1, 0):
        npy.write_array_header_1_0(buf, header)
    else:
        npy.write_array_header_2_0(buf, header)
    return buf.getvalue() + data


def zip_bytes(members: list[tuple[str, bytes]], *, compression: int = zipfile.ZIP_STORED) -> bytes:
    """A zip of ``(name, data)`` members, in order (a name may repeat)."""
    buf = io.BytesIO()
    with warnings.catch_warnings(), zipfile.ZipFile(buf, "w", compression=compression) as z:
        warnings.simplefilter("ignore")  # zipfile warns of a repeated name, which is the point
        for name, data in members:
            z.writestr(name, data)
    return buf.getvalue()


def pack(meta: dict, tables: dict[str, np.ndarray]) -> bytes:
    """The agent file of ``meta`` and ``tables``, as :func:`xol.persist.save` lays it out."""
    meta_text = json.dumps(meta)
    members = [("meta.npy", npy_bytes(np.array(meta_text)))]
    members += [(f"table/{k}.npy", npy_bytes(v)) for k, v in tables.items()]
    return zip_bytes(members)


def _drive(agent: xol.Agent, rng: np.random.Generator, steps: int, observations: list) -> None:
    for _ in range(steps):
        agent.act(observations[int(rng.integers(len(observations)))])
        u = rng.random()
        if u < 0.2:
            agent.end_episode("reward")
        elif u < 0.4:
            agent.end_episode("penalty", kind="a" if getattr(agent, "kinds", None) else None)
    agent.reset_episode()


@cache
def bases() -> tuple[tuple[str, dict, dict], ...]:
    """Valid agent files as ``(label, meta, tables)``: every saveable learner, space and generator."""
    out = []
    spaces = {"count": (6, list(range(6))), "declared": (["s", "t", "u"], ["s", "t", "u"]), "seen": (None, None)}
    seen = [(i, "x") for i in range(5)] + [7, "y", None, True, 2.5]
    learners = [xol.ImprovedPARP, xol.PAPS, xol.ProfitSharing, xol.RPM, xol.QLearning, xol.RandomAgent]
    for cls in learners:
        for space, (declared, observations) in spaces.items():
            ag = cls([0, "b", (1, 2)], seed=1, observations=declared)
            _drive(ag, np.random.default_rng(2), 120, observations or seen)
            out.append((f"{cls.__name__}/{space}", *persist.state(ag)))
    kinds = xol.ImprovedPARP(3, xol.ImprovedPARPConfig(kinds=("a", "b"), gamma={"a": 0.5, "b": 0.9}), seed=3)
    _drive(kinds, np.random.default_rng(4), 150, list(range(4)))
    out.append(("ImprovedPARP/kinds", *persist.state(kinds)))
    for name, bit_generator in persist.BIT_GENERATORS.items():
        ag = xol.PAPS(2, seed=np.random.Generator(bit_generator(5)), observations=3)
        _drive(ag, np.random.default_rng(6), 60, list(range(3)))
        out.append((f"PAPS/{name}", *persist.state(ag)))
    out.append(("QLearning/no-rng", *persist.state(xol.QLearning(2, seed=0), rng=False)))
    return tuple(out)


# --- mutations -----------------------------------------------------------------------------------------
#
# A mutation takes the generator and a base (meta, tables) and returns (bytes, must_refuse).


def _copy(meta: dict, tables: dict) -> tuple[dict, dict]:
    return json.loads(json.dumps(meta)), {k: v.copy() for k, v in tables.items()}


def _json_value(rng: np.random.Generator, depth: int = 0):
    """A random JSON value: scalars of every type (huge, negative, NaN-like), lists, objects."""
    kind = int(rng.integers(12 if depth < 3 else 8))
    scalars = [
        None,
        True,
        False,
        0,
        -1,
        10**9,
        2**64,
        -(2**63),
        0.5,
        -0.0,
        1e308,
        float("inf"),
        "",
        "x",
        "PCG64",
        "ImprovedPARP",
        "count",
        "seen",
    ]
    if kind < 8:
        return scalars[int(rng.integers(len(scalars)))]
    if kind < 10:
        return [_json_value(rng, depth + 1) for _ in range(int(rng.integers(4)))]
    keys = ["tuple", "mapping", "kind", "n", "values", "state", "a"]
    return {keys[int(rng.integers(len(keys)))]: _json_value(rng, depth + 1) for _ in range(int(rng.integers(3)))}


def _paths(value, prefix=()) -> list[tuple]:
    """Every path into a JSON value (keys and list indices)."""
    out = [prefix]
    if isinstance(value, dict):
        for k, v in value.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(value, list):
        for i, v in enumerate(value[:6]):
            out += _paths(v, (*prefix, i))
    return out


def _set(doc, path: tuple, value):
    for k in path[:-1]:
        doc = doc[k]
    doc[path[-1]] = value


def m_bytes(rng, meta, tables):
    """Byte damage: truncate, flip, zero or insert bytes of a valid file (may still load)."""
    data = bytearray(pack(meta, tables))
    how = int(rng.integers(5))
    if how == 0:
        return bytes(data[: int(rng.integers(len(data)))]), True
    if how == 1:
        for _ in range(int(rng.integers(1, 9))):
            data[int(rng.integers(len(data)))] ^= 1 << int(rng.integers(8))
    elif how == 2:
        i, k = int(rng.integers(len(data))), int(rng.integers(1, 64))
        data[i : i + k] = bytes(len(data[i : i + k]))
    elif how == 3:
        i = int(rng.integers(len(data)))
        data[i:i] = rng.bytes(int(rng.integers(1, 16)))
    else:
        return rng.bytes(int(rng.integers(0, 200))), True
    return bytes(data), False


def m_container(rng, meta, tables):
    """Container damage: every variant must be refused."""
    members = [("meta.npy", npy_bytes(np.array(json.dumps(meta))))] + [
        (f"table/{k}.npy", npy_bytes(v)) for k, v in tables.items()
    ]
    how = int(rng.integers(10))
    if how == 0:
        return zip_bytes(members, compression=zipfile.ZIP_DEFLATED), True
    if how == 1:
        return zip_bytes([*members, members[int(rng.integers(len(members)))]]), True
    if how == 2 and len(members) > 1:
        del members[int(rng.integers(1, len(members)))]
        return zip_bytes(members), True
    if how == 3:
        return zip_bytes([*members, ("extra.npy", npy_bytes(np.zeros(2)))]), True
    if how == 4:
        return npy_bytes(np.array(json.dumps(meta))), True
    if how == 5:  # a header declaring a huge shape over a few bytes of data
        rows = int(10 ** rng.integers(6, 12))
        i = int(rng.integers(len(members)))
        descr = "<U10" if i == 0 else "<f8"
        shape = () if i == 0 else (rows, len(meta["actions"]))
        if i == 0:
            descr = f"<U{rows}"
        members[i] = (members[i][0], npy_header(descr, shape, b"\0" * 64))
        return zip_bytes(members), True
    if how == 6:  # an odd dtype for a table (or for meta)
        i = int(rng.integers(len(members)))
        descr = ["|O", "<c16", "<U4", "|V8", "<M8[s]", "<f16", "|S4", "[('a', '<i4')]"][int(rng.integers(8))]
        shape = () if i == 0 else (meta["rows"], len(meta["actions"]))
        members[i] = (members[i][0], npy_header(descr, shape, b"\0" * 16))
        return zip_bytes(members), True
    if how == 7:  # a .npy version numpy has but this format does not take
        raw = bytearray(members[0][1])
        raw[6:8] = bytes([int(rng.integers(0, 4)), 0])
        members[0] = (members[0][0], bytes(raw))
        return zip_bytes(members), raw[6] not in (1, 2)
    if how == 8:  # a member renamed
        i = int(rng.integers(len(members)))
        members[i] = (["meta", "table/", "../x.npy", "table/n.npz", "meta.npy/"][int(rng.integers(5))], members[i][1])
        return zip_bytes(members), True
    return b"", True


def m_meta(rng, meta, tables):
    """Metadata damage: a field deleted, or a random value put at a random path (may still load)."""
    meta, tables = _copy(meta, tables)
    how = int(rng.integers(4))
    if how == 0:
        del meta[list(meta)[int(rng.integers(len(meta)))]]
        return pack(meta, tables), True
    if how == 1:  # deep nesting, past MAX_DEPTH (or past Python's recursion limit)
        depth = int(rng.choice([persist.MAX_DEPTH + 2, 5000]))
        text = json.dumps(meta)
        deep = "[" * depth + "]" * depth
        key = ["actions", "config", "observations", "rng"][int(rng.integers(4))]
        text = text.replace(f'"{key}": ', f'"{key}": {deep}, "_{key}": ', 1)
        return zip_bytes([("meta.npy", npy_bytes(np.array(text)))] + _tables(tables)), True
    if how == 2:  # extra field
        meta["extra"] = _json_value(rng)
        return pack(meta, tables), True
    paths = [p for p in _paths(meta) if p]
    _set(meta, paths[int(rng.integers(len(paths)))], _json_value(rng))
    return pack(meta, tables), False


def _tables(tables: dict) -> list[tuple[str, bytes]]:
    return [(f"table/{k}.npy", npy_bytes(v)) for k, v in tables.items()]


def m_counts(rng, meta, tables):
    """Sizes: huge or negative rows and counts, tables left as they are (refused if the learner has tables)."""
    meta, tables = _copy(meta, tables)
    big = int(rng.choice([-1, 10**8, 10**9, 2**40, 2**63]))
    how = int(rng.integers(4))
    if how == 3 and tables and big > 0:  # the headers agree with the huge count; the data is not there
        meta["rows"] = big
        members = [("meta.npy", npy_bytes(np.array(json.dumps(meta))))]
        members += [
            (f"table/{k}.npy", npy_header(v.dtype.str, (big, v.shape[1]), v.tobytes())) for k, v in tables.items()
        ]
        return zip_bytes(members), True
    if how == 0:
        meta["rows"] = big
    elif how == 1:
        meta["observations"] = {"kind": "count", "n": big}
    else:
        meta["rows"] = big
        meta["observations"] = {"kind": "count", "n": big}
    # A learner without tables (RandomAgent) allocates nothing per row: a huge space is an agent like another.
    return pack(meta, tables), bool(tables) or big < 0 or how == 1


def m_observations(rng, meta, tables):
    """Equal observations or actions (``1``, ``1.0``, ``true``; a repeated tuple): refused."""
    meta, tables = _copy(meta, tables)
    pair = [[1, 1.0], [1, True], [0, False], [{"tuple": [1, "a"]}, {"tuple": [1, "a"]}], ["s", "s"]][
        int(rng.integers(5))
    ]
    if int(rng.integers(2)) or meta["observations"]["kind"] == "count":
        meta["actions"][-2:] = pair  # every base has at least two actions: the tables keep their shape
    else:
        meta["observations"]["values"][-2:] = pair  # and at least two observations
    return pack(meta, tables), True


def m_generator(rng, meta, tables):
    """The generator: a name of numpy.random, or a documented one with a state out of its range."""
    meta, tables = _copy(meta, tables)
    if meta["rng"] is None:
        return pack(meta, tables), False
    if int(rng.integers(2)):
        names = sorted(dir(np.random))
        name = names[int(rng.integers(len(names)))]
        must = name != meta["rng"]["bit_generator"]  # another name does not fit this state's schema
        meta["rng"]["bit_generator"] = name
        return pack(meta, tables), must
    paths = [p for p in _paths(meta["rng"]) if p and p != ("bit_generator",)]
    path = paths[int(rng.integers(len(paths)))]
    _set(meta["rng"], path, [-1, 2**128, 5, 625, 0.5, None, [1, 2], {"a": 1}][int(rng.integers(8))])
    return pack(meta, tables), False  # 5 may be in range (uinteger, pos): the oracle checks the result


def m_tables(rng, meta, tables):
    """Table values no learner can hold, or a wrong shape or dtype: refused."""
    meta, tables = _copy(meta, tables)
    if not tables:
        return pack(meta, {"weights": np.zeros((meta["rows"], len(meta["actions"])))}), True
    name = sorted(tables)[int(rng.integers(len(tables)))]
    t = tables[name]
    how = int(rng.integers(4))
    cell = (int(rng.integers(t.shape[0])), int(rng.integers(t.shape[1])))
    if how == 0 and t.dtype.kind == "f":
        t[cell] = [float("inf"), float("nan"), -1.0, 1e305][int(rng.integers(4))]
        if name == "q" and t[cell] in (-1.0,):
            return pack(meta, tables), False
    elif how == 0 and t.dtype.kind in "iu":
        if name == "n":
            t[cell] = -1
        elif name.startswith("n_penalty"):
            t[cell] = tables["n"][cell] + 1 if "n" in tables else -1
        else:
            t[cell] = [3, -1, 100][int(rng.integers(3))]
    elif how == 0:  # bool tables hold any pattern: widen the dtype instead, to a value no bool holds
        t = t.astype(np.int8)
        t[cell] = 2
        tables[name] = t
        meta["tables"][name] = t.dtype.str
    elif how == 1:
        tables[name] = t[: max(t.shape[0] - 1, 0)] if int(rng.integers(2)) else t[:, :-1]
    elif how == 2:
        tables[name] = t.reshape(-1)
    else:
        tables[name] = t.astype(np.complex128)
        meta["tables"][name] = tables[name].dtype.str
    return pack(meta, tables), True


MUTATIONS: dict[str, Callable] = {
    "bytes": m_bytes,
    "container": m_container,
    "meta": m_meta,
    "counts": m_counts,
    "observations": m_observations,
    "generator": m_generator,
    "tables": m_tables,
}


# --- the oracle ----------------------------------------------------------------------------------------


def violations(agent: xol.Agent) -> list[str]:
    """Invariants a loaded agent must meet, checked without :mod:`xol.persist`'s code (AG-12c, AG-12d)."""
    out = []
    rows, m = agent._capacity, agent.n_actions
    if len(set(agent.actions)) != m:
        out.append("equal actions")
    index = agent.index
    if not index._identity and len(index._rows) != len(index._obs):
        out.append("equal observations")
    if index.capacity > rows:
        out.append("fewer rows than observations")
    tables = {name: getattr(agent, name) for name in agent.TABLES}
    for name, t in tables.items():
        if t.shape != (rows, m):
            out.append(f"{name} shape {t.shape}")
            continue
        if t.dtype.kind == "f" and not np.isfinite(t).all():
            out.append(f"{name} not finite")
        if name in ("weights", "weights_minus") and (t < 0).any():
            out.append(f"{name} negative")
        if name == "cls" and not np.isin(t, (0, 1, 2)).all():
            out.append("unknown class")
        if (name == "n" or name.startswith("n_penalty")) and (t < 0).any():
            out.append(f"{name} negative")
    penalties = [t for name, t in tables.items() if name.startswith("n_penalty")]
    if penalties and (sum(p.astype(np.int64) for p in penalties) > tables["n"]).any():
        out.append("Np > N")
    for r in range(min(index.capacity, 20)):
        try:
            policy = agent.policy(index.observation(r))
        except Exception as e:  # a loaded agent must work: even a SpecError here is a silent acceptance
            out.append(f"policy at row {r} raises {type(e).__name__}")
            break
        if any(not (p >= 0) for p in policy.values()) or not math.isclose(math.fsum(policy.values()), 1.0):
            out.append(f"policy at row {r} is not a distribution")
            break
    return out


@dataclass
class Tally:
    """Outcomes of the examples: refusals by clause, loads, failures by signature, the peak memory ratio."""

    outcomes: Counter = field(default_factory=Counter)
    by_mutation: Counter = field(default_factory=Counter)
    failures: Counter = field(default_factory=Counter)
    examples: dict = field(default_factory=dict)
    #: The largest ``peak / (MEMORY_FACTOR * size + MEMORY_BASE)`` seen, and the largest peak in bytes.
    worst_ratio: float = 0.0
    worst_peak: int = 0

    def fail(self, signature: tuple, data: bytes) -> None:
        self.failures[signature] += 1
        self.examples.setdefault(signature, data)


def check(data: bytes, must_refuse: bool, tally: Tally) -> None:
    """Load ``data`` under ``tracemalloc`` and record the outcome (or the failure) in ``tally``."""
    bound = persist.MEMORY_FACTOR * len(data) + persist.MEMORY_BASE
    tracemalloc.start()
    try:
        agent = persist.load(io.BytesIO(data))
        error = None
    except xol.SpecError as e:
        agent, error = None, e
    except BaseException as e:  # a foreign exception, MemoryError and RecursionError included
        tracemalloc.stop()
        tally.fail(("foreign", type(e).__name__, str(e)[:60]), data)
        return
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    tally.worst_ratio = max(tally.worst_ratio, peak / bound)
    tally.worst_peak = max(tally.worst_peak, peak)
    if peak > bound:
        tally.fail(("memory", f"peak {peak} > {bound}"), data)
    if error is not None:
        tally.outcomes[f"refused {error.clause}"] += 1
        return
    tally.outcomes["loaded"] += 1
    if must_refuse:
        tally.fail(("accepted", "a file that must be refused"), data)
    for v in violations(agent):
        tally.fail(("accepted", v), data)


def run(examples: int, tally: Tally | None = None, *, start: int = 0) -> Tally:
    """Run ``examples`` examples (example ``i`` drawn from ``default_rng(i)``) and return the tally."""
    tally = tally or Tally()
    names = list(MUTATIONS)
    files = bases()
    for i in range(start, start + examples):
        rng = np.random.default_rng(i)
        _, meta, tables = files[int(rng.integers(len(files)))]
        name = names[i % len(names)]
        data, must_refuse = MUTATIONS[name](rng, meta, tables)
        tally.by_mutation[name] += 1
        check(data, must_refuse, tally)
    return tally


def main(argv: list[str]) -> int:
    n = int(argv[1]) if len(argv) > 1 else DEFAULT_EXAMPLES
    tally = run(n)
    print(f"{n} crafted agent files from {len(bases())} valid ones")
    print("mutations:", dict(tally.by_mutation))
    for outcome, count in sorted(tally.outcomes.items()):
        print(f"  {outcome}: {count}")
    print(f"largest peak memory: {tally.worst_peak} bytes, {tally.worst_ratio:.4f} of the bound (AG-12a)")
    print(f"failures: {sum(tally.failures.values())} in {len(tally.failures)} signatures")
    for sig, count in tally.failures.most_common():
        print(f"  {count:6d}  {sig}")
    return 1 if tally.failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
