"""Generated worlds: seeded random MDPs and POMDPs with reward, penalty and trap states.

A world has ``N`` hidden states and ``M`` actions.  Each *free* state's action
leads to ``branching`` distinct successors with Dirichlet(1) probabilities.
Entering a *reward* or *penalty* state ends the episode with that outcome.
From a *trap* state every action leads only to traps and penalty states, so
the penalty cannot be avoided there.  A POMDP aliases the ``N`` states onto
``K < N`` observations.  Every free state can reach a reward state, through
a chain the generator builds in.  Spec ``spec/worlds.md`` (WLD-*).

The world is plain data, as Gymnasium's toy-text models are:
``P[s][a] = ((p, s2), ...)``, the state kinds, the observation of each state;
:attr:`World.graph` is the same as a ``networkx.MultiDiGraph`` with one edge
per ``(s, a, s2)``, keyed by the action; :class:`WorldEnv` is the Gymnasium
environment.

Glossary: ``s`` hidden state, ``o`` observation, ``a`` action, ``b``
branching.
"""

from __future__ import annotations

import bisect
from collections.abc import Hashable
from dataclasses import dataclass, field
from functools import cached_property

import gymnasium as gym
import networkx as nx
import numpy as np

from xol.agent import Agent
from xol.errors import ConfigError, check_whole

__all__ = [
    "World",
    "WorldConfig",
    "generate_world",
    "ps_minus_world",
    "WorldEnv",
    "run_trial",
    "KINDS",
    "FREE",
    "REWARD",
    "PENALTY",
    "TRAP",
]

#: The name of a kind of state (WLD-2): free, reward (entering it ends the episode with a reward),
#: penalty (ends it with a penalty) or trap (leads only to traps and penalty states).
FREE, REWARD, PENALTY, TRAP = "free", "reward", "penalty", "trap"
#: The kinds of state (WLD-2).
KINDS = (FREE, REWARD, PENALTY, TRAP)


@dataclass(frozen=True)
class WorldConfig:
    """Parameters of :func:`generate_world` (WLD-1).

    Attributes
    ----------
    n_states : int
        ``N``, hidden states, at least 3.  Default 20.
    n_actions : int
        ``M``, at least 1.  Default 4.
    branching : int
        Successors of each free rule, 1 .. N.  Default 3.
    n_reward : int
        Reward states, at least 1.  Default 1.
    n_penalty : int
        Penalty states, at least 1.  Default 1.
    n_traps : int
        Trap states, at least 0.  Default 0.
    n_observations : int or None
        ``K``: None (default) for an MDP, whose observation is the state;
        ``K < N`` for a POMDP.
    """

    n_states: int = 20
    n_actions: int = 4
    branching: int = 3
    n_reward: int = 1
    n_penalty: int = 1
    n_traps: int = 0
    n_observations: int | None = None

    def __post_init__(self) -> None:
        n = check_whole(self.n_states, "WLD-1", "n_states", low=3, error=ConfigError)
        check_whole(self.n_actions, "WLD-1", "n_actions", low=1, error=ConfigError)
        b = check_whole(self.branching, "WLD-1", "branching", low=1, error=ConfigError)
        if b > n:
            raise ConfigError("WLD-1", "branching must not exceed n_states", self.branching)
        special = sum(
            check_whole(getattr(self, name), "WLD-1", name, low=low, error=ConfigError)
            for name, low in (("n_reward", 1), ("n_penalty", 1), ("n_traps", 0))
        )
        if special >= n:
            raise ConfigError("WLD-1", "reward, penalty and trap states must leave a free state", special)
        if self.n_observations is not None:
            k = check_whole(self.n_observations, "WLD-1", "n_observations", low=1, error=ConfigError)
            if k >= n:
                raise ConfigError("WLD-1", "a POMDP needs fewer observations than states (K < N)", k)


