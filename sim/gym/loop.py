"""The training loop: any discrete Gymnasium environment, any XoL learner (GYM-1 … GYM-12).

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

Nothing learned is lost (GYM-9): the log grows one entry per finished
environment episode, in a ``log=`` you pass or in a new one, and an
exception or a KeyboardInterrupt that ends the run carries it as its
``training_log``; the agent's unfinished episode is discarded first, so the
agent is left between episodes.  An episode that reaches ``max_steps``
steps (default :data:`DEFAULT_MAX_STEPS`) is ended as a truncation, with a
:class:`~xol.sim.gym.boundary.StepCapWarning` (GYM-10).  Every value the
environment returns is checked before anything acts on it (GYM-11,
:mod:`xol.sim.gym.boundary`).
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import gymnasium

from xol.agent import Agent, Outcome
from xol.errors import ConfigError, check_whole, is_whole
from xol.gamma_schedule import gamma_for_trial, schedule_of
from xol.improved_parp import ImprovedPARP
from xol.registry import check_config_fields

from .boundary import StepCapWarning, check_reset, check_step, env_name
from .log import TrainingLog
from .outcomes import normalize, sparse
from .presets import PRESETS
from .spaces import action_range, action_set, check_table_size, declared_observations, observation_reader

__all__ = ["train", "run_episode", "make_agent", "default_outcome", "EpisodeResult", "DEFAULT_MAX_STEPS"]

#: The step cap of an environment episode when ``max_steps`` is not given (GYM-10): fifty times
#: the largest limit Gymnasium registers (2,000; toy-text: 100 to 200), so it never ends an
#: episode that would end anyway, and low enough that an environment that never
#: ends costs about a second per episode, not a hang (measured: 0.3 s to 1.6 s for one capped
#: episode with each learner, Profit Sharing the slowest).
DEFAULT_MAX_STEPS = 100_000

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
    allowed = action_range(env.action_space)  # a range: Discrete(2**40) is never listed
    wrong = [a for a in agent.actions if not is_whole(a) or int(a) not in allowed]
    if wrong:
        raise ConfigError(
            "GYM-1", f"the agent's actions must lie in the environment's action space {env.action_space}", wrong
        )
    mapping = default_outcome(env) if outcome is None else outcome
    if not callable(mapping):
        raise ConfigError("GYM-2", "outcome must be a function (reward, terminated, truncated, info)", outcome)
    return read, mapping


def _check_max_steps(max_steps: Any) -> int | None:
    if max_steps is None:
        return None
    return check_whole(max_steps, "GYM-10", "max_steps", low=1, error=ConfigError)


def _check_seed(seed: Any) -> int | None:
    # Gymnasium's own rule (seeding.np_random): None or an int >= 0; a numpy integer is taken as its int.
    if seed is None:
        return None
    return check_whole(seed, "GYM-6", "seed (the environment's, None or an int >= 0)", error=ConfigError)


def _discard(agent: Agent, exc: BaseException) -> None:
    """Leave the agent between episodes after ``exc`` stopped one (GYM-9, AG-1)."""
    try:
        agent.reset_episode()
    except Exception as inner:  # keep the first error; say the agent may be left mid-episode
        exc.add_note(f"the agent's reset_episode failed too, so it may be left mid-episode: {inner!r}")


def _episode(agent: Agent, env: gymnasium.Env, read, mapping, seed, max_steps: int | None) -> EpisodeResult:
    name = env_name(env)
    try:
        obs = read(check_reset(env.reset(seed=seed), name))  # GYM-11: checked before the agent sees it
        agent.reset_episode()
        ret, steps, kinds = 0.0, 0, []
        while True:
            action = agent.act(obs)
            raw, reward, terminated, truncated, info = check_step(env.step(action), name)
            obs = read(raw)
            steps += 1
            ret += float(reward)
            if max_steps is not None and steps >= max_steps and not (terminated or truncated):
                truncated = True  # GYM-10: the cap is a truncation, to the outcome function as well
                warnings.warn(
                    StepCapWarning(
                        f"[GYM-10] an episode of {name} reached max_steps={max_steps} with neither terminated "
                        "nor truncated and was ended as a truncation; wrap the environment in "
                        "gymnasium.wrappers.TimeLimit or pass max_steps"
                    ),
                    stacklevel=3,
                )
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
    except BaseException as exc:  # KeyboardInterrupt too: the agent is left between episodes (GYM-9)
        _discard(agent, exc)
        raise


def run_episode(
    agent: Agent,
    env: gymnasium.Env,
    outcome: OutcomeFn | None = None,
    seed: int | None = None,
    *,
    max_steps: int | None = DEFAULT_MAX_STEPS,
) -> EpisodeResult:
    """Run one environment episode, reset with ``seed``, driving ``agent`` through its interface (GYM-4).

    ``max_steps`` caps the episode as in :func:`train` (GYM-10); on any
    exception the agent's unfinished episode is discarded before it
    propagates (GYM-9).

    Examples
    --------
    >>> from xol.sim.gym import make
    >>> env = make("CliffWalking-v1")
    >>> agent = make_agent(env, seed=0)
    >>> r = run_episode(agent, env, seed=0)
    >>> r.ending in ("reward", "truncated"), agent.episode
    (True, ())
    """
    seed, max_steps = _check_seed(seed), _check_max_steps(max_steps)
    read, mapping = _prepare(agent, env, outcome)
    return _episode(agent, env, read, mapping, seed, max_steps)


def _check_log(log: Any, seed: int | None) -> TrainingLog:
    if log is None:
        return TrainingLog(seed=seed)
    if not isinstance(log, TrainingLog):
        raise ConfigError("GYM-9", "log must be a TrainingLog (filled in place) or None", log)
    if not len(log):
        log.seed = seed
    return log


def _attach(exc: BaseException, log: TrainingLog) -> None:
    """Make the log of the finished episodes reachable from ``exc`` (GYM-9)."""
    try:
        exc.training_log = log  # type: ignore[attr-defined]
        exc.add_note(
            f"xol.sim.gym.train: the {len(log)} finished environment episodes are logged in this "
            "exception's training_log (GYM-9)"
        )
    except Exception:  # pragma: no cover - an exception type that takes no attributes
        pass


def train(
    agent: Agent,
    env: gymnasium.Env,
    episodes: int,
    *,
    outcome: OutcomeFn | None = None,
    seed: int | None = None,
    progress: bool | None = None,
    gamma: Any = None,
    max_steps: int | None = DEFAULT_MAX_STEPS,
    log: TrainingLog | None = None,
) -> TrainingLog:
    """Train ``agent`` for ``episodes`` environment episodes of ``env`` (GYM-1 … GYM-12).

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
        The environment's seed, given to its first ``reset`` (GYM-6): None
        or an ``int`` >= 0.  The agent's randomness is its own: seed it when
        you build it.
    progress : bool, optional
        Show a tqdm progress bar on stderr; default: when stderr is a terminal.
    gamma : number, mapping or callable, optional
        Beyond the paper (GAM-4): a γ schedule, applied with the agent's
        ``set_gamma`` before each environment episode ``t``: a number or a
        per-kind mapping (constant), or ``f(t, outcomes)`` such as
        :func:`xol.gamma_schedule.linear`, ``outcomes`` the endings so far.
        Needs a learner with ``set_gamma`` (Improved PARP).  ``t`` counts
        the entries of ``log``, so a run continued in a given log goes on
        with its schedule.
    max_steps : int or None, optional
        The step cap of an environment episode (GYM-10): a step that
        reaches it with neither ``terminated`` nor ``truncated`` is taken as
        truncated (the outcome function sees ``truncated=True``; with no
        outcome the episode ends ``"truncated"`` and the agent's episode is
        discarded) and a :class:`~xol.sim.gym.boundary.StepCapWarning` is
        issued.  Default :data:`DEFAULT_MAX_STEPS`; None: no cap.
    log : TrainingLog, optional
        Filled in place, one entry per finished environment episode, and
        returned (GYM-9); default a new one.  Pass your own to keep the
        entries whatever stops the run.

    Returns
    -------
    TrainingLog
        ``log`` if given.

    Raises
    ------
    ConfigError
        For a bad argument (GYM-1, GYM-2, GYM-6, GYM-9, GYM-10, GAM-4).
    xol.sim.gym.boundary.EnvError
        GYM-11 for a value the environment returned outside Gymnasium's
        API or its observation space.

    Notes
    -----
    Any exception that ends the run (a KeyboardInterrupt, the
    environment's own error, an :class:`~xol.sim.gym.boundary.EnvError`)
    carries the log of the finished episodes as its ``training_log``
    attribute (GYM-9).  The environment episode it interrupted is not
    logged, and the agent's unfinished episode is discarded with
    ``reset_episode`` before the exception leaves ``train``; agent episodes
    an outcome ended earlier in that environment episode stay learned.

    Examples
    --------
    >>> from xol.sim.gym import make
    >>> env = make("FrozenLake-v1", is_slippery=False)
    >>> log = train(make_agent(env, seed=1), env, 50, seed=0, progress=False)
    >>> len(log), log.outcomes[0] in ("reward", "penalty", "truncated")
    (50, True)
    """
    episodes = check_whole(episodes, "GYM-6", "episodes", error=ConfigError)
    seed, max_steps = _check_seed(seed), _check_max_steps(max_steps)
    log = _check_log(log, seed)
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
    try:
        for i in range(episodes):
            if schedule is not None and set_gamma is not None:
                set_gamma(gamma_for_trial(schedule, len(log), log.outcomes))
            r = _episode(agent, env, read, mapping, seed if i == 0 else None, max_steps)
            log.append(r.ending, r.ret, r.steps, len(r.penalty_kinds))
            if bar is not None:
                bar.update(1)
                if (i + 1) % 100 == 0 or i + 1 == episodes:
                    bar.set_postfix(success=f"{log.success_rate(last=100):.2f}", refresh=False)
    except BaseException as exc:  # GYM-9: whatever stops the run, the finished episodes stay reachable
        _attach(exc, log)
        raise
    finally:
        if bar is not None:
            bar.close()
    return log


def make_agent(
    env: gymnasium.Env, learner: type[Agent] = ImprovedPARP, *, seed: Any = None, config: Any = None, **fields: Any
) -> Agent:
    """A learner whose actions and declared observations fit ``env`` (GYM-1, GYM-12, AG-8).

    ``fields`` build the learner's configuration (``gamma=0.5`` …) when
    ``config`` is not given.  Spaces whose table would exceed
    :data:`~xol.sim.gym.spaces.MAX_RULES` rules are refused before anything
    is allocated (GYM-12).

    >>> from xol.sim.gym import make
    >>> env = make("Taxi-v4")
    >>> ag = make_agent(env, gamma=0.5, seed=0)
    >>> ag.actions, ag.config.gamma, ag.memory()["rules"]
    ((0, 1, 2, 3, 4, 5), 0.5, 3000)
    """
    if config is None and fields:
        check_config_fields(learner, fields)  # AG-9b: a field the learner does not have, before building it
        config = learner.Config(**fields)
    elif fields:
        raise ConfigError("AG-9", "give config or configuration fields, not both", sorted(fields))
    check_table_size(env.observation_space, env.action_space)
    return learner(
        action_set(env.action_space), config, seed, observations=declared_observations(env.observation_space)
    )
