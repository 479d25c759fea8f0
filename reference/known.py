"""Which rules a learner knows at a state: every action there (the default), or the ones it has selected.

PRJ and PRJ[episode] call a state a penalty state when every rule known
there is a penalty rule or irrational (PEN-2, PRJE-3), so what counts as
known decides how far a penalty spreads.  §2.1 speaks of "a penalty state in
which there are penalty or irrational rules only": the rules *in* a state
are read as every action of the agent there, once the agent has met the
state (``known="actions"``, KNOW-1).  A rule never selected is then known,
neither a penalty rule nor irrational, and keeps its state safe (PEN-4),
as it can lead anywhere for all the agent knows.  The earlier reading,
that the agent knows only the rules it has selected, is kept as the
variant ``known="selected"`` (KNOW-3).  Under it a state met once, where
one action was tried and fell into a penalty, is a penalty state at once,
and the rule that led there is judged too: on a deterministic task the
agent can then lock itself out of the only way on (interpretation L-9 has
the measurements).  Spec ``spec/learners.md`` section *Known rules*.

Glossary: ``K_s`` the rules known at state ``s``; a *met* state one that has
appeared in an episode the learner has judged or is judging.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from .errors import ConfigError, SpecError, check_choice
from .tables import rules_where

__all__ = ["KNOWN_READINGS", "check_known", "known_rules_at", "every_action"]

#: The two readings of the rules known at a state (KNOW-1, KNOW-3): every action there (the default), or
#: the rules selected there.
KNOWN_READINGS = ("actions", "selected")


def check_known(known: Any, *, error: type[SpecError] = ConfigError) -> str:
    """Return ``known`` if it is one of :data:`KNOWN_READINGS`, else raise ``error`` citing KNOW-3.

    >>> check_known("selected")
    'selected'
    """
    return check_choice(known, KNOWN_READINGS, "KNOW-3", "known", error=error)


def known_rules_at(rows: Sequence[int], selected: np.ndarray, known: str) -> set[tuple[int, int]]:
    """The rules ``(row, ai)`` known at ``rows``, the states of an episode (KNOW-1, KNOW-3).

    Parameters
    ----------
    rows : sequence of int
        The rows of the states met.
    selected : ndarray of bool, shape ``(len(rows), M)``
        Which rules have been selected at those rows.
    known : {"actions", "selected"}
        ``"actions"``: every action at each row; ``"selected"``: the rules of ``selected``.

    Examples
    --------
    >>> sel = np.array([[True, False], [False, False]])
    >>> sorted(known_rules_at([3, 5], sel, "selected"))
    [(3, 0)]
    >>> sorted(known_rules_at([3, 5], sel, "actions"))
    [(3, 0), (3, 1), (5, 0), (5, 1)]
    """
    if known == "actions":
        return every_action(rows, selected.shape[1])
    return rules_where(rows, selected)


def every_action(states: Iterable, n_actions: int) -> set[tuple]:
    """The rules ``(s, ai)`` of every action index at each of ``states`` (KNOW-1).

    >>> sorted(every_action([7], 2))
    [(7, 0), (7, 1)]
    """
    return {(s, ai) for s in dict.fromkeys(states) for ai in range(n_actions)}