@dataclass(frozen=True, eq=False)
class World:
    """A generated world as plain data (WLD-2..WLD-6).

    Attributes
    ----------
    config : WorldConfig
    P : tuple
        ``P[s][a]`` is a tuple of ``(probability, successor)``; empty for
        reward and penalty states, which end the episode.
    kind : tuple of str
        The kind of each state (:data:`KINDS`).
    observation : tuple of int
        The observation of each state (the state itself in an MDP).
    start : int
        The state every episode starts in (a free state).
    seed : int or None
        The generator's seed.
    """

    config: WorldConfig
    P: tuple
    kind: tuple
    observation: tuple
    start: int
    seed: int | None = None
    _succ: list = field(default_factory=list, repr=False)
    _cum: list = field(default_factory=list, repr=False)

    def __post_init__(self) -> None:
        for rules in self.P:
            self._succ.append([[s2 for _, s2 in moves] for moves in rules])
            self._cum.append([np.cumsum([p for p, _ in moves]).tolist() for moves in rules])

    @property
    def n_states(self) -> int:
        """The number of states of the world."""
        return self.config.n_states

    @property
    def n_actions(self) -> int:
        """The number of actions, the same at every state."""
        return self.config.n_actions

    @property
    def n_observations(self) -> int:
        """The number of observations: ``n_states`` in an MDP, fewer in a POMDP."""
        return self.config.n_observations or self.config.n_states

    def step(self, s: int, a: int, u: float) -> int:
        """The successor of ``(s, a)`` for a uniform draw ``u`` in [0, 1): inverse CDF (WLD-4)."""
        cum = self._cum[s][a]
        i = bisect.bisect_right(cum, u)
        return self._succ[s][a][min(i, len(cum) - 1)]

    def outcome(self, s: int) -> str | None:
        """``"reward"`` or ``"penalty"`` if entering ``s`` ends the episode, else None (WLD-3)."""
        k = self.kind[s]
        return k if k in (REWARD, PENALTY) else None

    @cached_property
    def graph(self) -> nx.MultiDiGraph:
        """The world as a graph: node attributes ``kind`` and ``observation``; one edge per
        ``(s, a, s2)``, keyed by ``a``, with attribute ``p`` (WLD-2)."""
        g = nx.MultiDiGraph(n_actions=self.n_actions, start=self.start)
        for s in range(self.n_states):
            g.add_node(s, kind=self.kind[s], observation=self.observation[s])
        for s, rules in enumerate(self.P):
            for a, moves in enumerate(rules):
                for p, s2 in moves:
                    g.add_edge(s, s2, key=a, p=p)
        return g


