"""Hostile input for every public function of the core (``xol.__all__``), with a call counter (ERR-4).

Each function gets arguments drawn per parameter from a mix of well-formed
values (episodes whose states mix strings, Python and numpy integers and
tuples) and hostile ones: None, wrong containers, numpy scalars beside
tuples, huge ints and floats, NaN, deeply nested values, objects whose
``==`` raises or returns an array or whose ``hash`` raises, overlapping
classifications.  A call passes if it raises :class:`xol.SpecError`, or
returns, and then, where the function has a spec form in
:mod:`xol.spec_forms` that also returns, gives the spec form's answer.
Anything else is a *failure*, named by its signature
``(function, exception type, first words of the message)``.

Run ``python -m tests.reliab.fuzz_core [CALLS_PER_FUNCTION]`` for the count
of calls and of distinct failure signatures; ``tests/reliab/test_fuzz_core.py``
runs the same calls under pytest and fails on the first failure.
"""

from __future__ import annotations

import inspect
import sys
from collections import Counter
from fractions import Fraction

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import xol
from xol import spec_forms

# --- hostile values -----------------------------------------------------------


class EqRaises:
    """An object whose ``==`` raises."""

    def __hash__(self) -> int:
        return 1

    def __eq__(self, other):
        raise RuntimeError("== refused")

    def __repr__(self) -> str:
        return "EqRaises()"


class EqArray:
    """An object whose ``==`` returns an array, as numpy's does."""

    def __hash__(self) -> int:
        return 2

    def __eq__(self, other):
        return np.array([True, False])

    def __repr__(self) -> str:
        return "EqArray()"


class HashRaises:
    """An object whose ``hash`` raises something else than TypeError."""

    def __hash__(self) -> int:
        raise RuntimeError("hash refused")


class ReprRaises:
    """An object whose ``repr`` raises (messages must still be built)."""

    def __repr__(self) -> str:
        raise RuntimeError("repr refused")


def nested(depth: int) -> list:
    v: list = []
    for _ in range(depth):
        v = [v]
    return v


def nested_tuple(depth: int) -> tuple:
    v: tuple = ()
    for _ in range(depth):
        v = (v,)
    return v


ATOMS = [
    None,
    True,
    False,
    0,
    1,
    2,
    3,
    -1,
    7,
    10**400,
    -(10**400),
    2**63,
    2**64 + 1,
    1e308,
    -1e308,
    1.7e308,
    5e-324,
    float("nan"),
    float("inf"),
    -float("inf"),
    0.5,
    1 / 3,
    0.8,
    1.0,
    0.0,
    -0.0,
    Fraction(1, 3),
    Fraction(4, 5),
    np.int64(1),
    np.int64(-2),
    np.float64(0.5),
    np.float32(0.25),
    np.bool_(True),
    np.uint8(3),
    "a",
    "b",
    "x",
    "reward",
    "penalty",
    "",
    b"x",
    ("x", "a"),
    (np.int64(1), 0),
    ((1, 2), "a"),
    EqRaises(),
    EqArray(),
    HashRaises(),
    ReprRaises(),
    np.array([1, 2]),
    object(),
    nested(3000),
    nested_tuple(200),
    [],
    {},
    set(),
    frozenset(),
    (),
    range(3),
    iter([1]),
    "selections",
    "once",
    "ps",
    "rpm",
    xol.Classification(),
    np.random.default_rng(0),
    1j,
    Ellipsis,
]

states = st.one_of(
    st.sampled_from(["x", "y", "z", 0, 1, 2]),
    st.integers(0, 3).map(np.int64),
    st.tuples(st.integers(0, 2), st.integers(0, 2)),
    st.sampled_from([(1, 2), (np.int64(1), 2)]),
)
actions_ = st.one_of(st.sampled_from(["a", "b", 0, 1]), st.integers(0, 1).map(np.int64))
rules = st.tuples(states, actions_)
episodes = st.lists(rules, min_size=1, max_size=8)


def _atom(i: int):
    return ATOMS[i]


atoms = st.integers(0, len(ATOMS) - 1).map(_atom)  # by index: some atoms have no repr
leaf = st.one_of(atoms, rules, st.integers(), st.floats(allow_nan=True, allow_infinity=True))


def _safe(build):
    def make(items):
        try:
            return build(items)
        except Exception:  # hostile items that cannot go in this container
            return list(items)

    return make


