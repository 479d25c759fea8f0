"""The training loop: any discrete Gymnasium environment, any XoL learner (GYM-1 … GYM-6).

Each environment step is mapped to an outcome (:mod:`xol.sim.gym.outcomes`);
each outcome ends the agent's episode at once, also in the middle of the
environment's episode, and the agent's next action starts a new one
(EPI-3, GYM-4).  An environment episode that ends with no outcome (a time
limit, a draw) discards the agent's unfinished episode (AG-1).

Seeds: ``train(..., seed=s)`` resets the environment with ``seed=s`` at its
first episode and unseeded after that, so the environment's own generator
runs on through the whole run (GYM-6).  The loop draws no random number
itself; the agent draws from its own generator, which you seed when you
build it (AG-7).  Same agent seed, same ``seed``: the same log, bit for bit.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import gymnasium

from xol.agent import Agent, Outcome
from xol.errors import ConfigError, check_whole, is_whole
from xol.gamma_schedule import gamma_for_trial, schedule_of
from xol.improved_parp import ImprovedPARP

from .log import TrainingLog
from .outcomes import normalize, sparse
from .presets import PRESETS
from .spaces import action_set, declared_observations, observation_reader

__all__ = ["train", "run_episode", "make_agent", "default_outcome", "EpisodeResult"]

OutcomeFn = Callable[[float, bool, bool, Any], Any]


@dataclass(frozen=True)
class EpisodeResult:
    """One environment episode as :func:`run_episode` saw it.

    Attributes
    ----------
    ending : str
        ``"reward"``, ``"penalty"``, ``"truncated"`` or ``"none"`` (GYM-5).
    ret : float
        The sum of the environment's rewards.
    steps : int
    penalty_kinds : tuple
        The kind of each penalty that ended an agent episode, in order.
    """

    ending: str
    ret: float
    steps: int
    penalty_kinds: tuple


def default_outcome(env: gymnasium.Env) -> OutcomeFn:
    """The mapping ``outcome=None`` stands for (GYM-3).

    The preset's (truncation discarded) if ``env.spec.id`` is a preset id
    (:data:`~xol.sim.gym.presets.PRESETS`), else :func:`~xol.sim.gym.outcomes.sparse`.
    """
    spec = getattr(env, "spec", None)
    env_id = getattr(spec, "id", None)
    if env_id in PRESETS:
        return PRESETS[env_id].outcome()
    return sparse()


def _prepare(agent: Agent, env: gymnasium.Env, outcome: OutcomeFn | None):
    # Any object with the agent interface (AG-1..AG-5) is driven, so a wrapper
    # around an xol.Agent (a recorder, a tee of two learners) trains as well.
    if (
        not isinstance(agent, Agent)
        and not all(callable(getattr(agent, name, None)) for name in ("act", "end_episode", "reset_episode"))
        or not hasattr(agent, "actions")
    ):
        raise ConfigError(
            "GYM-1", "the agent must be an xol.Agent (or have its actions, act, end_episode and reset_episode)", agent
        )
    read = observation_reader(env.observation_space)
    allowed = set(action_set(env.action_space))
    wrong = [a for a in agent.actions if not is_whole(a) or a not in allowed]
    if wrong:
        raise ConfigError(
            "GYM-1", f"the agent's actions must lie in the environment's action space {env.action_space}", wrong
        )
    mapping = default_outcome(env) if outcome is None else outcome
    if not callable(mapping):
        raise ConfigError("GYM-2", "outcome must be a function (reward, terminated, truncated, info)", outcome)
    return read, mapping


def _episode(agent: Agent, env: gymnasium.Env, read, mapping, seed) -> EpisodeResult:
    obs, _ = env.reset(seed=seed)
    agent.reset_episode()
    ret, steps, kinds = 0.0, 0, []
    while True:
        action = agent.act(read(obs))
        obs, reward, terminated, truncated, info = env.step(action)
        steps += 1
        ret += float(reward)
        outcome, kind = normalize(mapping(reward, terminated, truncated, info))
        if outcome is not None:  # GYM-4: every outcome ends the agent's episode (EPI-3)
            agent.end_episode(outcome, kind=kind)
            if outcome is Outcome.PENALTY:
                kinds.append(kind)
        if terminated or truncated:
            if outcome is None:  # ended with no outcome: the unfinished episode is discarded (AG-1)
                agent.reset_episode()
                ending = "none" if terminated else "truncated"
            else:
                ending = outcome.value
            return EpisodeResult(ending, ret, steps, tuple(kinds))


def run_episode(
    agent: Agent, env: gymnasium.Env, outcome: OutcomeFn | None = None, seed: int | None = None
) -> EpisodeResult:
    """Run one environment episode, reset with ``seed``, driving ``agent`` through its interface (GYM-4).

    Examples
    --------
    >>> from xol.sim.gym import make
    >>> env = make("CliffWalking-v1")
    >>> agent = make_agent(env, seed=0)
    >>> r = run_episode(agent, env, seed=0)
    >>> r.ending in ("reward", "truncated"), agent.episode
    (True, ())
    """
    read, mapping = _prepare(agent, env, outcome)
    return _episode(agent, env, read, mapping, seed)


def train(
    agent: Agent,
    env: gymnasium.Env,
    episodes: int,
    *,
    outcome: OutcomeFn | None = None,
    seed: int | None = None,
    progress: bool | None = None,
    gamma: Any = None,
) -> TrainingLog:
    """Train ``agent`` for ``episodes`` environment episodes of ``env`` (GYM-1 … GYM-6).

    Parameters
    ----------
    agent : xol.Agent
        Any learner; its actions must lie in ``env``'s ``Discrete`` action
        space (:func:`make_agent` builds one that fits).
    env : gymnasium.Env
        With a ``Discrete``, ``MultiDiscrete`` or ``Tuple``-of-``Discrete``
        observation space and a ``Discrete`` action space (GYM-1).
    episodes : int
        Environment episodes to run.
    outcome : callable, optional
        ``outcome(reward, terminated, truncated, info)`` returning
        ``"reward"``, ``"penalty"``, ``("penalty", kind)`` or None (GYM-2);
        default :func:`default_outcome` (GYM-3).
    seed : int, optional
        The environment's seed, given to its first ``reset`` (GYM-6).  The
        agent's randomness is its own: seed it when you build it.
    progress : bool, optional
        Show a tqdm progress bar on stderr; default: when stderr is a terminal.
    gamma : number, mapping or callable, optional
        Beyond the paper (GAM-4): a γ schedule, applied with the agent's
        ``set_gamma`` before each environment episode ``t``: a number or a
        per-kind mapping (constant), or ``f(t, outcomes)`` such as
        :func:`xol.gamma_schedule.linear`, ``outcomes`` the endings so far.
        Needs a learner with ``set_gamma`` (Improved PARP).

    Returns
    -------
    TrainingLog

    Examples
    --------
    >>> from xol.sim.gym import make
    >>> env = make("FrozenLake-v1", is_slippery=False)
    >>> log = train(make_agent(env, seed=1), env, 50, seed=0, progress=False)
    >>> len(log), log.outcomes[0] in ("reward", "penalty", "truncated")
    (50, True)
    """
    episodes = check_whole(episodes, "GYM-6", "episodes", error=ConfigError)
    schedule = None
    set_gamma: Callable[[Any], None] | None = None
    if gamma is not None:
        set_gamma = getattr(agent, "set_gamma", None)
        if not callable(set_gamma):
            raise ConfigError("GAM-4", f"a gamma schedule needs a learner with set_gamma, not {agent.name}", gamma)
        schedule = schedule_of(gamma)
    read, mapping = _prepare(agent, env, outcome)
    show = sys.stderr.isatty() if progress is None else bool(progress)
    bar = None
    if show:
        from tqdm.auto import tqdm

        bar = tqdm(
            total=episodes,
            desc=f"{agent.name} on {getattr(env.spec, 'id', None) or type(env).__name__}",
            unit="ep",
            file=sys.stderr,
        )
    log = TrainingLog(seed=seed)
    try:
        for i in range(episodes):
            if schedule is not None and set_gamma is not None:
                set_gamma(gamma_for_trial(schedule, i, log.outcomes))
            r = _episode(agent, env, read, mapping, seed if i == 0 else None)
            log.append(r.ending, r.ret, r.steps, len(r.penalty_kinds))
            if bar is not None:
                bar.update(1)
                if (i + 1) % 100 == 0 or i + 1 == episodes:
                    bar.set_postfix(success=f"{log.success_rate(last=100):.2f}", refresh=False)
    finally:
        if bar is not None:
            bar.close()
    return log


def make_agent(
    env: gymnasium.Env, learner: type[Agent] = ImprovedPARP, *, seed: Any = None, config: Any = None, **fields: Any
) -> Agent:
    """A learner whose actions and declared observations fit ``env`` (GYM-1, AG-8).

    ``fields`` build the learner's configuration (``gamma=0.5`` …) when
    ``config`` is not given.

    >>> from xol.sim.gym import make
    >>> env = make("Taxi-v4")
    >>> ag = make_agent(env, gamma=0.5, seed=0)
    >>> ag.actions, ag.config.gamma, ag.memory()["rules"]
    ((0, 1, 2, 3, 4, 5), 0.5, 3000)
    """
    if config is None and fields:
        config = learner.Config(**fields)
    elif fields:
        raise ConfigError("AG-9", "give config or configuration fields, not both", sorted(fields))
    return learner(
        action_set(env.action_space), config, seed, observations=declared_observations(env.observation_space)
    )
