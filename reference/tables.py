"""The learners' tables: ``(rows, M)`` arrays of per-rule values, how they grow, and what they weigh.

A learner keeps its learned state in tables with one row per observation
(the row its :class:`~xol.state_index.StateIndex` gives) and one column per
action, so a rule ``(row, ai)`` is one cell.  This module holds what every
learner does with such tables: the values of the ``cls`` table (RAT-4), a
table grown by rows (:func:`grow_array`), the rules where a table holds
(:func:`rules_where`), and the accounting behind :meth:`xol.Agent.memory`:
the cells (:func:`table_entries`) and bytes (:func:`nbytes`) of every table
(AG-6, L-1).  Spec: ``spec/learners.md`` AG-6 and L-1, ``spec/core.md``
RAT-4.

Glossary: ``row`` a table row (one observation), ``ai`` an action index,
``M`` the number of actions.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

__all__ = [
    "UNCLASSIFIED",
    "IRRATIONAL",
    "RATIONAL",
    "grow_array",
    "rules_where",
    "nbytes",
    "table_entries",
    "memory_report",
]

#: The values of a learner's ``cls`` table (RAT-4).
UNCLASSIFIED, IRRATIONAL, RATIONAL = 0, 1, 2


def grow_array(array: np.ndarray | None, rows: int, n_actions: int, dtype: Any, fill: Any = 0) -> np.ndarray:
    """``array`` copied into a ``(rows, n_actions)`` array, new rows set to ``fill``.

    >>> grow_array(np.ones((1, 2)), 2, 2, np.float64).tolist()
    [[1.0, 1.0], [0.0, 0.0]]
    """
    new = np.full((rows, n_actions), fill, dtype=dtype)
    if array is not None:
        new[: array.shape[0]] = array
    return new


def rules_where(rows: Sequence[int], mask: np.ndarray) -> set[tuple[int, int]]:
    """The rules ``(rows[i], ai)`` where ``mask[i, ai]`` is true (``mask`` has one line per row).

    >>> sorted(rules_where([4, 7], np.array([[True, False], [False, True]])))
    [(4, 0), (7, 1)]
    """
    hit_rows, hit_actions = np.nonzero(mask)
    return {(rows[i], a) for i, a in zip(hit_rows.tolist(), hit_actions.tolist())}


def nbytes(obj: Any, _seen: set | None = None) -> int:
    """Bytes held by ``obj`` and every container and number reachable from it, each counted once.

    numpy arrays count their buffer (``nbytes``) plus the array header; dicts,
    sets, lists and tuples count themselves (``sys.getsizeof``) and their
    items.  This is the agents' own accounting (AG-6); ``xol compare`` checks
    it with :mod:`tracemalloc`.
    """
    seen = set() if _seen is None else _seen
    stack = [obj]
    total = 0
    while stack:
        o = stack.pop()
        if id(o) in seen:
            continue
        seen.add(id(o))
        if isinstance(o, np.ndarray):
            total += sys.getsizeof(o) + (o.nbytes if o.base is not None else 0)
            continue
        total += sys.getsizeof(o)
        if isinstance(o, dict):
            stack.extend(o.keys())
            stack.extend(o.values())
        elif isinstance(o, (set, frozenset, list, tuple)):
            stack.extend(o)
    return total


def table_entries(table: Any) -> int:
    """The cells of a table: an array's elements, a dict's items, a set's members (AG-6).

    A dict's or a list's items that are containers count their own cells.

    >>> table_entries({"x": {1, 2}, "y": 3})
    3
    """
    if isinstance(table, np.ndarray):
        return int(table.size)
    if isinstance(table, dict):
        return sum(table_entries(v) if isinstance(v, (dict, set, list)) else 1 for v in table.values())
    if isinstance(table, (set, frozenset)):
        return len(table)
    if isinstance(table, list):
        return sum(table_entries(v) if isinstance(v, (dict, set, list, np.ndarray)) else 1 for v in table)
    return 1


def memory_report(tables: Iterable[tuple[str, Any]], rules: int) -> dict:
    """The memory of a learned state: ``{"entries", "bytes", "rules", "tables"}`` (AG-6).

    Parameters
    ----------
    tables : iterable of (name, table)
        Every part of the learned state.  An object reachable from two
        tables is counted in the bytes of the first only.
    rules : int
        The rules the state holds (L-1), reported as they are.

    Returns
    -------
    dict
        ``entries`` and ``bytes`` summed over the tables, ``rules``, and
        ``tables`` as ``{name: {"entries", "bytes"}}``.
    """
    seen: set = set()
    parts = {name: {"entries": table_entries(table), "bytes": nbytes(table, seen)} for name, table in tables}
    return {
        "entries": sum(t["entries"] for t in parts.values()),
        "bytes": sum(t["bytes"] for t in parts.values()),
        "rules": rules,
        "tables": parts,
    }
