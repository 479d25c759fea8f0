"""A field of round players and a ball on pymunk, for any task played on one (spec/keepaway.md, KEEP-3).

The physics ideas of the soccer pass simulator (``xol.sim.soccer.physics``),
written once without a task: players are discs pulled by force-limited pivot
joints toward kinematic control bodies, the space is rebuilt for every
episode, the solver mode is set explicitly and the collision slop is sized
for metres.  :mod:`xol.sim.keepaway` plays on it; the soccer task keeps its
own copy for now (see the keepaway page).

>>> from xol.sim.field import Field, FieldConfig
>>> field = Field(FieldConfig(), players=[(0.0, 0.0), (2.0, 0.0)], ball=(1.0, 0.0))
>>> field.drive(0, 1.0, 0.0)
>>> field.step(0.1, substeps=4)   # Chipmunk moves bodies before it solves: the first step moves nothing
>>> round(field.player_xy(0)[0], 6)
0.075
"""

from __future__ import annotations

from .world import Field, FieldConfig

__all__ = ["Field", "FieldConfig"]
