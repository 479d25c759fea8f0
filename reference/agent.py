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
"""

from __future__ import annotations

import enum
import numbers
import sys
from collections.abc import Hashable, Sequence
from dataclasses import dataclass, fields
from typing import Any, ClassVar

import numpy as np

from .errors import (  # noqa: F401  (check_unit, finite_positive: re-exported for older imports)
    ConfigError, ObservationError, SpecError, check_float, check_magnitude, check_real, check_unit, finite_positive,
)
from .profit_sharing import ps_credits, rational_ratio
from .rationality import rational_rules
from .selection import check_actions, sample, uniform

__all__ = [
    "Outcome",
    "Agent",
    "AgentConfig",
    "CreditConfig",
    "StateIndex",
    "check_outcome",
    "make_rng",
    "finite_positive",
    "check_unit",
    "check_ratio",
    "nbytes",
    "UNCLASSIFIED",
    "IRRATIONAL",
    "RATIONAL",
    "classify_reward_episode",
    "rules_where",
    "add_credits",
]

#: The values of a learner's ``cls`` table (RAT-4).
UNCLASSIFIED, IRRATIONAL, RATIONAL = 0, 1, 2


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
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0):
        raise ConfigError("AG-7", "seed must be None, a whole number >= 0 or a numpy.random.Generator", seed)
    return np.random.default_rng(seed)


def nbytes(obj: Any, _seen: set | None = None) -> int:
    """Bytes held by ``obj`` and every container and number reachable from it, each counted once.

    numpy arrays count their buffer (``nbytes``) plus the array header; dicts,
    sets, lists and tuples count themselves (``sys.getsizeof``) and their
    items.  This is the agents' own accounting (AG-6); ``xol compare`` checks
    it with :mod:`tracemalloc`.
    """
    seen = set() if _seen is None else _seen
    stack = [obj]
    total = 0
    while stack:
        o = stack.pop()
        if id(o) in seen:
            continue
        seen.add(id(o))
        if isinstance(o, np.ndarray):
            total += sys.getsizeof(o) + (o.nbytes if o.base is not None else 0)
            continue
        total += sys.getsizeof(o)
        if isinstance(o, dict):
            stack.extend(o.keys())
            stack.extend(o.values())
        elif isinstance(o, (set, frozenset, list, tuple)):
            stack.extend(o)
    return total


class StateIndex:
    """Maps observations to table rows, and checks them against the declared space (AG-8).

    Parameters
    ----------
    observations : None, int or sequence
        ``None``: any hashable observation, rows made on first sight.  An int
        ``n``: the observations are the integers ``0 .. n-1`` and the row is the
        observation itself.  A sequence: exactly those observations, rows in
        its order.
    """

    def __init__(self, observations: Any = None) -> None:
        self.declared = observations is not None
        self._identity = 0
        self._rows: dict[Hashable, int] = {}
        self._obs: list[Hashable] = []
        if observations is None:
            return
        if isinstance(observations, numbers.Integral) and not isinstance(observations, bool):
            if observations < 1:
                raise ConfigError("AG-8", "the number of observations must be at least 1", observations)
            self._identity = int(observations)
            return
        if isinstance(observations, (str, bytes)) or not isinstance(observations, Sequence):
            raise ConfigError("AG-8", "observations must be None, a count or a sequence", observations)
        for s in observations:
            try:
                hash(s)
            except TypeError:
                raise ConfigError("RULE-2", "an observation must be hashable", s) from None
            if s != s:
                raise ConfigError("RULE-2", "an observation must be equal to itself (not a NaN)", s)
            if s in self._rows:
                raise ConfigError("AG-8", "the observation space has a duplicate", s)
            self._rows[s] = len(self._obs)
            self._obs.append(s)
        if not self._obs:
            raise ConfigError("AG-8", "the observation space must not be empty", list(observations))

    @property
    def capacity(self) -> int:
        """Rows that tables must hold now: the declared size, or the observations seen."""
        return self._identity or len(self._obs)

    def row(self, s: Hashable, create: bool = True) -> int | None:
        """The row of ``s``; ``None`` for an undeclared space's unseen ``s`` when not ``create``.

        Raises
        ------
        ObservationError
            AG-8 if ``s`` lies outside the declared space.
        """
        if self._identity:
            if type(s) is int and 0 <= s < self._identity:  # the common case, fast
                return s
            if isinstance(s, numbers.Integral) and not isinstance(s, bool) and 0 <= s < self._identity:
                return int(s)
            raise ObservationError("AG-8", f"observation outside the declared space 0..{self._identity - 1}", s)
        try:
            r = self._rows.get(s)
        except TypeError:
            raise ObservationError("RULE-2", "an observation must be hashable", s) from None
        if r is not None:
            return r
        if self.declared:
            raise ObservationError("AG-8", "observation outside the declared space", s)
        if s != s:  # a NaN would be a new state at every step (RULE-2)
            raise ObservationError("RULE-2", "an observation must be equal to itself (not a NaN)", s)
        if not create:
            return None
        self._rows[s] = r = len(self._obs)
        self._obs.append(s)
        return r

    def observation(self, row: int) -> Hashable:
        """The observation of a row."""
        return row if self._identity else self._obs[row]

    def tables(self) -> list:
        """The containers this index holds, for memory accounting (empty for a count)."""
        return [] if self._identity else [self._rows, self._obs]


@dataclass(frozen=True)
class AgentConfig:
    """Base of the learners' frozen configurations; subclasses validate in ``__post_init__``."""

    def replace(self, **changes: Any) -> "AgentConfig":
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
        c = self.competing
        if c is not None and (isinstance(c, bool) or not isinstance(c, numbers.Integral) or c < 0):
            raise ConfigError("PSL-2", "competing (L) must be a whole number >= 0", c)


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
        if isinstance(actions, numbers.Integral) and not isinstance(actions, bool):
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
            raise SpecError("AG-5", "end_episode with no episode under way (no action since the last outcome)",
                            outcome.value)
        self.last_kind = kind
        self._learn(outcome, kind)
        self._trace = []

    def memory(self) -> dict:
        """The size of the learned state: ``{"entries", "bytes", "rules", "tables"}`` (AG-6).

        ``entries`` counts the cells of every table (an array's elements, a
        dict's items, a set's members), ``bytes`` is :func:`nbytes` of all of
        them (spare rows allocated for growth included), ``rules`` is
        ``M`` times the observations held: every observation of a declared
        space, else those seen so far, not the rows allocated (L-1), and
        ``tables`` gives ``{name: {"entries", "bytes"}}``.
        """
        seen: set = set()
        tables = {}
        for name, table in [*self._tables(), ("index", self.index.tables())]:
            tables[name] = {"entries": _entries(table), "bytes": nbytes(table, seen)}
        return {
            "entries": sum(t["entries"] for t in tables.values()),
            "bytes": sum(t["bytes"] for t in tables.values()),
            "rules": self.index.capacity * self.n_actions,
            "tables": tables,
        }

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


