"""Agent files from a stranger: load refuses every bad one with a SpecError, in bounded memory; save is atomic.

Clauses AG-12a (the promise to untrusted files), AG-12b (the container),
AG-12c (the metadata's schema), AG-12d (the tables' invariants), AG-12e (the
bit generators) and AG-12f (atomic save).  The fuzz suite
(:mod:`tests.reliab.fuzz_agent_files`) runs ``XOL_FUZZ_EXAMPLES`` crafted
files (default 300) in ``make test``; for a large run::

    XOL_FUZZ_EXAMPLES=5000 .venv/bin/python -m pytest -q -p no:xdist tests/reliab/test_agent_files.py -k fuzz
"""

from __future__ import annotations

import io
import json
import os
import pickle
import signal
import stat
import subprocess
import sys
import textwrap
import time
import tracemalloc
import zipfile

import numpy as np
import pytest

import xol
from xol import persist
from xol.persist import AgentFileError

from . import fuzz_agent_files as fuzz
from .fuzz_agent_files import npy_bytes, npy_header, pack, zip_bytes


def _agent(cls=xol.ImprovedPARP, actions=3, observations=None, seed=0, steps=200, **config):
    ag = cls(actions, cls.Config(**config), seed=seed, observations=observations)
    obs = list(range(observations)) if isinstance(observations, int) else observations or ["x", "y", ("z", 1)]
    fuzz._drive(ag, np.random.default_rng(seed + 1 if isinstance(seed, int) else 1), steps, obs)
    return ag


def _parts(ag=None, **kw):
    meta, tables = persist.state(ag if ag is not None else _agent(**kw))
    return json.loads(json.dumps(meta)), {k: v.copy() for k, v in tables.items()}


def _load(data: bytes, **kw):
    return persist.load(io.BytesIO(data), **kw)


def _refused(data: bytes, clause: str, field: str | None = None) -> AgentFileError:
    with pytest.raises(AgentFileError) as info:
        _load(data)
    assert info.value.clause == clause, str(info.value)
    if field is not None:
        assert info.value.field == field, str(info.value)
    return info.value


def _same(a: xol.Agent, b: xol.Agent) -> None:
    assert type(a) is type(b) and a.actions == b.actions and a.config == b.config
    for name in a.TABLES:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and np.array_equal(x, y), name


# --- AG-12a: the promise to a file from a stranger ---------------------------------------------------------


def _recording(name: str, attribute, calls: list):
    """``attribute`` replaced by a recorder of calls: a function by a function, a class by a subclass."""

    def record(*args, **kwargs):
        calls.append(name)
        raise AssertionError(f"numpy.random.{name} was called")

    if isinstance(attribute, type):
        if name == "Generator":  # xol's own isinstance checks read it; xol.persist holds its own reference
            return attribute
        try:
            return type(name, (attribute,), {"__new__": staticmethod(record), "__init__": record})
        except TypeError:  # a class that cannot be subclassed: a function standing in for it
            return record
    return record if callable(attribute) else attribute


def _loads_only_if_documented(name: str, data: bytes) -> None:
    """The file (a PCG64 state) loads only under a name of the table whose state fits (PCG64, PCG64DXSM)."""
    try:
        back = _load(data)
    except AgentFileError as e:
        assert e.clause == "AG-12e" and e.field.startswith("meta.rng"), str(e)
        assert name not in ("PCG64", "PCG64DXSM")
    else:
        assert type(back.rng.bit_generator) is persist.BIT_GENERATORS[name]


