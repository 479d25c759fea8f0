"""The literal spec forms of the reference functions, in one namespace.

Each is written straight from the clauses of ``spec/core.md``, however slow;
the property tests check that each equals its efficient twin.
"""

from .detours import detour_free_path_spec as detour_free_path
from .detours import detours_spec as detours
from .marks import prj_closed_spec as prj_closed
from .marks import prj_episode_closed_spec as prj_episode_closed
from .marks import prj_episode_literal_spec as prj_episode_literal
from .marks import prj_literal_spec as prj_literal
from .penalty_level import penalty_level_spec as penalty_level
from .prj import prj_spec as prj
from .prj_episode import prj_episode_spec as prj_episode
from .profit_sharing import ps_credits_spec as ps_credits
from .profit_sharing import satisfies_rationality_spec as satisfies_rationality
from .rationality import classify_spec as classify
from .rationality import rational_rules_spec as rational_rules
from .selection import penalty_avoiding_policy_spec as penalty_avoiding_policy

__all__ = [
    "detour_free_path",
    "detours",
    "rational_rules",
    "classify",
    "prj",
    "prj_episode",
    "prj_literal",
    "prj_episode_literal",
    "prj_closed",
    "prj_episode_closed",
    "penalty_level",
    "ps_credits",
    "satisfies_rationality",
    "penalty_avoiding_policy",
]
