"""The keepers' deciders: fixed policies, Sarsa, and the XoL learners on a discretised state (KEEP-15..KEEP-18).

A *decider* makes the decision of whichever keeper holds the ball (the
keepers share it, as in the Gymnasium env) and hears how the keepaway
episode goes:

- ``decide(state, holder, now)`` returns the action of keeper ``holder``
  at the state variables ``state`` (KEEP-6), ``now`` seconds into the
  episode;
- ``end(outcome, now)`` is told that the episode ended ``"taken"`` or
  ``"out"`` after ``now`` seconds.

The XoL learners (``xol.make_learner``) are tabular and episodic: they see a
:class:`Discretisation` of the state variables and learn when an *XoL
episode* ends in a reward or a penalty.  When that happens is the *outcome
mapping* (KEEP-16), a documented choice:

``"pass"``
    a reward when a pass is received: the keeper deciding now is not the
    one whose decision before was a pass; a penalty of kind ``"taken"`` or
    ``"out"`` when the keepaway episode ends.
``"survive"``
    a reward when ``reward_seconds`` of keepaway have passed since the XoL
    episode began (checked at each decision); the same penalties.

An XoL episode ends only at a decision (a reward) or at the end of the
keepaway episode (a penalty), so the learner's episode is never empty.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, cast

import numpy as np

from xol.errors import ConfigError, check_positive

from .config import KeepawayConfig
from .env import observation_space
from .policies import POLICIES, hand_coded_for
from .sarsa import TileCoder, TileSarsa, keepaway_widths

__all__ = [
    "Discretisation",
    "default_discretisation",
    "MAPPINGS",
    "FixedKeeper",
    "SarsaKeeper",
    "XolKeeper",
]

#: The outcome mappings of KEEP-16.
MAPPINGS = ("pass", "survive")


@dataclass(frozen=True)
class Discretisation:
    """Cut points per state variable: a state's observation is one integer (KEEP-17).

    Variable ``v`` falls in bin ``bisect_right(edges[v], x)`` (a value on a
    cut goes up); the observation is the bins read as a number in mixed radix,
    the first variable most significant, so the observations are exactly
    ``0 .. n_observations - 1``.  A variable with no cut points is ignored.

    Raises
    ------
    ConfigError
        ``KEEP-17`` if a variable's cut points are not finite and strictly
        ascending.
    """

    #: Ascending cut points of each state variable, in the order of KEEP-6.
    edges: tuple[tuple[float, ...], ...]

    def __post_init__(self) -> None:
        edges = tuple(tuple(float(x) for x in e) for e in self.edges)
        for v, e in enumerate(edges):
            if any(not math.isfinite(x) for x in e) or any(b <= a for a, b in zip(e, e[1:])):
                raise ConfigError("KEEP-17", f"the cut points of variable {v} must be finite and ascending", e)
        object.__setattr__(self, "edges", edges)
        radix = [len(e) + 1 for e in edges]
        place, places = 1, []
        for r in reversed(radix):
            places.append(place)
            place *= r
        object.__setattr__(self, "_places", tuple(reversed(places)))
        object.__setattr__(self, "_n", place)

    @property
    def n_observations(self) -> int:
        """The number of observations: the product of the bins of every variable."""
        return self._n  # type: ignore[attr-defined]

    def __call__(self, state: Sequence[float]) -> int:
        """The observation of ``state``."""
        if len(state) != len(self.edges):
            raise ConfigError("KEEP-17", f"a state has {len(self.edges)} variables", len(state))
        obs = 0
        for x, e, place in zip(state, self.edges, self._places):  # type: ignore[attr-defined]
            if e:
                obs += bisect.bisect_right(e, x) * place
        return obs


def default_discretisation(n_keepers: int = 3, n_takers: int = 2) -> Discretisation:
    """The documented discretisation of the state variables (KEEP-17): 972 observations in 3 vs 2.

    Only the variables the hand-coded policy reads, and two that warn of the
    region's edge and of the second taker, are cut; the cuts are the
    hand-coded policy's own 5 m and round numbers around them:

    - ``dist(K1, C)``: 7 m (the holder near the region's edge or not);
    - ``dist(K1, T1)``: 2.5 m and 5 m (the hand-coded policy holds beyond 5 m);
    - ``dist(K1, T2)``: 5 m (the second taker near or not), further takers ignored;
    - ``min_j dist(Ki, Tj)``: 2.5 m and 5 m (how open each teammate is);
    - ``min_j ang(Ki, K1, Tj)``: 15° and 30° (how open each teammate's lane is);
    - the teammates' distances from K1, every distance from the centre but
      K1's: ignored.
    """
    n, m = n_keepers, n_takers
    edges: list[tuple[float, ...]] = [(7.0,)]
    edges += [()] * (n - 1)  # dist(K1, Ki)
    edges += [(2.5, 5.0), (5.0,)] + [()] * (m - 2)  # dist(K1, Tj)
    edges += [()] * (n - 1) + [()] * m  # dist(Ki, C), dist(Tj, C)
    edges += [(2.5, 5.0)] * (n - 1)  # min_j dist(Ki, Tj)
    edges += [(15.0, 30.0)] * (n - 1)  # min_j ang(Ki, K1, Tj)
    return Discretisation(tuple(edges))


class FixedKeeper:
    """One of the fixed policies of KEEP-11 by name (``"random"``, ``"hold"``, ``"hand"``)."""

    def __init__(self, name: str, config: KeepawayConfig, rng: np.random.Generator) -> None:
        if name not in POLICIES:
            raise ConfigError("KEEP-11", f"a fixed policy is one of {sorted(POLICIES)}", name)
        self.policy = POLICIES[name]
        if name == "hand":
            self.policy = hand_coded_for(config.n_keepers, config.n_takers)
        self.rng = rng

    def decide(self, state: Sequence[float], holder: int, now: float) -> int:
        """The fixed policy's action for the holder's state variables (``holder`` and ``now`` unused)."""
        return int(self.policy(state, self.rng))

    def end(self, outcome: str, now: float) -> None:
        """Nothing: a fixed policy learns nothing from the episode's end."""


class SarsaKeeper:
    """The framework's SMDP Sarsa (KEEP-14): the reward of a decision is the seconds until the next one or the end."""

    def __init__(self, config: KeepawayConfig, rng: np.random.Generator, **sarsa: Any) -> None:
        from .sarsa import SarsaConfig

        cfg = SarsaConfig(**sarsa)
        coder = TileCoder(keepaway_widths(config.n_keepers), observation_space(config).high.tolist(), cfg.tilings)
        self.agent = TileSarsa(config.n_actions, coder, cfg, seed=rng)
        self._last: float | None = None

    def decide(self, state: Sequence[float], holder: int, now: float) -> int:
        """Sarsa's action; the reward of the previous decision is the seconds since it (SMDP, KEEP-14)."""
        if self._last is None:
            a = self.agent.start_episode(state)
        else:
            a = self.agent.step(now - self._last, state)
        self._last = now
        return a

    def end(self, outcome: str, now: float) -> None:
        """End Sarsa's episode: the last decision's reward is the seconds until the end."""
        if self._last is not None:
            self.agent.end_episode(now - self._last)
        self._last = None


class XolKeeper:
    """An XoL learner of ``xol.make_learner`` deciding on a :class:`Discretisation`, with an outcome mapping.

    Parameters
    ----------
    learner : str
        A key of ``xol.LEARNERS`` (``"improved_parp"``, ``"paps"``, ``"q_learning"``, ...).
    config : KeepawayConfig
    rng : numpy.random.Generator
        The learner's generator.
    mapping : {"pass", "survive"}
        When an XoL episode ends (KEEP-16, module docstring).
    reward_seconds : float
        The ``"survive"`` mapping's reward period, 4 s by default (about
        twice always-hold's episode).
    discretisation : Discretisation, optional
        :func:`default_discretisation` if omitted.
    **learner_config
        Passed to ``xol.make_learner`` (for example ``kinds=("taken", "out")``).

    Raises
    ------
    ConfigError
        ``KEEP-16`` for an unknown mapping or a non-positive ``reward_seconds``.
    """

    def __init__(
        self,
        learner: str,
        config: KeepawayConfig,
        rng: np.random.Generator,
        *,
        mapping: str = "pass",
        reward_seconds: float = 4.0,
        discretisation: Discretisation | None = None,
        **learner_config: Any,
    ) -> None:
        import xol

        if mapping not in MAPPINGS:
            raise ConfigError("KEEP-16", f"the outcome mapping is one of {MAPPINGS}", mapping)
        self.mapping = mapping
        self.reward_seconds = check_positive(reward_seconds, "KEEP-16", "reward_seconds")
        self.discretise = (
            discretisation if discretisation is not None else default_discretisation(config.n_keepers, config.n_takers)
        )
        self.agent = xol.make_learner(
            learner, config.n_actions, seed=rng, observations=self.discretise.n_observations, **learner_config
        )
        #: XoL episodes ended in a reward and in a penalty of each kind.
        self.outcomes = {"reward": 0, "taken": 0, "out": 0}
        self._pending = False  # a rule selected since the last outcome
        self._began = 0.0  # when the XoL episode under way began
        self._passer: int | None = None  # the keeper whose last decision was a pass

    def decide(self, state: Sequence[float], holder: int, now: float) -> int:
        """The learner's action on the discretised state; first ends its XoL episode in a reward if the mapping
        says one was earned since the last decision (KEEP-16, KEEP-17)."""
        if self._pending:
            if self.mapping == "pass":
                earned = self._passer is not None and holder != self._passer
            else:
                earned = now - self._began >= self.reward_seconds
            if earned:
                self.agent.end_episode("reward")
                self.outcomes["reward"] += 1
                self._pending = False
        if not self._pending:
            self._began = now
        a = cast(int, self.agent.act(self.discretise(state)))  # the actions are 0 .. n_keepers - 1
        self._pending = True
        self._passer = holder if a != 0 else None
        return a

    def end(self, outcome: str, now: float) -> None:
        """End the XoL episode under way in a penalty of the outcome's kind, ``"taken"`` or ``"out"`` (KEEP-16)."""
        if self._pending:
            self.agent.end_episode("penalty", kind=outcome)
            self.outcomes[outcome] += 1
        self._pending = False
        self._passer = None
