"""Profit Sharing credit: the reinforcement function and its rationality condition.

When an episode of length W ends in a reward R, the rule ``k`` steps before
the end is reinforced by ``f_k = R * ratio**k``.  The credits are *rational*
(every rational rule ends up preferred to every irrational one) when
``L * sum_{j>=i} f_j < f_{i-1}`` for every ``i``, which holds for
``ratio <= 1/(L+1)``.  Paper §1 and §2.2 (the rationality theorem of PS,
Miyazaki et al. 1994); spec ``spec/core.md`` section *Profit Sharing*
(PS-*), interpretation I-6.
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping, Sequence
from fractions import Fraction

from .errors import SpecError, check_float, check_iterable, check_mapping, check_real, check_whole, is_whole
from .rules import Rule, check_episode

__all__ = [
    "ps_credits",
    "satisfies_rationality",
    "rational_ratio",
    "reinforce",
    "ps_credits_spec",
    "satisfies_rationality_spec",
]


#: The longest episode whose credits :func:`ps_credits` lists (PS-1a): 80 MB of floats.
MAX_LENGTH = 10**7


def _check(length: int, reward: float, ratio: float) -> tuple[int, float, float]:
    # Written out rather than check_whole / check_positive / check_unit: this runs at every
    # episode end of the PS-based learners (add_credits), where each call layer shows.
    if not is_whole(length):
        raise SpecError("PS-1", "the episode length must be a whole number", length)
    if length < 1:
        raise SpecError("EPI-2", "an episode must not be empty, so its length must be >= 1", length)
    if length > MAX_LENGTH:
        raise SpecError("PS-1a", f"the episode length must be at most {MAX_LENGTH}", length)
    r = check_float(reward, "PS-2", "the reward")
    if r <= 0:
        raise SpecError("PS-2", "the reward must be positive", reward)
    q = check_float(ratio, "PS-2", "the ratio")
    if not 0.0 < q <= 1.0:
        raise SpecError("PS-2", "the ratio must lie in (0, 1]", ratio)
    return int(length), r, q


def ps_credits(length: int, reward: float, ratio: float) -> list[float]:
    """Geometric credits for an episode of ``length`` rules (PS-1, PS-2).

    Parameters
    ----------
    length : int
        Number of rules in the episode, at least 1.
    reward : float
        The reward ``R`` (finite, positive): the last rule's credit.
    ratio : float
        The common ratio, in (0, 1].

    Returns
    -------
    list of float
        Index 0 is the episode's first rule; entry ``i`` is
        ``reward * ratio ** (length - 1 - i)``.

    Examples
    --------
    >>> ps_credits(3, 1.0, 0.5)
    [0.25, 0.5, 1.0]
    """
    n, r, q = _check(length, reward, ratio)
    # The closed form is canonical (vectors and other implementations use it).
    return [r * q ** (n - 1 - i) for i in range(n)]


def satisfies_rationality(credits: Sequence[float], n_competing: int) -> bool:
    """Whether credits meet PS's rationality condition for ``L = n_competing`` (PS-3).

    With ``f`` counted from the end (``f_0`` is the last rule's credit), the
    condition is ``L * sum_{j>=i} f_j < f_{i-1}`` for ``i = 1 .. W-1``.
    One backward pass keeps the running suffix sum, in exact rational
    arithmetic on the given floats (PS-3, interpretation I-6).

    Credits may be floats or exact rationals (``fractions.Fraction``);
    PS-4's guarantee is about exact credits: float credits at the bound
    ``1/(L+1)`` can fail for long episodes, because rounding is larger than
    the margin (interpretation I-6).

    Examples
    --------
    >>> satisfies_rationality(ps_credits(5, 1.0, 1 / 3), 2)
    True
    >>> satisfies_rationality(ps_credits(5, 1.0, 1 / 2), 2)
    False
    """
    L = _competing(n_competing)
    check_iterable(credits, "PS-3", "the credits", ordered=True)
    # Exact rational arithmetic on the given floats: the answer does not
    # depend on summation order, so every implementation can agree on it.
    f = [_exact(c) for c in reversed(list(credits))]
    suffix = Fraction(0)
    for i in range(len(f) - 1, 0, -1):
        suffix += f[i]
        if not L * suffix < f[i - 1]:
            return False
    return True


def _exact(credit: object) -> Fraction:
    """A credit as an exact rational: a Fraction or int as is, a float exactly."""
    check_real(credit, "PS-3", "a credit")
    if isinstance(credit, numbers.Rational):  # int(): a numpy integer's parts are numpy integers
        return Fraction(int(credit.numerator), int(credit.denominator))
    return Fraction(check_float(credit, "PS-3", "a credit"))


def _competing(n_competing: int) -> int:
    return check_whole(n_competing, "PS-3", "L, the number of competing rules")


def rational_ratio(n_competing: int) -> float:
    """The largest ratio the rationality theorem allows, ``1 / (L + 1)`` (PS-4).

    >>> rational_ratio(6)  # L = M - 1 for the soccer task's 7 actions
    0.14285714285714285
    """
    q = 1 / (_competing(n_competing) + 1)  # int / int: correctly rounded, no overflow
    if q == 0.0:
        raise SpecError("PS-4", "1/(L+1) underflows to 0 for this L", n_competing)
    return q


def reinforce(weights: Mapping[Rule, float], episode: Sequence[Rule], reward: float, ratio: float) -> dict:
    """PS reinforcement: add each position's credit to its rule's weight (PS-5).

    Returns a new dict; a rule that occurs twice is reinforced twice.

    >>> reinforce({}, [("x", "a"), ("y", "b")], 1.0, 0.5)
    {('x', 'a'): 0.5, ('y', 'b'): 1.0}
    """
    rules = check_episode(episode)
    new = dict(check_mapping(weights, "PS-5", "the weights"))
    for w in new.values():
        check_real(w, "PS-5", "a weight")
    for r, c in zip(rules, ps_credits(len(rules), reward, ratio)):
        new[r] = new.get(r, 0.0) + c
    return new


# --- spec forms --------------------------------------------------------------


def ps_credits_spec(length: int, reward: float, ratio: float) -> list[float]:
    """Spec form of :func:`ps_credits`: PS-1 as a recurrence, ``f_0 = R``, ``f_k = ratio * f_{k-1}``.

    Agrees with the closed form to within float rounding, not bit for bit.
    """
    n, r, q = _check(length, reward, ratio)
    f = [r]
    for _ in range(n - 1):
        f.append(q * f[-1])
    return list(reversed(f))


def satisfies_rationality_spec(credits: Sequence[float], n_competing: int) -> bool:
    """Spec form of :func:`satisfies_rationality`: PS-3 term by term, O(W^2)."""
    L = _competing(n_competing)
    f = [_exact(c) for c in reversed(list(check_iterable(credits, "PS-3", "the credits", ordered=True)))]
    return all(L * sum(f[j] for j in range(i, len(f))) < f[i - 1] for i in range(1, len(f)))
