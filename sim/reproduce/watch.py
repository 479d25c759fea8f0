"""Watching a learner's selection from outside: which branch decides each decision (REP-17b, STU-5).

A :class:`Watched` learner passes every call through unchanged and, while
``on`` is set, notes for each decision the branch of the learner's
selection that decided it (:func:`branch`):

* Improved PARP: ``clean`` (PS[+] roulette among the rational rules of
  ``PL <= γ``, SEL-3, and the rule chosen has ``PL = 0``), ``lax_cut``
  (the same branch, but the rule chosen has ``0 < PL <= γ``: it has led to
  penalties and the cut keeps it), ``strict_cut`` (rational rules exist but
  every one has ``PL > γ``: the cut removed them, SEL-5 fallback) or
  ``no_rational`` (no rule here ever led to a reward: SEL-5 fallback or
  uniform);
* PAPS: ``unmarked`` (PS[+] roulette over the unmarked rules, PAPS-3) or
  ``all_marked`` (the least PS[-] rule, PAPS-4).

The stuck-seed diagnosis (:mod:`xol.sim.reproduce.diagnose`) and the
study's per-job diagnostics (:func:`xol.sim.reproduce.jobs.run_job` with
``JobConfig.diagnostics``) both read the branches this way.  Reading them
calls no random generator and writes no table, so a watched job gives the
job's results (tests/reproduce/test_study.py checks it).

Glossary: ``obs`` a learner's observation.
"""

from __future__ import annotations

from collections.abc import Hashable
from typing import Any

import numpy as np

from xol.tables import RATIONAL

__all__ = ["WATCHED", "BRANCHES", "branch", "Watched", "penalty_rules"]

#: The methods whose branches are read (the others have no penalty-avoiding branch to read).
WATCHED = ("improved_parp", "paps")

#: The branches of each watched method, in table order.
BRANCHES = {
    "improved_parp": ("clean", "lax_cut", "strict_cut", "no_rational"),
    "paps": ("unmarked", "all_marked"),
}


class Watched:
    """A learner seen from outside: records the branch of each decision while ``on`` is set; changes nothing.

    ``trial`` holds the ``(obs, branch)`` of the decisions recorded since it
    was last emptied.
    """

    def __init__(self, learner: Any, method: str) -> None:
        self.learner, self.method, self.on = learner, method, False
        self.trial: list[tuple[Hashable, str]] = []

    def reset_episode(self) -> None:
        """The learner's :meth:`~xol.Agent.reset_episode`, unchanged."""
        self.learner.reset_episode()

    def end_episode(self, outcome: str, kind: Hashable | None = None) -> None:
        """The learner's :meth:`~xol.Agent.end_episode`, unchanged."""
        self.learner.end_episode(outcome, kind=kind)

    def set_gamma(self, gamma: Any) -> None:
        """The learner's :meth:`~xol.ImprovedPARP.set_gamma`, unchanged."""
        self.learner.set_gamma(gamma)

    def act(self, obs: Hashable) -> Hashable:
        """The learner's :meth:`~xol.Agent.act`; while ``on``, the branch that decided is noted in ``trial``."""
        if not self.on:
            return self.learner.act(obs)
        b = branch(self.learner, self.method, obs)
        a = self.learner.act(obs)
        if b == "candidate":  # which candidate: one that has led to penalties, or a clean one
            row, ai = self.learner.rule(obs, a)
            b = "lax_cut" if self.learner.n_penalty[row, ai] > 0 else "clean"
        self.trial.append((obs, b))
        return a


def branch(learner: Any, method: str, obs: Hashable) -> str:
    """The branch of ``learner``'s selection that decides at ``obs`` now, before the draw.

    Improved PARP: ``candidate``, ``strict_cut`` or ``no_rational``; PAPS:
    ``unmarked`` or ``all_marked`` (see the module docstring).
    """
    row = learner.index.row(obs, create=False)
    if method == "paps":
        if row is None or row >= learner._capacity:
            return "unmarked"
        return "all_marked" if bool(learner.marked[row].all()) else "unmarked"
    if row is None or row >= learner._capacity:
        return "no_rational"
    rational = learner.cls[row] == RATIONAL
    if not rational.any():
        return "no_rational"
    n, npen = learner.n[row], learner.n_penalty[row]
    levels = np.divide(npen, n, out=np.zeros(n.shape), where=n > 0)
    return "candidate" if bool((rational & ~(levels > learner.gamma)).any()) else "strict_cut"


def penalty_rules(learner: Any, method: str) -> dict[str, int]:
    """``{"known", "penalty"}``: the rules the learner has selected, and how many of them it judges penalty rules now.

    Improved PARP: a rule with ``N > 0``, judged a penalty rule when
    ``PL = Np / N > γ`` (PL-3); PAPS: a rule selected at least once, judged
    one when it is marked (PAPS-1).
    """
    if method == "paps":
        known = learner.known
        return {"known": int(known.sum()), "penalty": int((known & learner.marked).sum())}
    n = learner.n
    known = n > 0
    levels = np.divide(learner.n_penalty, n, out=np.zeros(n.shape), where=known)
    return {"known": int(known.sum()), "penalty": int((known & (levels > learner.gamma)).sum())}
