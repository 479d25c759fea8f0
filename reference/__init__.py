"""xol: the reference implementation of Exploitation-oriented Learning.

The reference core: rules and episodes, detours and rationality, penalty
judgment (PRJ and PRJ[episode], with §2.1's state mark or, as a documented
variant, the literal Fig. 2's), the penalty level and its gamma cut,
action selection and Profit Sharing credit, each in its own module and each
written against a clause of ``spec/core.md``.  Every efficient function has
a literal *spec form* beside it (``*_spec``), collected in
:mod:`xol.spec_forms`.

The learners (``spec/learners.md``): :class:`ProfitSharing`, :class:`RPM`,
:class:`PARP`, :class:`PAPS`, :class:`ImprovedPARP`, :class:`QLearning` and
:class:`RandomAgent`, all with the interface of :class:`Agent`, and one
table of them, :data:`LEARNERS` (:mod:`xol.registry`), from which
:func:`make_learner` builds any of them.

Paper: K. Miyazaki, T. Namatame and H. Kobayashi, "Proposal and Evaluation
of the Improved Penalty Avoiding Rational Policy Making Algorithm".
"""

from .agent import Agent, AgentConfig, Outcome
from .detours import detour_free_path, detours
from .errors import ConfigError, ObservationError, ProtocolError, SpecError

# The learners (spec/learners.md), all behind the interface of xol.agent.
from .improved_parp import PAPER_GAMMA, ImprovedPARP, ImprovedPARPConfig
from .marks import prj_closed, prj_episode_closed, prj_episode_literal, prj_literal
from .paps import PAPS, PAPSConfig
from .parp import PARP, PARPConfig
from .penalty_level import check_gamma, is_penalty_rule, np_increments, penalty_level
from .prj import Judgment, prj
from .prj_episode import episode_transitions, prj_episode
from .profit_sharing import ps_credits, rational_ratio, reinforce, satisfies_rationality
from .profit_sharing_agent import ProfitSharing, ProfitSharingConfig
from .q_learning import QLearning, QLearningConfig
from .random_agent import RandomAgent, RandomConfig
from .rationality import Classification, classify, classify_outcomes, rational_rules, rule_class

# One table of them (spec/learners.md, REG-1).
from .registry import LEARNERS, LearnerEntry, make_learner
from .rpm import RPM, RPMConfig
from .rules import OUTCOMES, check_episode, check_rule, split_episodes
from .selection import least, penalty_avoiding_policy, roulette, sample, uniform

__version__ = "0.1.0"

__all__ = [
    "SpecError",
    "ConfigError",
    "ObservationError",
    "ProtocolError",
    "check_rule",
    "check_episode",
    "split_episodes",
    "OUTCOMES",
    "detour_free_path",
    "detours",
    "rational_rules",
    "classify",
    "classify_outcomes",
    "Classification",
    "rule_class",
    "prj",
    "Judgment",
    "prj_episode",
    "episode_transitions",
    "prj_literal",
    "prj_episode_literal",
    "prj_closed",
    "prj_episode_closed",
    "penalty_level",
    "is_penalty_rule",
    "check_gamma",
    "np_increments",
    "ps_credits",
    "satisfies_rationality",
    "rational_ratio",
    "reinforce",
    "roulette",
    "uniform",
    "least",
    "penalty_avoiding_policy",
    "sample",
    "Agent",
    "AgentConfig",
    "Outcome",
    "ProfitSharing",
    "ProfitSharingConfig",
    "RPM",
    "RPMConfig",
    "PARP",
    "PARPConfig",
    "PAPS",
    "PAPSConfig",
    "ImprovedPARP",
    "ImprovedPARPConfig",
    "QLearning",
    "QLearningConfig",
    "RandomAgent",
    "RandomConfig",
    "LEARNERS",
    "LearnerEntry",
    "PAPER_GAMMA",
    "make_learner",
]