@pytest.mark.spec("AG-12a", "AG-12e")
def test_no_attribute_of_numpy_random_named_by_a_file_is_called(tmp_path, monkeypatch):
    # numpy.random.test would run numpy's test suite here, importing this conftest.py (arbitrary code);
    # numpy.random.seed would reset the global generator.  Every name of numpy.random is tried as the
    # file's bit generator, first with every attribute replaced by a recorder, then with numpy as it is.
    (tmp_path / "conftest.py").write_text("open('imported', 'w').close()\n")
    monkeypatch.chdir(tmp_path)
    meta, tables = _parts()
    names = sorted(dir(np.random))
    assert {"test", "seed", "default_rng", "PCG64"} <= set(names)
    files = {}
    for name in names:
        meta["rng"]["bit_generator"] = name
        files[name] = pack(meta, tables)
    calls: list[str] = []
    global_state = np.random.get_state()
    with monkeypatch.context() as m:
        for name in names:
            m.setattr(np.random, name, _recording(name, getattr(np.random, name), calls))
        for name in names:
            _loads_only_if_documented(name, files[name])
    assert calls == []
    for name in names:
        _loads_only_if_documented(name, files[name])
    after = np.random.get_state()
    assert after[0] == global_state[0] and np.array_equal(after[1], global_state[1]) and after[2:] == global_state[2:]
    assert not (tmp_path / "imported").exists()


@pytest.mark.spec("AG-12a")
def test_every_refusal_is_an_agent_file_error_that_pickles():
    err = _refused(b"", "AG-12b", "zip")
    assert isinstance(err, xol.SpecError) and isinstance(err, ValueError)
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is AgentFileError and str(back) == str(err) and back.field == "zip" and back.clause == "AG-12b"


_HUGE = textwrap.dedent(
    """
    import io, json, resource, sys
    import numpy as np
    import xol
    from xol import persist
    from tests.reliab.fuzz_agent_files import npy_bytes, npy_header, zip_bytes

    ag = xol.ImprovedPARP(4, seed=0, observations=3)
    meta, tables = persist.state(ag)
    files = {}
    for rows in (10**8, 10**9, 2**40):
        m = dict(meta, rows=rows, observations={"kind": "count", "n": rows})
        members = [("meta.npy", npy_bytes(np.array(json.dumps(m))))]
        members += [(f"table/{k}.npy", npy_header(v.dtype.str, (rows, 4), v.tobytes())) for k, v in tables.items()]
        files[f"rows={rows}"] = zip_bytes(members)
        files[f"count={rows}"] = zip_bytes([("meta.npy", npy_bytes(np.array(json.dumps(m))))]
            + [(f"table/{k}.npy", npy_bytes(v)) for k, v in tables.items()])
        files[f"meta=U{rows}"] = zip_bytes([("meta.npy", npy_header(f"<U{rows}", (), b"{}"))])
    size = int(open("/proc/self/status").read().split("VmSize:")[1].split()[0]) * 1024
    resource.setrlimit(resource.RLIMIT_AS, (size + 400 * 2**20, resource.RLIM_INFINITY))
    for label, data in files.items():
        assert len(data) < 8192, (label, len(data))
        try:
            persist.load(io.BytesIO(data))
        except xol.SpecError as e:
            print(label, e.clause)
        else:
            print(label, "LOADED")
    """
)


@pytest.mark.spec("AG-12a", "AG-12b")
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS and /proc/self/status are Linux's")
def test_a_tiny_file_cannot_demand_gigabytes():
    # A 4 KB file declaring 10^8 .. 2^40 rows, under an address-space limit of 400 MB above the interpreter's:
    # each is refused with a SpecError, never a MemoryError.
    out = subprocess.run(
        [sys.executable, "-c", _HUGE], capture_output=True, text=True, timeout=120, cwd=os.getcwd(), check=False
    )
    assert out.returncode == 0, out.stderr[-2000:]
    lines = dict(line.split() for line in out.stdout.splitlines())
    assert len(lines) == 9 and set(lines.values()) <= {"AG-12b", "AG-12c", "AG-12d"}, lines


@pytest.mark.spec("AG-12a")
def test_peak_memory_is_proportional_to_the_file():
    # The largest legitimate files for their size: many seen tuple observations (JSON), and wide tables.
    seen = xol.PAPS(3, seed=0)
    for i in range(20_000):
        seen.take((i, "s"), i % 3)
    seen.reset_episode()
    wide = _agent(xol.ImprovedPARP, 8, observations=20_000, steps=2000, kinds=("a", "b", "c"), gamma=0.5)
    for ag in (seen, wide):
        buf = io.BytesIO()
        persist.save(ag, buf)
        size = len(buf.getvalue())
        tracemalloc.start()
        back = persist.load(io.BytesIO(buf.getvalue()))
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        _same(ag, back)
        assert peak <= persist.MEMORY_FACTOR * size + persist.MEMORY_BASE
        assert peak <= 16 * size, (peak, size)  # the bound is not loose by orders of magnitude


