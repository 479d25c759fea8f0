"""The one agent interface every learner and every environment of xol shares.

An agent senses an observation, reports the exact distribution it would
sample from (:meth:`Agent.policy`), samples an action from it with its own
``numpy.random.Generator`` and records the selection (:meth:`Agent.act`, or
:meth:`Agent.take` when an outside sampler chose the action), and learns when
the episode ends in a reward or a penalty (:meth:`Agent.end_episode`).
Spec: ``spec/learners.md`` section *Agent interface* (AG-*); paper §2.1.

Glossary: ``s`` observation (the agent's state, I-7), ``row`` the index of
an observation in the agent's tables, ``a`` action, ``ai`` its index in the
action set, ``M`` the number of actions, ``trace`` the episode so far as
``(row, ai)`` rules.

What an agent is built from lives beside it, one idea a module: the
observation index (:mod:`xol.state_index`), the tables and their memory
accounting (:mod:`xol.tables`), and the credit a reward gives the rules of
the XoL learners (:mod:`xol.credit`).
"""

from __future__ import annotations

import enum
from collections.abc import Hashable
from dataclasses import dataclass, fields
from typing import Any, ClassVar

import numpy as np

from .credit import check_ratio
from .errors import ConfigError, ObservationError, SpecError, check_unit, check_whole, finite_positive, is_whole
from .selection import check_actions, sample, uniform
from .state_index import StateIndex
from .tables import grow_array, memory_report

__all__ = [
    "Outcome",
    "Agent",
    "AgentConfig",
    "stated_fields",
    "CreditConfig",
    "check_outcome",
    "make_rng",
]


class Outcome(str, enum.Enum):
    """How an episode ends: a reward or a penalty (AG-5, EPI-3).

    A ``str`` enum, so ``Outcome.REWARD == "reward"``.
    """

    #: The episode ended in a reward.
    REWARD = "reward"
    #: The episode ended in a penalty.
    PENALTY = "penalty"


def check_outcome(outcome: Any) -> Outcome:
    """Return ``outcome`` as an :class:`Outcome`; ``"reward"``/``"penalty"`` are accepted (AG-5)."""
    try:
        return Outcome(outcome)
    except ValueError:
        raise SpecError("AG-5", "an outcome must be 'reward' or 'penalty'", outcome) from None


def make_rng(seed: Any) -> np.random.Generator:
    """The agent's own generator: ``seed`` itself if a Generator, else ``default_rng(seed)`` (AG-7)."""
    if isinstance(seed, np.random.Generator):
        return seed
    if seed is not None and not (is_whole(seed) and seed >= 0):
        raise ConfigError("AG-7", "seed must be None, a whole number >= 0 or a numpy.random.Generator", seed)
    return np.random.default_rng(seed)


def stated_fields(config: Any) -> dict:
    """The fields that state a configuration dataclass, ``{name: value}`` in field order (REP-3a, KIND-1).

    Every field, except one marked ``metadata={"neutral": True}`` (an option
    added after results and vectors were published, whose default gives the
    behaviour of the code without it) while it holds its default.  The
    reproduction's digest and the conformance vectors record these, so an
    added option changes neither.

    >>> from xol import ImprovedPARPConfig
    >>> "kinds" in stated_fields(ImprovedPARPConfig()), "kinds" in stated_fields(ImprovedPARPConfig(kinds=("a",)))
    (False, True)
    """
    return {
        f.name: getattr(config, f.name)
        for f in fields(config)
        if not (f.metadata.get("neutral") and getattr(config, f.name) == f.default)
    }


@dataclass(frozen=True)
class AgentConfig:
    """Base of the learners' frozen configurations; subclasses validate in ``__post_init__``."""

    def replace(self, **changes: Any) -> AgentConfig:
        """A copy with some fields changed (and validated again)."""
        names = {f.name for f in fields(self)}
        unknown = set(changes) - names
        if unknown:
            raise ConfigError("AG-9", f"unknown configuration field(s) for {type(self).__name__}", sorted(unknown))
        return type(self)(**{**{n: getattr(self, n) for n in names}, **changes})


@dataclass(frozen=True)
class CreditConfig(AgentConfig):
    """The Profit Sharing fields that every XoL learner's configuration shares (PSL-2, PS-4).

    Attributes
    ----------
    reward : float
        The reward magnitude ``R``, the credit of the rule just before the
        reward.  Default 1.0; must be finite and positive (a NaN is
        rejected here, AG-9).
    ratio : float or None
        The credits' common ratio, in (0, 1].  Default None: the rationality
        bound ``1 / (L + 1)`` (PS-4).
    competing : int or None
        ``L``, the number of rules competing with a rational one at a state.
        Default None: ``M - 1``.
    """

    reward: float = 1.0
    ratio: float | None = None
    competing: int | None = None

    def __post_init__(self) -> None:
        finite_positive(self.reward, "AG-9", "reward")
        if self.ratio is not None:
            check_unit(self.ratio, "PSL-2", "ratio", open_low=True)
        if self.competing is not None:
            check_whole(self.competing, "PSL-2", "competing (L)", error=ConfigError)