containers = st.recursive(
    leaf,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.lists(inner, max_size=4).map(tuple),
        st.lists(inner, max_size=4).map(_safe(set)),
        st.lists(inner, max_size=4).map(_safe(frozenset)),
        st.lists(st.tuples(inner, inner), max_size=3).map(_safe(dict)),
    ),
    max_leaves=8,
)
hostile = st.one_of(atoms, containers)
reals = st.one_of(
    st.sampled_from(
        [0, 1, 2, 0.5, 1 / 3, Fraction(1, 3), np.float64(0.8), np.int64(1), 1e308, 10**400, 5e-324, float("nan")]
    ),
    st.floats(),
    st.integers(-3, 10**6),
    st.fractions(),
)
weights = st.dictionaries(st.one_of(actions_, rules), reals, max_size=4)


def overlapping_classification() -> xol.Classification:
    c = xol.Classification()
    object.__setattr__(c, "rational", frozenset({("x", "a")}))
    object.__setattr__(c, "irrational", frozenset({("x", "a"), ("y", "b")}))
    return c


classifications = st.one_of(st.lists(episodes, max_size=3).map(xol.classify), st.builds(overlapping_classification))
#: Well-formed values per parameter name; each argument is one of these or hostile.
GOOD = {
    "episode": episodes,
    "episodes": st.lists(episodes, max_size=3),
    "history": st.lists(st.one_of(rules, st.sampled_from(["reward", "penalty"])), max_size=10),
    "rule": rules,
    "known_rules": st.sets(rules, max_size=6),
    "penalty_rules": st.sets(rules, max_size=4),
    "irrational": st.sets(rules, max_size=4),
    "penalized": st.sets(rules, max_size=3),
    "rewarded": st.sets(rules, max_size=3),
    "judged": st.sets(rules, max_size=3),
    "transitions": st.dictionaries(rules, st.sets(states, max_size=3), max_size=6),
    "classification": classifications,
    "n_penalty": st.integers(0, 5),
    "n_selected": st.integers(0, 5),
    "level": reals,
    "gamma": reals,
    "counting": st.sampled_from(["selections", "once"]),
    "length": st.integers(1, 6),
    "reward": reals,
    "ratio": reals,
    "credits": st.lists(reals, max_size=6),
    "n_competing": st.integers(0, 7),
    "weights": weights,
    "values": weights,
    "levels": weights,
    "actions": st.lists(actions_, min_size=1, max_size=4, unique=True),
    "rational": st.sets(actions_, max_size=3),
    "penalty": st.sets(actions_, max_size=3),
    "distribution": weights,
    "rng": st.just(np.random.default_rng(0)),
    "mode": st.sampled_from(["ps", "rpm"]),
}
GOOD["episodes_pairs"] = st.lists(st.tuples(episodes, st.sampled_from(["reward", "penalty", "draw"])), max_size=3)

# --- the functions ------------------------------------------------------------

CONFIGS = [
    "ProfitSharingConfig",
    "RPMConfig",
    "PARPConfig",
    "PAPSConfig",
    "ImprovedPARPConfig",
    "QLearningConfig",
    "RandomConfig",
]


def functions() -> dict:
    """Every public function of ``xol``, plus Classification, its ``add``, and the learners' configurations."""
    out = {n: getattr(xol, n) for n in xol.__all__ if inspect.isfunction(getattr(xol, n))}
    out["Classification"] = xol.Classification
    out["Classification.add"] = lambda classification, episode: _as_class(classification).add(episode)
    for n in CONFIGS:
        out[n] = getattr(xol, n)
    return out


def _as_class(c):
    return c if isinstance(c, xol.Classification) else xol.Classification(c)


def arg_strategy(func_name: str, param: str):
    if func_name == "classify_outcomes":
        good = GOOD["episodes_pairs"]
    elif func_name == "Classification":
        good = st.sets(rules, max_size=4)
    else:
        good = GOOD.get(param, hostile)
    return st.one_of(good, good, hostile)  # two thirds well-formed, so calls reach deep code


