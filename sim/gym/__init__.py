"""Train any XoL learner on any discrete Gymnasium environment.

:func:`train` runs a learner for a number of environment episodes and
returns a :class:`TrainingLog`; an *outcome function* turns each step into a
reward, a penalty (with a kind) or nothing, since XoL learners take an order
of outcomes, not reward values (paper §1).  Presets map every toy-text
environment of Gymnasium (:data:`PRESETS`); :func:`make_agent` builds a
learner that fits an environment's spaces.

>>> import xol
>>> from xol.sim.gym import make, make_agent, train
>>> env = make("CliffWalking-v1")
>>> agent = make_agent(env, xol.ImprovedPARP, seed=0)
>>> log = train(agent, env, 300, seed=0, progress=False)
>>> log.success_rate(last=100), sum(log.penalties[-100:])
(1.0, 0)

Modules: :mod:`~xol.sim.gym.spaces` (which spaces, GYM-1, GYM-12),
:mod:`~xol.sim.gym.boundary` (what the environment returns, GYM-11),
:mod:`~xol.sim.gym.outcomes` (the mapping, GYM-2, GYM-3),
:mod:`~xol.sim.gym.loop` (the loop, GYM-4, GYM-6, GYM-9, GYM-10),
:mod:`~xol.sim.gym.log` (the log, GYM-5) and
:mod:`~xol.sim.gym.presets` (the toy-text presets, GYM-7).
Spec ``spec/worlds.md`` section *Training on Gymnasium environments*.
"""

from .boundary import EnvError, StepCapWarning
from .log import ENDINGS, TrainingLog
from .loop import DEFAULT_MAX_STEPS, EpisodeResult, default_outcome, make_agent, run_episode, train
from .outcomes import StepMapping, normalize, sparse, sparse_rule
from .presets import PRESETS, Preset, make, preset
from .spaces import MAX_RULES, action_set, declared_observations, observation_reader

__all__ = [
    "train",
    "run_episode",
    "make_agent",
    "default_outcome",
    "EpisodeResult",
    "DEFAULT_MAX_STEPS",
    "EnvError",
    "StepCapWarning",
    "MAX_RULES",
    "TrainingLog",
    "ENDINGS",
    "StepMapping",
    "sparse",
    "sparse_rule",
    "normalize",
    "PRESETS",
    "Preset",
    "preset",
    "make",
    "observation_reader",
    "action_set",
    "declared_observations",
]
