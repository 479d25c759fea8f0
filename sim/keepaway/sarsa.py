"""SMDP Sarsa(λ) over tile coding, as the keepaway framework's ``LinearSarsaAgent`` (KEEP-14; SSK05 §5).

Glossary: ``s`` the state variables, ``a`` an action, ``F(s)`` the active
tiles (one per tiling), ``Q(s, a) = sum of w[a, f] over F(s)``, ``δ`` the
TD error, ``α`` the step size, shared by the tiles: each active tile moves by
``α δ / |F(s)|`` (framework ``updateWeights``: ``delta * alpha / numTilings``).

Tiling: every state variable is tiled on its own by ``tilings`` (32)
one-dimensional tilings of width ``width_v`` (3 m for a distance, 10° for an
angle; SSK05 §5.1), tiling ``j`` offset by ``j / tilings`` of a width: the
tile of ``x`` in tiling ``j`` is ``floor(x / width_v + j / tilings)``.  With
λ = 0 (the framework's default) only the last decision's tiles are traced.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from xol.errors import ConfigError, check_positive, check_unit, check_whole

__all__ = ["SarsaConfig", "TileCoder", "TileSarsa", "keepaway_widths"]


@dataclass(frozen=True)
class SarsaConfig:
    """The learner's constants, the framework's values (``LinearSarsaAgent``'s constructor; SSK05 §5)."""

    #: Step size, 0.125.
    alpha: float = 0.125
    #: Exploration, 0.01: a uniformly random action with this probability.
    epsilon: float = 0.01
    #: Trace decay, 0 (the framework's default).
    lam: float = 0.0
    #: Discount, 1 (the framework assumes it).
    gamma: float = 1.0
    #: Tilings per state variable, 32.
    tilings: int = 32

    def __post_init__(self) -> None:
        check_positive(self.alpha, "KEEP-14", "alpha")
        check_unit(self.epsilon, "KEEP-14", "epsilon")
        check_unit(self.lam, "KEEP-14", "lam")
        check_unit(self.gamma, "KEEP-14", "gamma")
        check_whole(self.tilings, "KEEP-14", "tilings", low=1, error=ConfigError)


def keepaway_widths(n_keepers: int) -> tuple[float, ...]:
    """Tile widths of the state variables: 3 m for every distance, 10° for the ``n - 1`` angles (SSK05 §5.1)."""
    n_state = 6 * n_keepers - 5
    return (3.0,) * (n_state - (n_keepers - 1)) + (10.0,) * (n_keepers - 1)


class TileCoder:
    """One-dimensional tilings of each variable; :meth:`tiles` gives the active tiles' indices.

    Parameters
    ----------
    widths : sequence of float
        The tile width of each variable.
    highs : sequence of float
        The largest value of each variable (smaller values are clipped to 0, larger to ``high``).
    tilings : int
    """

    def __init__(self, widths: Sequence[float], highs: Sequence[float], tilings: int) -> None:
        w = np.asarray(widths, dtype=float)
        h = np.asarray(highs, dtype=float)
        self.tilings = tilings
        per = (np.floor(h / w) + 2).astype(np.int64)  # tiles per tiling of each variable
        n_vars = len(w)
        var = np.repeat(np.arange(n_vars), tilings)
        j = np.tile(np.arange(tilings), n_vars)
        base = np.concatenate([[0], np.cumsum(per * tilings)[:-1]])
        self._var, self._w, self._shift = var, w[var], j / tilings
        self._start = base[var] + j * per[var]
        self._high = h
        self.n_features = int((per * tilings).sum())

    def tiles(self, state: Sequence[float]) -> np.ndarray:
        """The index of the active tile of every tiling: ``len(widths) * tilings`` indices."""
        x = np.clip(np.asarray(state, dtype=float), 0.0, self._high)
        return self._start + np.floor(x[self._var] / self._w + self._shift).astype(np.int64)


class TileSarsa:
    """SMDP Sarsa(λ) with tile coding; the framework's ``startEpisode`` / ``step`` / ``endEpisode`` (KEEP-14).

    ``start_episode(s)`` returns the first action; ``step(r, s)`` the next,
    after learning from the reward ``r`` (the seconds since the last
    decision); ``end_episode(r)`` learns from the last reward with no next
    state.  Greedy ties are broken uniformly at random, and exploration draws
    from ``rng``.
    """

    def __init__(self, n_actions: int, coder: TileCoder, config: SarsaConfig | None = None, *, seed=None) -> None:
        self.config = config if config is not None else SarsaConfig()
        self.coder = coder
        self.n_actions = n_actions
        self.w = np.zeros((n_actions, coder.n_features))
        self.e = np.zeros_like(self.w) if self.config.lam > 0 else None
        self.rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        self._last: tuple[int, np.ndarray] | None = None
        self._q_last = 0.0

    def q(self, tiles: np.ndarray) -> np.ndarray:
        """``Q(s, a)`` for every action from the active tiles of ``s``."""
        return self.w[:, tiles].sum(axis=1)

    def _select(self, q: np.ndarray) -> int:
        if self.rng.random() < self.config.epsilon:
            return int(self.rng.integers(self.n_actions))
        best = np.flatnonzero(q == q.max())
        return int(best[0]) if len(best) == 1 else int(self.rng.choice(best))

    def start_episode(self, state: Sequence[float]) -> int:
        """The first action of an episode from ``state``, ε-greedy; no update yet."""
        tiles = self.coder.tiles(state)
        q = self.q(tiles)
        a = self._select(q)
        if self.e is not None:
            self.e[:] = 0.0
        self._last, self._q_last = (a, tiles), float(q[a])
        return a

    def _update(self, delta: float) -> None:
        assert self._last is not None
        a, tiles = self._last
        step = self.config.alpha * delta / len(tiles)
        if self.e is None:
            self.w[a, tiles] += step  # the tiles of one state are distinct (one per tiling)
        else:
            self.e[a, tiles] = 1.0  # replacing traces
            self.w += step * self.e

    def step(self, reward: float, state: Sequence[float]) -> int:
        """Learn from ``reward`` and the new state, and return the next action."""
        tiles = self.coder.tiles(state)
        q = self.q(tiles)
        a = self._select(q)
        delta = reward + self.config.gamma * float(q[a]) - self._q_last
        self._update(delta)
        if self.e is not None:
            self.e *= self.config.gamma * self.config.lam
            for b in range(self.n_actions):
                if b != a:
                    self.e[b, tiles] = 0.0
        self._last, self._q_last = (a, tiles), float(self.q(tiles)[a])
        return a

    def end_episode(self, reward: float) -> None:
        """Learn from the last ``reward``; the episode has no next state."""
        if self._last is not None:
            self._update(reward - self._q_last)
        self._last = None
