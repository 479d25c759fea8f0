"""Run the learners on Gymnasium's toy-text environments: FrozenLake, CliffWalking, Taxi.

XoL learners take an order of outcomes, not reward values (paper §1), so
each environment's scalar rewards are mapped to a *reward*, a *penalty* (with
a kind), or nothing.  Spec ``spec/worlds.md`` section *Toy-text adapter*
(WLD-10, WLD-11).

===================  ============================  =============================
environment          reward                        penalty (kind)
===================  ============================  =============================
``FrozenLake-v1``    reaching the goal (r = 1)     falling in a hole ("hole"):
                                                   terminated with r = 0
``CliffWalking-v1``  reaching the goal             stepping off the cliff
                     (terminated)                  ("cliff"): r = -100; the
                                                   environment goes on from
                                                   its start
``Taxi-v4``          a correct drop-off (r = 20)   an illegal pick-up or drop-off
                                                   ("illegal"): r = -10
all                                                truncation ("timeout"), only if
                                                   ``timeout_penalty=True``
===================  ============================  =============================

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

__all__ = ["MAPPINGS", "map_outcome", "run_episode", "make_env", "Step"]

#: env id -> f(reward, terminated) -> (outcome or None, kind or None), before truncation.
MAPPINGS: dict[str, Callable[[float, bool], tuple[str | None, Hashable]]] = {
    "FrozenLake-v1": lambda r, done: (("reward", None) if r > 0 else ("penalty", "hole")) if done else (None, None),
    "CliffWalking-v1": lambda r, done: ("penalty", "cliff") if r <= -100 else (("reward", None) if done else (None, None)),
    "Taxi-v4": lambda r, done: ("reward", None) if r >= 20 else (("penalty", "illegal") if r <= -10 else (None, None)),
}


@dataclass(frozen=True)
class Step:
    """What one environment step meant to the agent."""

    outcome: str | None
    kind: Hashable
    terminated: bool
    truncated: bool


def map_outcome(env_id: str, reward: float, terminated: bool, truncated: bool,
                timeout_penalty: bool = False) -> Step:
    """The outcome of one step of ``env_id`` by the table above (WLD-10).

    >>> map_outcome("FrozenLake-v1", 0.0, True, False).kind
    'hole'
    >>> map_outcome("Taxi-v4", -1.0, False, True).outcome is None
    True
    >>> map_outcome("Taxi-v4", -1.0, False, True, timeout_penalty=True).kind
    'timeout'
    """
    if env_id not in MAPPINGS:
        raise ConfigError("WLD-10", f"no outcome mapping for this environment; known: {sorted(MAPPINGS)}", env_id)
    outcome, kind = MAPPINGS[env_id](float(reward), bool(terminated))
    if outcome is None and truncated and timeout_penalty:
        outcome, kind = "penalty", "timeout"
    return Step(outcome, kind, bool(terminated), bool(truncated))


def make_env(env_id: str, max_steps: int = 200, **kwargs) -> gym.Env:
    """``gymnasium.make(env_id, max_episode_steps=max_steps, **kwargs)`` for a mapped id."""
    if env_id not in MAPPINGS:
        raise ConfigError("WLD-10", f"no outcome mapping for this environment; known: {sorted(MAPPINGS)}", env_id)
    return gym.make(env_id, max_episode_steps=max_steps, **kwargs)


def run_episode(env: gym.Env, env_id: str, agent: Agent, seed: int | None = None, *,
                timeout_penalty: bool = False) -> dict:
    """One episode of the environment, driving the agent through its interface (WLD-11).

    Returns
    -------
    dict
        ``success`` (the environment ended in the reward), ``penalties``
        (a list of kinds, one for each agent episode ended by a penalty) and
        ``steps``.
    """
    obs, _ = env.reset(seed=seed)
    agent.reset_episode()
    penalties: list = []
    steps = 0
    while True:
        action = agent.act(int(obs))
        obs, reward, terminated, truncated, _ = env.step(action)
        steps += 1
        step = map_outcome(env_id, reward, terminated, truncated, timeout_penalty)
        if step.outcome is not None:
            agent.end_episode(step.outcome, kind=step.kind)
            if step.outcome == "penalty":
                penalties.append(step.kind)
        if terminated or truncated:
            if step.outcome is None and agent.episode:  # ended without an outcome: discarded
                agent.reset_episode()
            return {"success": step.outcome == "reward", "penalties": penalties, "steps": steps}