def _examples() -> int:
    return int(os.environ.get("XOL_FUZZ_EXAMPLES", fuzz.DEFAULT_EXAMPLES))


@pytest.mark.spec("AG-12a", "AG-12b", "AG-12c", "AG-12d", "AG-12e")
def test_fuzz_crafted_agent_files():
    tally = fuzz.run(_examples())
    summary = f"{dict(tally.outcomes)}; peak {tally.worst_peak} B, {tally.worst_ratio:.4f} of the bound"
    print(summary)
    assert not tally.failures, f"{tally.failures.most_common(5)}; {summary}"
    assert sum(tally.outcomes.values()) == _examples()
    assert {"refused AG-12b", "refused AG-12c", "refused AG-12d", "refused AG-12e"} <= set(tally.outcomes)


# --- AG-12b: the container ----------------------------------------------------------------------------------


@pytest.mark.spec("AG-12b")
def test_damaged_files_are_refused_by_the_container():
    meta, tables = _parts()
    good = pack(meta, tables)
    _refused(b"", "AG-12b", "zip")
    for cut in range(1, len(good), max(1, len(good) // 40)):
        with pytest.raises(AgentFileError):
            _load(good[:cut])
    # CRC damage in a table's data: the bytes of the last table member's data.
    z = zipfile.ZipFile(io.BytesIO(good))
    info = z.getinfo("table/cls.npy")
    damaged = bytearray(good)
    damaged[info.header_offset + 30 + len(info.filename) + info.file_size - 1] ^= 0x01
    err = _refused(bytes(damaged), "AG-12b", "table/cls")
    assert "CRC" in str(err) or "damaged" in str(err)
    _refused(npy_bytes(np.zeros((3, 3))), "AG-12b", "zip")  # a plain .npy
    members = [("meta.npy", npy_bytes(np.array(json.dumps(meta))))]
    members += [(f"table/{k}.npy", npy_bytes(v)) for k, v in tables.items()]
    _refused(zip_bytes(members, compression=zipfile.ZIP_DEFLATED), "AG-12b", "meta")
    _refused(zip_bytes([*members, members[1]]), "AG-12b", members[1][0][:-4])
    _refused(zip_bytes([*members, ("extra.npy", npy_bytes(np.zeros(1)))]), "AG-12b", "zip")
    rows = 10**8
    huge = [members[0], *((n, npy_header("<f8", (rows, 3), b"\0" * 24)) for n, _ in members[1:])]
    _refused(zip_bytes(huge), "AG-12b", members[1][0][:-4])
    odd = [members[0], (members[1][0], npy_header("|O", (meta["rows"], 3), b"\0" * 8)), *members[2:]]
    _refused(zip_bytes(odd), "AG-12b")
    v3 = bytearray(members[0][1])
    v3[6] = 3
    _refused(zip_bytes([("meta.npy", bytes(v3)), *members[1:]]), "AG-12b", "meta")


@pytest.mark.spec("AG-12b", "AG-12")
def test_paths_and_streams(tmp_path):
    ag = _agent(observations=4)
    with pytest.raises(AgentFileError, match="AG-12b") as e:
        persist.load(tmp_path / "missing.npz")
    assert e.value.field == "file"
    with pytest.raises(AgentFileError, match="AG-12b"):
        persist.load(tmp_path)  # a folder
    with pytest.raises(AgentFileError, match="AG-12b"):
        persist.load(42)
    buf = io.BytesIO(b"prefix")
    buf.seek(6)
    persist.save(ag, buf)
    buf.seek(6)
    _same(ag, persist.load(buf))  # read from the stream's position
    with open(tmp_path / "a.npz", "w") as f:  # text mode
        f.write("x")
    with open(tmp_path / "a.npz") as f, pytest.raises(AgentFileError, match="binary"):
        persist.load(f)


@pytest.mark.spec("AG-12b", "AG-12")
def test_a_fortran_ordered_or_big_endian_table_loads():
    ag = _agent(observations=5)
    meta, tables = _parts(ag)
    tables["weights"] = np.asfortranarray(tables["weights"]).astype(">f8")
    tables["n"] = np.asfortranarray(tables["n"])
    meta["tables"] = {k: v.dtype.str for k, v in tables.items()}
    _same(ag, _load(pack(meta, tables)))


# --- AG-12c: the metadata --------------------------------------------------------------------------------


@pytest.mark.spec("AG-12c", "AG-12")
@pytest.mark.parametrize(
    "key", ["format", "version", "learner", "actions", "config", "observations", "rows", "tables", "rng"]
)
def test_missing_or_mistyped_metadata_is_refused(key):
    meta, tables = _parts()
    for bad in (None, True, "x", 2.5, -1, [], {}, [[]], {"tuple": 1}, 10**30):
        m = dict(meta)
        m[key] = bad
        if (key, bad) in (("rng", None), ("config", {})):
            continue  # no generator saved, every field at its default: valid
        with pytest.raises(AgentFileError) as e:
            _load(pack(m, tables))
        assert e.value.clause in ("AG-12", "AG-12c", "AG-12d", "AG-12e")
        assert e.value.field.startswith(("meta", "table")), str(e.value)
    m = dict(meta)
    del m[key]
    with pytest.raises(AgentFileError):
        _load(pack(m, tables))


@pytest.mark.spec("AG-12c")
def test_deep_json_and_deep_values_are_refused():
    meta, tables = _parts()
    text = json.dumps(meta).replace('"actions": ', '"actions": ' + "[" * 50_000 + "]" * 50_000 + ', "x": ', 1)
    _refused(zip_bytes([("meta.npy", npy_bytes(np.array(text)))]), "AG-12c", "meta")
    deep = 0
    for _ in range(persist.MAX_DEPTH + 2):
        deep = {"tuple": [deep]}
    meta["observations"]["values"][0] = deep
    _refused(pack(meta, tables), "AG-12c", "meta.observations.values")
    nested: object = 0
    for _ in range(persist.MAX_DEPTH + 2):
        nested = (nested,)
    with pytest.raises(xol.SpecError, match="AG-12c"):
        persist.save(xol.RandomAgent(2, seed=0, observations=[nested]), io.BytesIO())


@pytest.mark.spec("AG-12c")
@pytest.mark.parametrize("pair", [[1, 1.0], [1, True], [0, False], [{"tuple": [1, "a"]}, {"tuple": [1, "a"]}]])
def test_equal_observations_or_actions_are_refused(pair):
    meta, tables = _parts(observations=None)
    meta["observations"]["values"][:2] = pair
    _refused(pack(meta, tables), "AG-12c", "meta.observations.values")
    meta, tables = _parts(observations=["a", "b", "c"])
    meta["observations"]["values"][:2] = pair
    _refused(pack(meta, tables), "AG-12c", "meta.observations.values")
    meta["observations"]["values"][:2] = ["a", "b"]
    meta["actions"][:2] = pair
    _refused(pack(meta, tables), "AG-12c", "meta.actions")


@pytest.mark.spec("AG-12c")
def test_observations_crafted_to_share_a_hash_are_refused_at_once():
    # Multiples of 2**61 - 1 all hash to 0 in CPython: a dict of n of them takes n**2 / 2 comparisons.
    ag = xol.RandomAgent(2, seed=0)
    meta, tables = _parts(ag)
    p = 2**61 - 1
    meta["observations"]["values"] = [k * p for k in range(1, 20_001)]
    meta["rows"] = 20_000
    start = time.perf_counter()
    err = _refused(pack(meta, tables), "AG-12c", "meta.observations.values")
    assert "hash" in str(err) and time.perf_counter() - start < 5
    meta["observations"]["values"] = [k * p for k in range(1, persist.MAX_COLLISIONS + 1)]  # few: fine
    assert _load(pack(meta, tables)).index.capacity == persist.MAX_COLLISIONS


@pytest.mark.spec("AG-12c")
def test_the_learner_config_and_rows_are_checked():
    meta, tables = _parts(observations=4)
    for learner in ("Agent", "PARP", "SpecError", "ImprovedPARPConfig", "__class__"):
        # The default configuration, which PARP takes too: PARP is refused for its state outside TABLES.
        _refused(pack(dict(meta, learner=learner, config={}), tables), "AG-12c", "meta.learner")
    _refused(pack(dict(meta, config={**meta["config"], "alpha": 0.1}), tables), "AG-12c", "meta.config")
    _refused(pack(dict(meta, config={**meta["config"], "gamma": 2.0}), tables), "AG-12c", "meta.config")
    _refused(pack(dict(meta, config={**meta["config"], "kinds": {"mapping": []}}), tables), "AG-12c")
    # A field the file leaves out takes its default (a file older than the field).
    older = {k: v for k, v in meta["config"].items() if k != "mark"}
    assert _load(pack(dict(meta, config=older), tables)).config.mark == "s2.1"
    _refused(pack(dict(meta, rows=3), tables), "AG-12c", "meta.rows")  # fewer rows than observations
    _refused(pack(dict(meta, observations={"kind": "count", "n": 0}), tables), "AG-12c")
    _refused(pack(dict(meta, observations={"kind": "other", "n": 4}), tables), "AG-12c", "meta.observations")
    _refused(pack(dict(meta, tables={**meta["tables"], "n": "<i8"}), tables), "AG-12c", "meta.tables")
    meta, tables = _parts(observations=None)
    small = {k: v[:4] for k, v in tables.items()}
    _refused(pack(dict(meta, rows=4), small), "AG-12c", "meta.rows")  # an undeclared space starts at 16 rows


@pytest.mark.spec("AG-12c", "AG-12")
def test_save_refuses_what_load_would_refuse():
    with pytest.raises(xol.SpecError, match="AG-12"):
        persist.save(xol.RandomAgent(2, seed=0, observations=[frozenset({1})]), io.BytesIO())


# --- AG-12d: the tables ----------------------------------------------------------------------------------


def _table_case(change, cls=xol.ImprovedPARP, **kw):
    meta, tables = _parts(cls=cls, observations=4, **kw)
    change(tables)
    meta["tables"] = {k: v.dtype.str for k, v in tables.items()}
    return pack(meta, tables)


@pytest.mark.spec("AG-12d", "PL-2")
def test_counts_no_learner_can_hold_are_refused():
    def negative_n(t):
        t["n"][1, 2] = -5

    err = _refused(_table_case(negative_n), "AG-12d", "table/n")
    assert "row 1" in str(err) and "action 2" in str(err)

    def np_over_n(t):
        t["n_penalty"][0, 0] = t["n"][0, 0] + 1

    _refused(_table_case(np_over_n), "AG-12d", "table/n_penalty")

    def negative_np(t):
        t["n_penalty"][0, 0] = -1

    _refused(_table_case(negative_np), "AG-12d", "table/n_penalty")

    def kinds_over_n(t):  # each kind's Np <= N, their sum is not
        t["n"][2, 1] = 4
        t["n_penalty_0"][2, 1] = 3
        t["n_penalty_1"][2, 1] = 3

    _refused(_table_case(kinds_over_n, kinds=("a", "b")), "AG-12d", "table/n_penalty_0")


@pytest.mark.spec("AG-12d", "RAT-4", "PSL-1")
@pytest.mark.parametrize(
    "cls, name, value",
    [
        (xol.ImprovedPARP, "cls", 3),
        (xol.RPM, "cls", -1),
        (xol.PAPS, "cls", 100),
        (xol.ImprovedPARP, "weights", np.inf),
        (xol.ImprovedPARP, "weights", np.nan),
        (xol.ProfitSharing, "weights", -1e-300),
        (xol.ProfitSharing, "weights", 1e301),
        (xol.PAPS, "weights_minus", -1.0),
        (xol.QLearning, "q", np.nan),
        (xol.QLearning, "q", -np.inf),
    ],
)
def test_values_no_learner_can_hold_are_refused(cls, name, value):
    def change(t):
        t[name][3, 0] = value

    _refused(_table_case(change, cls=cls), "AG-12d", f"table/{name}")


@pytest.mark.spec("AG-12d")
def test_negative_q_and_in_range_values_load():
    def change(t):
        t["q"][3, 0] = -7.5

    assert _load(_table_case(change, cls=xol.QLearning)).q[3, 0] == -7.5


@pytest.mark.spec("AG-12d")
def test_tables_of_the_wrong_shape_dtype_or_name_are_refused():
    _refused(_table_case(lambda t: t.update(n=t["n"][:, :2])), "AG-12d", "table/n")
    _refused(_table_case(lambda t: t.update(n=t["n"].reshape(-1))), "AG-12d", "table/n")
    _refused(_table_case(lambda t: t.update(n=t["n"].astype(np.complex128))), "AG-12d", "table/n")
    _refused(_table_case(lambda t: t.update(cls=t["cls"].astype(np.float64) + 0.5)), "AG-12d", "table/cls")
    _refused(_table_case(lambda t: t.update(n=t["n"].astype(np.int64) + 2**40)), "AG-12d", "table/n")
    _refused(_table_case(lambda t: t.update(w=t.pop("weights"))), "AG-12", "tables")  # KIND-9 cites AG-12

    def huge_int_weights(t):  # 2**53 + 1 as an integer does not survive the cast to float64
        t["weights"] = t["weights"].astype(np.int64)
        t["weights"][0, 0] = 2**53 + 1

    _refused(_table_case(huge_int_weights), "AG-12d", "table/weights")

    def bool_as_int(t):  # a bool table written as int8 loads if every value is 0 or 1
        t["cls"] = t["cls"].copy()

    _load(_table_case(bool_as_int))


# --- AG-12e: the bit generators ----------------------------------------------------------------------------


@pytest.mark.spec("AG-12e", "AG-7")
@pytest.mark.parametrize("name", sorted(persist.BIT_GENERATORS))
def test_every_accepted_generator_is_saved_and_restored_bit_for_bit(name, tmp_path):
    bits = persist.BIT_GENERATORS[name]
    ag = _agent(xol.PAPS, 3, observations=5, seed=np.random.Generator(bits(11)))
    ag.rng.random(3)  # Philox's buffer and the has_uint32 words part-used
    ag.rng.integers(0, 2**32, dtype=np.uint32)
    persist.save(ag, tmp_path / "a.npz")
    back = persist.load(tmp_path / "a.npz")
    assert type(back.rng.bit_generator) is bits
    s, t = ag.rng.bit_generator.state, back.rng.bit_generator.state
    assert json.dumps(persist.state(ag)[0]["rng"]) == json.dumps(persist.state(back)[0]["rng"]), (s, t)
    assert [back.act(i % 5) for i in range(50)] == [ag.act(i % 5) for i in range(50)]
    assert back.rng.integers(0, 2**63, size=20).tolist() == ag.rng.integers(0, 2**63, size=20).tolist()


@pytest.mark.spec("AG-12e")
def test_a_generator_outside_the_table_cannot_be_saved():
    class Mine(np.random.PCG64):
        pass

    ag = xol.RPM(2, seed=np.random.Generator(Mine(0)))
    with pytest.raises(xol.SpecError, match="AG-12e"):
        persist.save(ag, io.BytesIO())
    persist.save(ag, io.BytesIO(), rng=False)  # without its generator it can


@pytest.mark.spec("AG-12e")
@pytest.mark.parametrize(
    "name, path, value",
    [
        ("PCG64", ("state", "state"), 2**128),
        ("PCG64", ("state", "inc"), 4),
        ("PCG64DXSM", ("has_uint32",), 2),
        ("PCG64", ("uinteger",), 2**32),
        ("MT19937", ("state", "pos"), 625),
        ("MT19937", ("state", "key"), [0] * 624),
        ("MT19937", ("state", "key"), [1] * 623),
        ("Philox", ("buffer_pos",), 5),
        ("Philox", ("state", "key"), [2**64, 0]),
        ("SFC64", ("state", "state"), [1, 2, 3, -4]),
        ("SFC64", ("state",), {"state": [1, 2, 3, 4], "extra": 0}),
    ],
)
def test_a_state_outside_its_schema_is_refused(name, path, value):
    meta, tables = _parts(seed=np.random.Generator(persist.BIT_GENERATORS[name](1)), observations=3)
    doc = meta["rng"]
    for k in path[:-1]:
        doc = doc[k]
    doc[path[-1]] = value
    err = _refused(pack(meta, tables), "AG-12e")
    assert err.field.startswith("meta.rng")
    with pytest.raises(AgentFileError, match="AG-12e"):  # checked even when a seed replaces it
        _load(pack(meta, tables), seed=3)


# --- AG-12f: atomic save --------------------------------------------------------------------------------------


@pytest.mark.spec("AG-12f")
def test_the_path_is_used_exactly_as_given(tmp_path):
    ag = _agent(observations=3)
    persist.save(ag, tmp_path / "agent.bin")
    persist.save(ag, str(tmp_path / "plain"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["agent.bin", "plain"]  # no .npz, no temporary file
    _same(ag, persist.load(tmp_path / "agent.bin"))
    _same(ag, persist.load(str(tmp_path / "plain")))


@pytest.mark.spec("AG-12f")
def test_a_failed_save_keeps_the_old_file_and_its_permissions(tmp_path, monkeypatch):
    old, new = _agent(observations=3, seed=1), _agent(observations=3, seed=2)
    path = tmp_path / "agent.npz"
    persist.save(old, path)
    os.chmod(path, 0o600)

    def broken(f, **arrays):
        f.write(b"PK\x03\x04 half an archive")
        raise OSError("disk full")

    with monkeypatch.context() as m:
        m.setattr(persist.np, "savez", broken)
        with pytest.raises(OSError, match="disk full"):
            persist.save(new, path)
    assert os.listdir(tmp_path) == ["agent.npz"]  # the temporary file is gone
    _same(old, persist.load(path))
    persist.save(new, path)
    _same(new, persist.load(path))
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o600


_SAVER = textwrap.dedent(
    """
    import sys
    import numpy as np
    import xol
    from xol import persist

    path = sys.argv[1]
    ag = xol.ImprovedPARP(4, seed=0, observations=200_000)
    k = 0
    while True:
        k += 1
        ag.weights[0, 0] = k
        persist.save(ag, path)
        print(k, flush=True)
    """
)


@pytest.mark.spec("AG-12f")
@pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs SIGKILL")
def test_a_save_killed_midway_leaves_the_old_or_the_new_agent(tmp_path):
    # A child saves a 13 MB agent over the same path again and again; SIGKILL at a random moment, then the
    # file loads, and is the last agent saved or the one being saved, never a broken file.
    rng = np.random.default_rng(28)
    path = tmp_path / "agent.npz"
    kills = int(os.environ.get("XOL_KILLS", 3))
    for _ in range(kills):
        child = subprocess.Popen(
            [sys.executable, "-c", _SAVER, str(path)], stdout=subprocess.PIPE, text=True, cwd=os.getcwd()
        )
        assert child.stdout is not None
        done = int(child.stdout.readline())  # one save is complete
        time.sleep(float(rng.uniform(0, 0.4)))
        child.send_signal(signal.SIGKILL)
        rest = child.stdout.read().split()
        child.wait()
        done = int(rest[-1]) if rest else done
        back = persist.load(path)
        assert back.weights[0, 0] in (done, done + 1), (back.weights[0, 0], done)
        assert back.index.capacity == 200_000 and not back.n.any()
    left = [p.name for p in tmp_path.iterdir() if p.name != "agent.npz"]
    assert len(left) <= kills and all(n.startswith(".agent.npz.") and n.endswith(".tmp") for n in left), left
