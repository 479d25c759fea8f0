"""Detours and the detour-free path of an episode.

A *detour* is a part of an episode that starts and ends in the same sensory
input; the *detour-free path* is what is left when every detour is removed.
Paper §2.1, Fig. 1; spec ``spec/core.md`` section *Detour* (DET-*) and
interpretation I-1.

Glossary: ``s_i`` is the state of position ``i`` (the state of rule ``i``);
the state that *follows* position ``i`` is ``s_{i+1}``; ``p_k`` is the k-th
position on the path.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence

from .rules import Rule, check_episode, states_of

__all__ = [
    "detour_free_path",
    "detours",
    "detour_free_path_spec",
    "detours_spec",
]


def detour_free_path(episode: Sequence[Rule]) -> list[int]:
    """Positions of the episode that lie on its detour-free path (DET-1..DET-3).

    ``p_0`` is the last position whose state equals the first state, and
    ``p_{k+1}`` is the last position whose state equals the state that follows
    ``p_k``; the path ends at the last rule.  One pass records each state's last
    position, a second walks the path: linear time (DET-6).

    Parameters
    ----------
    episode : sequence of (state, action)
        The rules in the order they were selected; must not be empty.

    Returns
    -------
    list of int
        Strictly increasing positions; the last is ``len(episode) - 1``.

    Raises
    ------
    SpecError
        EPI-2 for an empty episode, RULE-1/RULE-2 for a malformed rule.

    Examples
    --------
    The first episode of the paper's Fig. 1, ``xb.xa.ya.za.yb``:

    >>> detour_free_path([("x", "b"), ("x", "a"), ("y", "a"), ("z", "a"), ("y", "b")])
    [1, 4]
    """
    rules = check_episode(episode)
    states = states_of(rules)
    last: dict[Hashable, int] = {s: i for i, s in enumerate(states)}
    end = len(states) - 1
    path = [last[states[0]]]
    # Invariant: every path position is the last occurrence of its state, so
    # positions strictly increase and the walk ends at `end`.
    while path[-1] != end:
        path.append(last[states[path[-1] + 1]])
    return path


def detours(episode: Sequence[Rule]) -> list[tuple[int, int]]:
    """The detours of an episode as half-open index ranges, in order (DET-4).

    A detour is a maximal run of positions that are not on the detour-free
    path.  Each detour ``(i, j)`` starts at the state that the path position
    ``j`` after it has (DET-5).

    Examples
    --------
    >>> detours([("x", "b"), ("x", "a"), ("y", "a"), ("z", "a"), ("y", "b")])
    [(0, 1), (2, 4)]
    """
    path = detour_free_path(episode)
    runs: list[tuple[int, int]] = []
    start = 0
    for p in path:
        if p > start:
            runs.append((start, p))
        start = p + 1
    return runs


# --- spec forms: written straight from the clauses, however slow -----------


def detour_free_path_spec(episode: Sequence[Rule]) -> list[int]:
    """Spec form of :func:`detour_free_path`: DET-1..DET-3 read literally, O(n^2)."""
    rules = check_episode(episode)
    n = len(rules)
    s = [rules[i][0] for i in range(n)]
    p = max(j for j in range(n) if s[j] == s[0])  # DET-1
    path = [p]
    while p != n - 1:  # DET-3
        following = s[p + 1]
        p = max(j for j in range(n) if s[j] == following)  # DET-2
        path.append(p)
    return path


def detours_spec(episode: Sequence[Rule]) -> list[tuple[int, int]]:
    """Spec form of :func:`detours`: every maximal run of off-path positions (DET-4)."""
    on_path = set(detour_free_path_spec(episode))
    n = len(episode)
    runs = []
    for i in range(n):
        if i in on_path:
            continue
        starts_run = i == 0 or (i - 1) in on_path
        if starts_run:
            j = i
            while j < n and j not in on_path:
                j += 1
            runs.append((i, j))
    return runs
