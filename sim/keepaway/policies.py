"""The keepers' fixed decision policies: random, always hold and the hand-coded one (KEEP-11; SSK05 §4).

A *policy* is a callable ``policy(state, rng) -> action`` over the state
variables of :func:`~xol.sim.keepaway.state.state_variables` (a sequence of
floats) and a :class:`numpy.random.Generator`; the action is 0 (HoldBall)
or ``k`` (PassBall(k), to the k-th closest teammate).  The number of
keepers is read from the length of the state (``4n + 2m - 3`` variables,
``m = n - 1`` takers; a policy for other counts is made by
:func:`hand_coded_for`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

__all__ = ["random_policy", "hold_policy", "hand_coded", "hand_coded_for", "POLICIES", "HAND_CODED"]

Policy = Callable[[Sequence[float], np.random.Generator], int]

#: The hand-coded policy's constants (framework ``HandCodedAgent::handCoded``, SSK05 §4): hold while the nearest
#: taker is farther than 5 m; else score teammate i ``4 x min_j dist(Ki, Tj) + min_j ang(Ki, K1, Tj)`` (degrees)
#: and pass to the best if its score beats the hold score 90 (ties: hold, then the nearer teammate).
HAND_CODED = {"hold_distance": 5.0, "dist_weight": 4.0, "hold_score": 90.0}


def _counts(n_state: int) -> tuple[int, int]:
    """``(n_keepers, n_takers)`` of a state of ``n_state`` variables with ``m = n - 1`` takers: ``6n - 5``."""
    n = (n_state + 5) // 6
    return n, n - 1


def random_policy(state: Sequence[float], rng: np.random.Generator) -> int:
    """A uniformly random action among HoldBall and the passes (SSK05's Random)."""
    return int(rng.integers(_counts(len(state))[0]))


def hold_policy(state: Sequence[float], rng: np.random.Generator) -> int:
    """Always HoldBall (SSK05's Always Hold)."""
    return 0


def hand_coded_for(n_keepers: int, n_takers: int) -> Policy:
    """The hand-coded policy of :func:`hand_coded` for ``n_keepers`` against ``n_takers``."""
    c = HAND_CODED
    n, m = n_keepers, n_takers
    t1 = n  # dist(K1, T1): after dist(K1, C) and the n - 1 teammate distances
    opp = 1 + (n - 1) + m + (n - 1) + m  # first min_j dist(Ki, Tj)
    ang = opp + (n - 1)  # first min_j ang(Ki, K1, Tj)

    def policy(state: Sequence[float], rng: np.random.Generator) -> int:
        if state[t1] > c["hold_distance"]:
            return 0
        best, best_score = 0, c["hold_score"]
        for i in range(1, n):
            score = c["dist_weight"] * state[opp + i - 1] + state[ang + i - 1]
            if score > best_score:
                best, best_score = i, score
        return best

    policy.__name__ = policy.__qualname__ = "hand_coded"
    return policy


_HAND_CODED_3V2 = hand_coded_for(3, 2)


def hand_coded(state: Sequence[float], rng: np.random.Generator) -> int:
    """The hand-coded policy of SSK05 §4 (framework ``HandCodedAgent::handCoded``; KEEP-11).

    Hold while ``dist(K1, T1) > 5``; else pass to the teammate with the best
    score ``4 x min_j dist(Ki, Tj) + min_j ang(Ki, K1, Tj)`` if it beats 90,
    else hold.  For 3 vs 2 and, by the state's length, 4 vs 3.

    Examples
    --------
    >>> s = [0.0, 5.0, 6.0, 1.0, 7.071, 5.0, 6.0, 1.0, 7.071, 2.236, 6.083, 8.13, 90.0]
    >>> hand_coded(s, None)  # K2 scores 4 x 2.236 + 8.13 = 17.1, K3 4 x 6.083 + 90 = 114.3 > 90
    2
    """
    if len(state) == 13:
        return _HAND_CODED_3V2(state, rng)
    n, m = _counts(len(state))
    return hand_coded_for(n, m)(state, rng)


#: Policies by name, as the CLI and the experiment offer them.
POLICIES: dict[str, Policy] = {"random": random_policy, "hold": hold_policy, "hand": hand_coded}