def call_plan(name: str, func):
    """A strategy of (args, kwargs) for ``func``."""
    if name.endswith("Config"):
        # Known fields only: an unknown keyword is Python's TypeError for any dataclass
        # (AgentConfig.replace refuses it with a ConfigError, AG-9).
        fields = list(func.__dataclass_fields__)
        if not fields:
            return st.just(((), {}))
        return st.tuples(st.just(()), st.dictionaries(st.sampled_from(fields), st.one_of(reals, hostile), max_size=3))
    if name == "Classification.add":
        return st.tuples(st.tuples(arg_strategy(name, "classification"), arg_strategy(name, "episode")), st.just({}))
    if name == "Classification":
        return st.tuples(st.tuples(arg_strategy(name, "rational"), arg_strategy(name, "irrational")), st.just({}))
    params = list(inspect.signature(func).parameters.values())
    pos = [p for p in params if p.kind is p.POSITIONAL_OR_KEYWORD]
    required = [p for p in pos if p.default is p.empty]
    optional = [p for p in pos if p.default is not p.empty]
    kw = [p for p in params if p.kind is p.KEYWORD_ONLY]

    @st.composite
    def plan(draw):
        n_opt = draw(st.integers(0, len(optional)))
        args = tuple(draw(arg_strategy(name, p.name)) for p in required + optional[:n_opt])
        # a keyword-only parameter without a default is always given (make_learner's seed); the others at random
        kwargs = {p.name: draw(arg_strategy(name, p.name)) for p in kw if p.default is p.empty or draw(st.booleans())}
        return args, kwargs

    return plan()


SPEC = {n: getattr(spec_forms, n) for n in spec_forms.__all__ if n != "ps_credits"}  # ps_credits: rounding differs


def signature(name: str, exc: BaseException) -> tuple[str, str, str]:
    text = " ".join(str(exc).split()[:6]) if not isinstance(exc, RecursionError) else "recursion"
    return name, type(exc).__name__, text[:60]


def check_call(name: str, func, args: tuple, kwargs: dict) -> tuple[str, str, str] | None:
    """Call once; None if it passed, else the failure's signature."""
    try:
        answer = func(*args, **kwargs)
    except xol.SpecError as exc:
        try:
            str(exc)
        except Exception as inner:  # the message itself must be buildable
            return signature(name, inner)
        return None
    except Exception as exc:
        return signature(name, exc)
    spec = SPEC.get(name)
    if spec is not None:
        try:
            expected = spec(*args, **kwargs)
        except Exception:
            return None  # the spec forms are literal, not guarded: only answers are compared
        if not _same(answer, expected):
            return name, "wrong answer", f"spec form: {xol.errors.show(expected)[:40]}"
    return None


def _same(a, b) -> bool:
    if name_of(a) == "Judgment":
        return a.rules == b.rules and a.states == b.states
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_close(a[k], b[k]) for k in a)
    try:
        return bool(a == b)
    except Exception:
        return False


def _close(x, y) -> bool:
    if isinstance(x, float) and isinstance(y, float):
        return x == y or abs(x - y) <= 1e-12 * max(abs(x), abs(y))
    return x == y


def name_of(x) -> str:
    return type(x).__name__


class Tally:
    def __init__(self) -> None:
        self.calls = Counter()
        self.failures: Counter = Counter()
        self.examples: dict = {}


def run(tally: Tally, per_function: int, *, raise_on_failure: bool = False, names=None) -> Tally:
    """Make ``per_function`` hypothesis examples for each function; count calls and failures."""
    for name, func in functions().items():
        if names and name not in names:
            continue
        _run_one(tally, name, func, per_function, raise_on_failure)
    return tally


def _run_one(tally: Tally, name: str, func, per_function: int, raise_on_failure: bool) -> None:
    @settings(
        max_examples=per_function,
        deadline=None,
        database=None,
        derandomize=True,
        suppress_health_check=list(HealthCheck),
    )
    @given(call_plan(name, func))
    def one(plan):
        args, kwargs = plan
        tally.calls[name] += 1
        failure = check_call(name, func, args, kwargs)
        if failure is not None:
            tally.failures[failure] += 1
            tally.examples.setdefault(failure, (args, kwargs))
            if raise_on_failure:
                raise AssertionError(f"{failure}: args={xol.errors.show(args)} kwargs={xol.errors.show(kwargs)}")

    one()


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    per = int(argv[0]) if argv else 1000
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 1000))
    tally = run(Tally(), per)
    total = sum(tally.calls.values())
    print(f"fuzzed calls: {total} over {len(tally.calls)} functions ({per} hypothesis examples each)")
    print(f"distinct failure signatures: {len(tally.failures)}")
    for sig, n in tally.failures.most_common():
        args, kwargs = tally.examples[sig]
        print(f"  {n:6d}  {sig}  e.g. args={xol.errors.show(args)} kwargs={xol.errors.show(kwargs)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