def _entries(table: Any) -> int:
    if isinstance(table, np.ndarray):
        return int(table.size)
    if isinstance(table, dict):
        return sum(_entries(v) if isinstance(v, (dict, set, list)) else 1 for v in table.values())
    if isinstance(table, (set, frozenset)):
        return len(table)
    if isinstance(table, list):
        return sum(_entries(v) if isinstance(v, (dict, set, list, np.ndarray)) else 1 for v in table)
    return 1


def grow_array(array: np.ndarray | None, rows: int, n_actions: int, dtype: Any, fill: Any = 0) -> np.ndarray:
    """``array`` copied into a ``(rows, n_actions)`` array, new rows set to ``fill``."""
    new = np.full((rows, n_actions), fill, dtype=dtype)
    if array is not None:
        new[: array.shape[0]] = array
    return new


# --- tables shared by the XoL learners ----------------------------------------


def check_ratio(ratio: Any, competing: Any, n_actions: int) -> float:
    """The PS ratio: ``ratio`` if given, else ``rational_ratio(L)`` with ``L = M - 1`` by default (PSL-2, PS-4)."""
    if ratio is not None:
        return check_unit(ratio, "PSL-2", "ratio", open_low=True)
    L = n_actions - 1 if competing is None else competing
    return rational_ratio(L)


def classify_reward_episode(cls: np.ndarray, trace: Sequence[tuple[int, int]]) -> list[tuple[tuple[int, int], int, int]]:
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


def rules_where(rows: Sequence[int], mask: np.ndarray) -> set[tuple[int, int]]:
    """The rules ``(rows[i], ai)`` where ``mask[i, ai]`` is true (``mask`` has one line per row)."""
    hit_rows, hit_actions = np.nonzero(mask)
    return {(rows[i], a) for i, a in zip(hit_rows.tolist(), hit_actions.tolist())}


def add_credits(weights: np.ndarray, trace: Sequence[tuple[int, int]], magnitude: float, ratio: float) -> None:
    """PS reinforcement of a weight table by one episode (PS-5): each position's credit is added."""
    credits = ps_credits(len(trace), magnitude, ratio)
    rows, ais = zip(*trace)
    np.add.at(weights, (np.asarray(rows), np.asarray(ais)), np.asarray(credits))
