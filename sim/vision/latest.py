"""The host's latest known poses: measured poses with the missing bodies held at their last value (VIS-11; paper §5.3).

The vision reports a body it did not find as missing (VIS-9); the host,
which must still decide, uses the latest pose it has of that body.  At the
start of a trial, before a body is ever seen, that is the body's configured
initial pose: every trial starts there (spec/soccer.md, SOC-3), and the
real host knew the start positions too.
"""

from __future__ import annotations

from xol.sim.soccer.config import SoccerConfig
from xol.sim.soccer.geometry import Poses

from .measure import MeasuredPoses

__all__ = ["LatestPoses", "start_poses"]


def start_poses(config: SoccerConfig) -> Poses:
    """The configured initial poses of a trial (SOC-3)."""
    return Poses(config.learner_0_start, config.learner_1_start, config.opponent_start, config.ball_start)


class LatestPoses:
    """The latest pose of each body, updated from measurements (VIS-11).

    Parameters
    ----------
    config : SoccerConfig
        Gives the initial poses of a trial.

    Attributes
    ----------
    poses : Poses
        The latest pose of every body.
    held : int
        Bodies filled from an older value so far (a measure of how often
        the vision lost something).
    """

    def __init__(self, config: SoccerConfig) -> None:
        self.config = config
        self.held = 0
        self.reset()

    def reset(self) -> None:
        """Start a trial: every body at its configured initial pose."""
        self.poses = start_poses(self.config)

    def update(self, measured: MeasuredPoses) -> Poses:
        """Take the found bodies of ``measured``, keep the others, and return the result (VIS-11)."""
        filled = []
        for new, old in zip(measured, self.poses):
            if new is None:
                self.held += 1
                filled.append(old)
            else:
                filled.append(tuple(float(v) for v in new))
        self.poses = Poses._make(filled)
        return self.poses
