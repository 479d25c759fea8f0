"""Learner families: whole seeded runs of each learner on small generated worlds."""

from __future__ import annotations

__all__ = ["reference_learners"]


def reference_learners() -> dict:
    """Learner name -> ``(actions, config) -> agent`` for the learners that exist."""
    return {}


def learner_vector_files() -> dict[str, dict]:
    """``{relative path: file content}`` for every learner family file."""
    return {}
