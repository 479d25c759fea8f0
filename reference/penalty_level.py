"""The penalty level of a rule and the gamma cut.

``PL(r) = Np(r) / N(r)``, where ``N`` counts how often ``r`` was selected and
``Np`` how often it was judged a penalty rule; ``r`` is a penalty rule iff
``PL(r) > gamma``.  Paper §3.2 Eq. (1) and §3.3; spec ``spec/core.md``
section *Penalty level* (PL-*), interpretation I-5.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence

from .errors import SpecError, check_choice, check_real, check_unit, check_whole, exact
from .prj import _rule_set
from .rules import Rule, check_episode

__all__ = [
    "penalty_level",
    "is_penalty_rule",
    "check_gamma",
    "np_increments",
    "NP_COUNTING",
    "penalty_level_spec",
]

#: The two ways of growing Np when PRJ[episode] judges a rule (PL-6, PL-7).
NP_COUNTING = ("selections", "once")


def penalty_level(n_penalty: int, n_selected: int) -> float:
    """``Np / N``, and 0 for a rule never selected (PL-1, PL-2).

    Parameters
    ----------
    n_penalty : int
        ``Np``: times the rule was judged a penalty rule (counted as PL-6 says).
    n_selected : int
        ``N``: times the rule was selected.

    Returns
    -------
    float
        In [0, 1].

    Raises
    ------
    SpecError
        PL-2 if a count is negative or not whole, or ``Np > N``.

    Examples
    --------
    >>> penalty_level(3, 4), penalty_level(0, 0)
    (0.75, 0.0)
    """
    np_ = check_whole(n_penalty, "PL-2", "Np")
    n = check_whole(n_selected, "PL-2", "N")
    if np_ > n:
        raise SpecError("PL-2", "Np must not exceed N", (np_, n))
    return 0.0 if n == 0 else np_ / n


def check_gamma(gamma: float) -> float:
    """Return ``gamma`` as a float if it lies in [0, 1] (PL-4)."""
    return check_unit(gamma, "PL-4", "gamma", error=SpecError)


def is_penalty_rule(level: float, gamma: float) -> bool:
    """The gamma cut: a penalty rule iff ``PL > gamma``, strictly (PL-3).

    The two are compared exactly as the numbers they are (:func:`xol.errors.exact`):
    ``is_penalty_rule(Fraction(1, 3), Fraction(1, 3))`` is False, and
    ``Fraction(1, 3)`` is above the float ``1/3``.

    Raises
    ------
    SpecError
        PL-1 if ``level`` is not a finite real in [0, 1]; PL-4 for a bad gamma.

    >>> is_penalty_rule(0.8, 0.8), is_penalty_rule(0.81, 0.8)
    (False, True)
    """
    check_gamma(gamma)
    lv = exact(check_real(level, "PL-1", "a penalty level"))
    if not 0 <= lv <= 1:
        raise SpecError("PL-1", "a penalty level must lie in [0, 1]", level)
    return bool(lv > exact(gamma))


def np_increments(episode: Sequence[Rule], judged: Iterable[Rule], counting: str = "selections") -> Counter:
    """How much ``Np`` grows for each judged rule of an episode (PL-6, PL-7).

    With ``counting="selections"`` (the default) a judged rule's ``Np`` grows
    by the number of times it was selected in the episode, which keeps
    ``Np <= N``; with ``"once"`` it grows by one.
    """
    check_choice(counting, NP_COUNTING, "PL-7", "counting")
    rules = check_episode(episode)
    judged = _rule_set(judged, "PL-6")
    if not judged <= set(rules):
        raise SpecError("PL-6", "judged rules must be rules of the episode", sorted(judged - set(rules), key=repr))
    selected = Counter(r for r in rules if r in judged)
    if counting == "once":
        return Counter({r: 1 for r in selected})
    return selected


def penalty_level_spec(n_penalty: int, n_selected: int) -> float:
    """Spec form of :func:`penalty_level`: Eq. (1) with PL-1's zero case, PL-2's checks."""
    for v in (n_penalty, n_selected):
        check_whole(v, "PL-2", "a count", low=None)
    if not (0 <= n_penalty <= n_selected):
        raise SpecError("PL-2", "need 0 <= Np <= N", (n_penalty, n_selected))
    if n_selected == 0:
        return 0.0
    return n_penalty / n_selected