class Agent:
    """Base class of every learner: the interface of AG-1..AG-8.

    Parameters
    ----------
    actions : int or sequence
        The action set (SEL-1), or ``M`` for the actions ``0 .. M-1``.
    config : AgentConfig, optional
        The learner's frozen configuration; its class default if omitted.
    seed : None, int or numpy.random.Generator
        Where the agent's randomness comes from (AG-7).
    observations : None, int or sequence, optional
        The declared observation space (:class:`StateIndex`, AG-8).

    Attributes
    ----------
    actions : tuple
        The action set in its fixed order.
    config : AgentConfig
    rng : numpy.random.Generator
    index : StateIndex

    Notes
    -----
    Subclasses implement ``_distribution(row)`` (the policy at a row, a dict
    over the whole action set), ``_record(row, ai)`` (what a selection
    changes at once) and ``_learn(outcome, kind)`` (what the end of the
    episode in ``self._trace`` changes), plus ``_grow(capacity)`` and
    ``_tables()`` for their tables.
    """

    Config: ClassVar[type[AgentConfig]] = AgentConfig
    #: Short name used in tables and plots.
    name: ClassVar[str] = "agent"
    #: The per-rule tables, ``{attribute: (dtype, fill)}``: each is a
    #: ``(rows, M)`` numpy array grown with the observation index; a ``str``
    #: fill names the config field that holds the initial value.
    TABLES: ClassVar[dict[str, tuple[Any, Any]]] = {}

    def __init__(self, actions: Any, config: AgentConfig | None = None, seed: Any = None, *, observations: Any = None):
        if is_whole(actions):
            if actions < 1:
                raise SpecError("SEL-1", "the action set must not be empty", actions)
            actions = range(int(actions))
        self.actions: tuple = check_actions(actions)
        for a in self.actions:
            if a != a:  # RULE-2: a value not equal to itself, such as a NaN, is no action
                raise SpecError("RULE-2", "an action must be equal to itself (not a NaN)", a)
        self.n_actions = len(self.actions)
        self._action_index = {a: i for i, a in enumerate(self.actions)}
        if config is None:
            config = self.Config()
        if not isinstance(config, self.Config):
            raise ConfigError("AG-9", f"{type(self).__name__} needs a {self.Config.__name__}", config)
        self.config = config
        if isinstance(config, CreditConfig):
            self.ratio = check_ratio(config.ratio, config.competing, self.n_actions)
        self.rng = make_rng(seed)
        self.index = StateIndex(observations)
        self._trace: list[tuple[int, int]] = []
        #: The penalty kind given to the last :meth:`end_episode` (None for a reward or no kind).
        self.last_kind: Hashable | None = None
        self._capacity = 0
        self._uniform = uniform(self.actions)
        self._ensure(max(self.index.capacity, 0))

    # --- the interface (AG-1..AG-6) -----------------------------------------

    def reset_episode(self) -> None:
        """Start a new, empty episode, discarding the rules of an unfinished one (AG-1)."""
        self._trace = []

    def policy(self, observation: Hashable) -> dict:
        """The exact distribution ``{action: probability}`` that :meth:`act` samples from now (AG-2, SEL-6).

        Pure: it changes nothing, not even the observation index.
        """
        row = self.index.row(observation, create=False)
        if row is None or row >= self._capacity:
            return dict(self._uniform)
        return dict(self._distribution(row))

    def act(self, observation: Hashable) -> Hashable:
        """Sample an action from :meth:`policy` with the agent's generator and record it (AG-3, SEL-7).

        The draw is :func:`xol.sample`'s walk (one ``rng.random()``, first
        action whose cumulative probability exceeds it, zeros skipped, the
        last positive one if rounding runs past the end) without its checks
        of the distribution, which the agent built itself; the tests check
        that ``act`` returns what ``xol.sample(policy(obs), rng)`` returns.
        """
        row = self._row(observation)
        u = self.rng.random()
        cumulative, a = 0.0, None
        for b, p in self._distribution(row).items():
            if p > 0.0:
                cumulative += p
                a = b
                if u < cumulative:
                    break
        self._take(row, self._action_index[a])
        return a

    def act_spec(self, observation: Hashable) -> Hashable:
        """Spec form of :meth:`act`: literally ``sample(policy(observation), rng)``, then :meth:`take` (AG-3)."""
        a = sample(self.policy(observation), self.rng)
        self.take(observation, a)
        return a

    def take(self, observation: Hashable, action: Hashable) -> None:
        """Record ``action`` as the selection at ``observation``, exactly as :meth:`act` would (AG-4)."""
        row = self._row(observation)
        try:
            ai = self._action_index[action]
        except (KeyError, TypeError):
            raise ObservationError("AG-4", "the action is not in the action set", action) from None
        self._take(row, ai)

    def end_episode(self, outcome: Outcome | str, kind: Hashable | None = None) -> None:
        """End the episode with a reward or a penalty and learn from it (AG-5, EPI-3).

        Parameters
        ----------
        outcome : Outcome or {"reward", "penalty"}
        kind : hashable, optional
            The kind of penalty (e.g. ``"timeout"``); recorded in
            ``last_kind``, and not used by the learners of this module set.

        Raises
        ------
        SpecError
            AG-5 if no rule has been selected since the last outcome (EPI-2),
            or if ``outcome`` is neither reward nor penalty.
        """
        outcome = check_outcome(outcome)
        if not self._trace:
            raise SpecError(
                "AG-5", "end_episode with no episode under way (no action since the last outcome)", outcome.value
            )
        self.last_kind = kind
        self._learn(outcome, kind)
        self._trace = []

    def memory(self) -> dict:
        """The size of the learned state: ``{"entries", "bytes", "rules", "tables"}`` (AG-6).

        ``entries`` counts the cells of every table (an array's elements, a
        dict's items, a set's members), ``bytes`` is :func:`~xol.tables.nbytes` of all of
        them (spare rows allocated for growth included), ``rules`` is
        ``M`` times the observations held: every observation of a declared
        space, else those seen so far, not the rows allocated (L-1), and
        ``tables`` gives ``{name: {"entries", "bytes"}}``.
        """
        return memory_report([*self._tables(), ("index", self.index.tables())], self.index.capacity * self.n_actions)

    @property
    def episode(self) -> tuple:
        """The episode under way as ``(observation, action)`` rules (EPI-1)."""
        return tuple((self.index.observation(r), self.actions[ai]) for r, ai in self._trace)

    def rule(self, observation: Hashable, action: Hashable) -> tuple[int, int]:
        """The ``(row, ai)`` cell of a rule in the agent's tables, for introspection."""
        row = self.index.row(observation, create=False)
        if row is None:
            raise ObservationError("AG-8", "the agent has not seen this observation", observation)
        try:
            return row, self._action_index[action]
        except (KeyError, TypeError):
            raise ObservationError("AG-4", "the action is not in the action set", action) from None

    # --- helpers -----------------------------------------------------------

    def _row(self, observation: Hashable) -> int:
        row = self.index.row(observation)
        if row >= self._capacity:
            self._ensure(row + 1)
        return row

    def _ensure(self, rows: int) -> None:
        if rows <= self._capacity and self._capacity:
            return
        new = max(rows, 1) if self.index.declared else max(rows, 2 * self._capacity, 16)
        self._grow(new)
        self._capacity = new

    def _take(self, row: int, ai: int) -> None:
        self._trace.append((row, ai))
        self._record(row, ai)

    def _states_rows(self) -> list[int]:
        """The distinct rows of the episode, in first-visit order."""
        return list(dict.fromkeys(r for r, _ in self._trace))

    def tables_changed(self) -> None:
        """Call after writing one of the agent's tables in place (e.g. loading saved values into it).

        A learner that keeps derived data beside its tables for speed
        (:class:`xol.fast_paths.FastTables`) rebuilds it; replacing a table
        by assigning the attribute needs no call.  The default does nothing.
        """

    # --- for subclasses ------------------------------------------------------

    def _grow(self, capacity: int) -> None:
        """Resize the tables of ``TABLES`` to ``capacity`` rows (new rows blank)."""
        for name, (dtype, fill) in self.TABLES.items():
            fill = getattr(self.config, fill) if isinstance(fill, str) else fill
            setattr(self, name, grow_array(getattr(self, name, None), capacity, self.n_actions, dtype, fill))

    def _tables(self) -> list[tuple[str, Any]]:
        """``(name, table)`` for every part of the learned state."""
        return [(name, getattr(self, name)) for name in self.TABLES]

    def _distribution(self, row: int) -> dict:
        return self._uniform

    def _record(self, row: int, ai: int) -> None:
        pass

    def _learn(self, outcome: Outcome, kind: Hashable | None) -> None:
        pass

    def __repr__(self) -> str:
        return f"{type(self).__name__}(actions={self.actions!r}, config={self.config!r})"
