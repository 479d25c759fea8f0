"""Run the learners on Gymnasium's toy-text environments, one episode at a time.

A thin layer over :mod:`xol.sim.gym`, whose presets (GYM-7) hold the
mappings: every toy-text id of Gymnasium 1.4 (FrozenLake-v1,
FrozenLake8x8-v1, CliffWalking-v1, CliffWalkingSlippery-v1, Taxi-v4,
Blackjack-v1).  For whole training runs use :func:`xol.sim.gym.train`.

XoL learners take an order of outcomes, not reward values (paper §1), so
each environment's scalar rewards are mapped to a *reward*, a *penalty* (with
a kind), or nothing.  Spec ``spec/worlds.md`` section *Toy-text adapter*
(WLD-10, WLD-11).

See :mod:`xol.sim.gym.presets` for the table: in short, FrozenLake's goal
is a reward and a hole a penalty ("hole"), CliffWalking's goal a reward and
its cliff (-100) a penalty ("cliff"), Taxi's drop-off (+20) a reward and an
illegal move (-10) a penalty ("illegal"), Blackjack's win a reward and its
loss a penalty ("loss"); truncation ("timeout") is a penalty only if
``timeout_penalty=True``.

The -1 per step of CliffWalking and Taxi is neither.  By default a
truncated episode is discarded (:meth:`~xol.Agent.reset_episode`), as WLD-10
requires.  A penalty that does not end the environment's episode still ends
the agent's (EPI-3): its next action starts a new one.

Neither timeout mapping keeps Improved PARP (or PARP) off the walls of
non-slippery FrozenLake before its first reward, and this follows from the
spec, not from the adapter: a state first visited knows only the rule tried
there, so when that rule falls into a hole the state is a penalty state
(PEN-2 over known rules, PRJE-3) and PRJ[episode] judges the chain back to
the start; a wall rule at ``s`` leads only back to ``s`` and is never judged
by a hole (least fixpoint), so its PL stays 0 while the exits' is 1, and the
least-PL choice (SEL-5) takes the wall for good.  With
``timeout_penalty=True`` the wall rules' PL rises toward 1 but stays below
it once they have one unjudged selection, while the exits, never selected
again, stay at exactly 1.  PAPS, in contrast, is freed by timeout penalties:
once every rule at the start is marked it takes the least PS[-], and a
timeout gives its last wall rule the whole penalty.  The tests
``test_frozen_lake_*`` in ``tests/worlds/test_toy_text.py`` show both.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass

import gymnasium as gym

from xol.agent import Agent
from xol.errors import ConfigError

from .gym.loop import run_episode as _run_episode
from .gym.outcomes import normalize
from .gym.presets import PRESETS

__all__ = ["MAPPINGS", "map_outcome", "run_episode", "make_env", "Step"]

#: env id -> f(reward, terminated) -> (outcome or None, kind or None), before truncation: the presets' rules.
MAPPINGS: dict[str, Callable[[float, bool], tuple[str | None, Hashable]]] = {
    env_id: p.rule for env_id, p in PRESETS.items()
}


@dataclass(frozen=True)
class Step:
    """What one environment step meant to the agent."""

    #: ``"reward"``, ``"penalty"`` or None when the step means neither.
    outcome: str | None
    #: The penalty's kind (such as ``"hole"`` or ``"timeout"``), or None.
    kind: Hashable
    #: The environment's ``terminated`` flag for the step.
    terminated: bool
    #: The environment's ``truncated`` flag for the step.
    truncated: bool


def _check(env_id: str) -> None:
    if env_id not in MAPPINGS:
        raise ConfigError("WLD-10", f"no outcome mapping for this environment; known: {sorted(MAPPINGS)}", env_id)


def map_outcome(env_id: str, reward: float, terminated: bool, truncated: bool, timeout_penalty: bool = False) -> Step:
    """The outcome of one step of ``env_id`` by its preset (WLD-10, GYM-7).

    >>> map_outcome("FrozenLake-v1", 0.0, True, False).kind
    'hole'
    >>> map_outcome("Taxi-v4", -1.0, False, True).outcome is None
    True
    >>> map_outcome("Taxi-v4", -1.0, False, True, timeout_penalty=True).kind
    'timeout'
    """
    _check(env_id)
    mapping = PRESETS[env_id].outcome("penalty" if timeout_penalty else "discard")
    outcome, kind = normalize(mapping(reward, terminated, truncated, {}))
    return Step(None if outcome is None else outcome.value, kind, bool(terminated), bool(truncated))


def make_env(env_id: str, max_steps: int = 200, **kwargs) -> gym.Env:
    """``gymnasium.make(env_id, max_episode_steps=max_steps, **kwargs)`` for a mapped id."""
    _check(env_id)
    return gym.make(env_id, max_episode_steps=max_steps, **kwargs)


def run_episode(
    env: gym.Env, env_id: str, agent: Agent, seed: int | None = None, *, timeout_penalty: bool = False
) -> dict:
    """One episode of the environment, driving the agent through its interface (WLD-11).

    :func:`xol.sim.gym.run_episode` with the preset of ``env_id``.

    Returns
    -------
    dict
        ``success`` (the environment ended in the reward), ``penalties``
        (a list of kinds, one for each agent episode ended by a penalty) and
        ``steps``.
    """
    _check(env_id)
    mapping = PRESETS[env_id].outcome("penalty" if timeout_penalty else "discard")
    r = _run_episode(agent, env, mapping, seed)
    return {"success": r.ending == "reward", "penalties": list(r.penalty_kinds), "steps": r.steps}