def generate_world(config: WorldConfig | None = None, seed: int | None = None, **fields_) -> World:
    """A random world, the same for the same config and seed (WLD-1..WLD-7).

    Parameters
    ----------
    config : WorldConfig, optional
        Or give its fields as keyword arguments.
    seed : int, optional
        Seed of ``numpy.random.default_rng``.

    Returns
    -------
    World

    Notes
    -----
    State 0 is the start.  States ``1 .. N-1`` are shuffled, and the first of
    them become reward, penalty and trap states in that order.  A free
    state's rule draws ``branching`` distinct successors among all states
    (itself included) and Dirichlet(1) probabilities.  Then the free states,
    in a random order starting at 0, form a chain ending in a reward state:
    for each link a random action's first successor is replaced by the next
    link (if it was not among the successors already), so each free state
    reaches a reward with positive probability (WLD-5).  A trap's rule draws
    its successors among the traps and the penalty states and always
    includes a penalty state (WLD-6).

    Examples
    --------
    >>> w = generate_world(n_states=6, n_actions=2, branching=2, seed=1)
    >>> w.kind.count("reward"), w.kind.count("penalty"), w.kind[w.start]
    (1, 1, 'free')
    >>> all(abs(sum(p for p, _ in w.P[s][a]) - 1) < 1e-12 for s in range(6) if w.P[s] for a in range(2))
    True
    """
    if config is None:
        config = WorldConfig(**fields_)
    elif fields_:
        raise ConfigError("WLD-1", "give a WorldConfig or its fields, not both", sorted(fields_))
    cfg = config
    rng = np.random.default_rng(seed)
    n, m, b = cfg.n_states, cfg.n_actions, cfg.branching
    others = (1 + rng.permutation(n - 1)).tolist()
    kind = [FREE] * n
    cut = [cfg.n_reward, cfg.n_reward + cfg.n_penalty, cfg.n_reward + cfg.n_penalty + cfg.n_traps]
    rewards, penalties, traps = others[: cut[0]], others[cut[0] : cut[1]], others[cut[1] : cut[2]]
    for s in rewards:
        kind[s] = REWARD
    for s in penalties:
        kind[s] = PENALTY
    for s in traps:
        kind[s] = TRAP
    free = [0] + others[cut[2] :]

    succ: list[list[list[int]]] = [[[] for _ in range(m)] if kind[s] in (FREE, TRAP) else [] for s in range(n)]
    for s in free:
        for a in range(m):
            succ[s][a] = rng.choice(n, size=b, replace=False).tolist()
    trap_targets = np.array(sorted(traps + penalties))
    for s in traps:
        for a in range(m):
            k = min(b, len(trap_targets))
            chosen = rng.choice(trap_targets, size=k, replace=False).tolist()
            if not any(kind[t] == PENALTY for t in chosen):
                chosen[0] = int(rng.choice(penalties))
            succ[s][a] = chosen
    # The chain to a reward (WLD-5): free states in random order, 0 first.
    chain = [0] + [free[1:][i] for i in rng.permutation(len(free) - 1).tolist()] + [int(rng.choice(rewards))]
    for here, there in zip(chain, chain[1:]):
        a = int(rng.integers(m))
        if there not in succ[here][a]:
            succ[here][a][0] = there

    P = []
    for s in range(n):
        rules = []
        for a in range(len(succ[s])):
            probs = rng.dirichlet(np.ones(len(succ[s][a]))).tolist()
            rules.append(tuple(zip(probs, succ[s][a])))
        P.append(tuple(rules))
    if cfg.n_observations is None:
        observation = list(range(n))
    else:  # WLD-7: every observation is used; the rest are drawn uniformly
        k = cfg.n_observations
        order = rng.permutation(n).tolist()
        observation = [0] * n
        for i, s in enumerate(order):
            observation[s] = i if i < k else int(rng.integers(k))
    return World(config=cfg, P=tuple(P), kind=tuple(kind), observation=tuple(observation), start=0, seed=seed)


def ps_minus_world(chain: int = 6, short_risk: float = 0.1, long_risk: float = 0.9) -> World:
    """The world of the paper's §2.2 argument against PAPS's PS[-] selection (WLD-13).

    From the start ``x`` (state 0), action 0 ends the trial at once: a
    penalty with probability ``short_risk``, else a reward.  Action 1 enters
    a chain of ``chain`` states (1 .. chain) that every action walks along;
    the last ends in a penalty with probability ``long_risk``, else a reward.
    Both rules at ``x`` come to be judged penalty rules; PS[-] reinforces
    action 1 by only ``ratio**chain`` per penalty, so PAPS's least-PS[-] rule
    is the risky one, while the penalty level says action 0 is the safe one.
    State ``chain + 1`` is the reward state and ``chain + 2`` the penalty state.

    >>> w = ps_minus_world(chain=2)
    >>> w.P[0][0], w.P[0][1], [(round(p, 2), s2) for p, s2 in w.P[2][1]]
    (((0.9, 3), (0.1, 4)), ((1.0, 1),), [(0.1, 3), (0.9, 4)])
    """
    n = chain + 3
    reward, penalty = chain + 1, chain + 2
    P: list[tuple[tuple[tuple[float, int], ...], ...]] = [
        ((((1 - short_risk), reward), (short_risk, penalty)), ((1.0, 1),))
    ]
    for i in range(1, chain + 1):
        moves = ((1.0, i + 1),) if i < chain else ((1 - long_risk, reward), (long_risk, penalty))
        P.append((moves, moves))
    P += [(), ()]
    kind = (FREE,) * (chain + 1) + (REWARD, PENALTY)
    return World(
        config=WorldConfig(n_states=n, n_actions=2, branching=2),
        P=tuple(P),
        kind=kind,
        observation=tuple(range(n)),
        start=0,
    )


