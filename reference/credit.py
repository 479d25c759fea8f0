"""What a reward-ended episode credits to its rules in the XoL learners' tables.

Profit Sharing, PARP, PAPS and Improved PARP learn from a reward the same
way: each rule of the episode gets its PS[+] credit, with the common ratio
the learner's configuration names or the rationality bound ``1 / (L + 1)``
(:func:`check_ratio`, :func:`add_credits`), and the rules on the episode's
detour-free path become rational, the others of the episode irrational
unless already classified (:func:`classify_reward_episode`).  These are the
table forms of :func:`xol.ps_credits` and :meth:`xol.Classification.add`,
over ``(row, ai)`` rules.  Spec: ``spec/learners.md`` PSL-2, ``spec/core.md``
PS-4, PS-5, RAT-2 and RAT-3.

Glossary: ``trace`` the episode as ``(row, ai)`` rules, ``L`` the number of
rules competing with a rational one at a state, ``M`` the number of actions.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .errors import check_unit
from .profit_sharing import ps_credits, rational_ratio
from .rationality import rational_rules
from .tables import IRRATIONAL, RATIONAL, UNCLASSIFIED

__all__ = ["check_ratio", "add_credits", "classify_reward_episode"]


def check_ratio(ratio: Any, competing: Any, n_actions: int) -> float:
    """The PS ratio: ``ratio`` if given, else ``rational_ratio(L)`` with ``L = M - 1`` by default (PSL-2, PS-4).

    >>> check_ratio(None, None, 3)
    0.3333333333333333
    """
    if ratio is not None:
        return check_unit(ratio, "PSL-2", "ratio", open_low=True)
    L = n_actions - 1 if competing is None else competing
    return rational_ratio(L)


def add_credits(weights: np.ndarray, trace: Sequence[tuple[int, int]], magnitude: float, ratio: float) -> None:
    """PS reinforcement of a weight table by one episode (PS-5): each position's credit is added."""
    credits = ps_credits(len(trace), magnitude, ratio)
    rows, ais = zip(*trace)
    np.add.at(weights, (np.asarray(rows), np.asarray(ais)), np.asarray(credits))


def classify_reward_episode(
    cls: np.ndarray, trace: Sequence[tuple[int, int]]
) -> list[tuple[tuple[int, int], int, int]]:
    """Update a ``cls`` table with one reward-ended episode (RAT-2, RAT-3, as :meth:`Classification.add`).

    Rules on the detour-free path become ``RATIONAL``; the other rules of
    the episode that were ``UNCLASSIFIED`` become ``IRRATIONAL``; an
    irrational rule that is on the path turns rational.

    Returns
    -------
    list of (rule, old, new)
        The rules whose class changed.
    """
    path = rational_rules(trace)
    changes = []
    for rule in dict.fromkeys(trace):
        old = int(cls[rule])
        new = RATIONAL if rule in path else (IRRATIONAL if old == UNCLASSIFIED else old)
        if new != old:
            cls[rule] = new
            changes.append((rule, old, new))
    return changes
