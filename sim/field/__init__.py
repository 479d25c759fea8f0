"""A field of round players and a ball on pymunk: the one field model both tasks play on (KEEP-3, SOC-3 … SOC-5).

Players are discs pulled by force-limited pivot joints toward kinematic
control bodies, the space is rebuilt for every episode, the solver mode is
set explicitly and the collision slop is sized for metres.  The soccer pass
task (:mod:`xol.sim.soccer`) plays on a walled field with a ball that
bounces and rolls (:func:`xol.sim.soccer.physics.field_config`);
:mod:`xol.sim.keepaway` on an open one with a ball without a shape.
:mod:`xol.sim.field.render` writes and shows the frames the tasks draw.

>>> from xol.sim.field import Field, FieldConfig
>>> field = Field(FieldConfig(), players=[(0.0, 0.0), (2.0, 0.0)], ball=(1.0, 0.0))
>>> field.drive(0, 1.0, 0.0)
>>> field.step(0.1, substeps=4)   # Chipmunk moves bodies before it solves: the first step moves nothing
>>> round(field.player_xy(0)[0], 6)
0.075
"""

from __future__ import annotations

from .world import Field, FieldConfig, LeanField

__all__ = ["Field", "FieldConfig", "LeanField"]