class WorldEnv(gym.Env):
    """A generated world as a Gymnasium environment (WLD-8).

    Description
        The agent starts in ``world.start`` and moves by ``world.P`` until it
        enters a reward or a penalty state.
    Action Space
        ``Discrete(M)``.
    Observation Space
        ``Discrete(K)``: the observation of the hidden state (the state
        itself in an MDP).
    Rewards
        +1.0 on entering a reward state, -1.0 on entering a penalty state, 0
        otherwise.  ``info["outcome"]`` is ``"reward"``, ``"penalty"`` or None.
    Episode End
        Terminated on entering a reward or penalty state; truncated after
        ``max_steps`` steps (``info["outcome"]`` None: the runner decides what
        a timeout is, WLD-9).
    Arguments
        ``world``; ``max_steps`` (default ``10 * N``).
    """

    #: Gymnasium's environment metadata: no render modes (the environment has no ``render``).
    metadata = {"render_modes": []}

    def __init__(self, world: World, max_steps: int | None = None):
        self.world = world
        self.max_steps = (
            10 * world.n_states
            if max_steps is None
            else check_whole(max_steps, "WLD-1", "max_steps", low=1, error=ConfigError)
        )
        self.action_space = gym.spaces.Discrete(world.n_actions)
        self.observation_space = gym.spaces.Discrete(world.n_observations)
        self.state = world.start
        self.steps = 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode at the world's start state; returns its observation and ``{"state": s}`` (WLD-8)."""
        super().reset(seed=seed)
        self.state, self.steps = self.world.start, 0
        return self.world.observation[self.state], {"state": self.state}

    def step(self, action):
        """Take ``action``: the successor is drawn from the env's generator (WLD-4).

        A reward or penalty state terminates, ``max_steps`` truncates (WLD-8).
        """
        if not self.action_space.contains(action):
            raise ConfigError("WLD-8", "action outside the action space", action)
        self.state = self.world.step(self.state, int(action), float(self.np_random.random()))
        self.steps += 1
        outcome = self.world.outcome(self.state)
        reward = {REWARD: 1.0, PENALTY: -1.0}.get(outcome, 0.0)
        truncated = outcome is None and self.steps >= self.max_steps
        info = {"state": self.state, "outcome": outcome}
        return self.world.observation[self.state], reward, outcome is not None, truncated, info


def run_trial(
    world: World, agent: Agent, rng: np.random.Generator, max_steps: int, timeout: Hashable = "timeout"
) -> tuple[str, int]:
    """One trial of ``agent`` in ``world``, the fast loop without Gymnasium (WLD-9).

    The agent acts from the start until it enters a reward or penalty state,
    which ends its episode with that outcome, or until ``max_steps`` steps,
    which end it with a penalty of kind ``timeout`` (the paper's TimeOut,
    §4.1).  ``rng`` drives the world only; the agent uses its own.

    Returns
    -------
    (outcome, steps)
        ``outcome`` is ``"reward"``, ``"penalty"`` or ``"timeout"``.
    """
    obs, step, outcome_of = world.observation, world.step, world.outcome
    s = world.start
    agent.reset_episode()
    for t in range(1, max_steps + 1):
        # The agent's actions are the world's action numbers (its action set is range(M)).
        s = step(s, agent.act(obs[s]), rng.random())  # type: ignore[arg-type]
        outcome = outcome_of(s)
        if outcome is not None:
            agent.end_episode(outcome)
            return outcome, t
    agent.end_episode("penalty", kind=timeout)
    return "timeout", max_steps
