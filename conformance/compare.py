"""Comparing a result with a vector's expected output (VEC-5, VEC-9).

``exact`` compares JSON values for equality, numbers by value (``1`` equals
``1.0``, as JSON does not tell them apart; a boolean is never a number);
``tolerance`` accepts a number within ``abs + rel * |expected|``.  The
fields named in ``sets`` are arrays compared as sets (order free, no
repeats); those in ``maps`` are ``[key, value]`` arrays compared as maps
(order free, values by the mode).  Extra fields in a result are ignored.
The first difference is returned as a JSON path and a message.
"""

from __future__ import annotations

import math
from typing import Any

from .encoding import canonical_key

__all__ = ["first_difference", "compare_output"]


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _numbers_agree(want: float, got: float, compare: dict) -> bool:
    if compare.get("mode") == "tolerance":
        if not math.isfinite(got):
            return False
        return abs(got - want) <= compare.get("abs", 0.0) + compare.get("rel", 0.0) * abs(want)
    return want == got


def first_difference(want: Any, got: Any, compare: dict, path: str) -> tuple[str, str] | None:
    """``(path, message)`` of the first place ``got`` differs from ``want``, or None."""
    if _is_number(want):
        if not _is_number(got):
            return path, f"expected the number {want!r}, got {got!r}"
        if not _numbers_agree(want, got, compare):
            return path, f"expected {want!r}, got {got!r}"
        return None
    if isinstance(want, list):
        if not isinstance(got, list):
            return path, f"expected an array, got {got!r}"
        if len(got) != len(want):
            return path, f"expected {len(want)} elements, got {len(got)}"
        for i, (w, g) in enumerate(zip(want, got)):
            d = first_difference(w, g, compare, f"{path}[{i}]")
            if d:
                return d
        return None
    if isinstance(want, dict):
        if not isinstance(got, dict):
            return path, f"expected an object, got {got!r}"
        for k, w in want.items():
            if k not in got:
                return f"{path}.{k}", "missing"
            d = first_difference(w, got[k], compare, f"{path}.{k}")
            if d:
                return d
        return None
    if type(want) is not type(got) or want != got:
        return path, f"expected {want!r}, got {got!r}"
    return None


def _as_set(got: Any, path: str) -> tuple[list | None, tuple[str, str] | None]:
    if not isinstance(got, list):
        return None, (path, f"expected an array (a set), got {got!r}")
    keys = [canonical_key(x) for x in got]
    if len(set(keys)) != len(keys):
        dup = next(i for i, k in enumerate(keys) if keys.index(k) != i)
        return None, (f"{path}[{dup}]", f"a set must not repeat an element: {got[dup]!r}")
    return sorted(got, key=canonical_key), None


def _compare_set(want: list, got: Any, path: str) -> tuple[str, str] | None:
    ordered, fault = _as_set(got, path)
    if fault:
        return fault
    assert ordered is not None  # _as_set gives a list or a fault
    want_keys = {canonical_key(x) for x in want}
    got_keys = {canonical_key(x) for x in ordered}
    missing = sorted(want_keys - got_keys)
    extra = sorted(got_keys - want_keys)
    if missing or extra:
        parts = []
        if missing:
            parts.append(f"missing {', '.join(missing)}")
        if extra:
            parts.append(f"unexpected {', '.join(extra)}")
        return path, "; ".join(parts)
    return None


def _compare_map(want: list, got: Any, compare: dict, path: str) -> tuple[str, str] | None:
    if not isinstance(got, list) or not all(isinstance(p, list) and len(p) == 2 for p in got):
        return path, f"expected an array of [key, value] pairs, got {got!r}"
    fault = _compare_set([p[0] for p in want], [p[0] for p in got], path)
    if fault:
        return path, f"keys differ: {fault[1]}"
    index = {canonical_key(p[0]): i for i, p in enumerate(got)}
    for w_key, w_value in want:
        i = index[canonical_key(w_key)]
        d = first_difference(w_value, got[i][1], compare, f"{path}[{i}][1]")
        if d:
            return d
    return None


def compare_output(want: dict, got: Any, compare: dict, path: str = "$.result") -> tuple[str, str] | None:
    """The first difference between a result and an expected output, or None."""
    if not isinstance(got, dict):
        return path, f"expected an object, got {got!r}"
    sets, maps = set(compare.get("sets", ())), set(compare.get("maps", ()))
    for key, w in want.items():
        p = f"{path}.{key}"
        if key not in got:
            return p, "missing"
        if key in sets:
            d = _compare_set(w, got[key], p)
        elif key in maps:
            d = _compare_map(w, got[key], compare, p)
        else:
            d = first_difference(w, got[key], compare, p)
        if d:
            return d
    return None
