"""The one frozen configuration of the keepaway task (spec/keepaway.md, KEEP-2).

Every constant is a field of :class:`KeepawayConfig`, in SI units (metres,
seconds, kilograms, newtons).  Each field's comment names its source:
*SSK05* is P. Stone, R. S. Sutton and G. Kuhlmann, "Reinforcement Learning
for RoboCup-Soccer Keepaway", Adaptive Behavior 13(3), 2005; *rcssserver*
the RoboCup soccer server (``src/serverparam.cpp``, ``src/referee.cpp``,
``KeepawayRef``); *framework* the UT Austin keepaway players
(``player/KeepawayPlayer.cc``, ``BasicPlayer.cc``, ``WorldModelKeepaway.cc``,
``PlayerSettings.cc``, ``HandCodedAgent.cc``).  A server length per cycle is
turned into SI by the cycle of 0.1 s.  Fields marked *choice* are this
project's, with the reason in the spec's Interpretations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from xol.errors import ConfigError, check_positive, check_whole
from xol.sim.field.config import configure

__all__ = ["KeepawayConfig", "make_config"]


@dataclass(frozen=True)
class KeepawayConfig:
    """All constants of the keepaway simulator (KEEP-2).

    The region is the rectangle ``|x| < length/2, |y| < width/2`` centred on
    the origin.  Construct through :func:`make_config` to get a
    :class:`~xol.errors.ConfigError` for unknown keys.

    Raises
    ------
    ConfigError
        ``KEEP-2`` for a value out of range: a count below the framework's
        3 keepers and 2 takers or takers not fewer than keepers, a length,
        speed, time or mass that is not positive, a noise that is negative,
        ``ball_decay`` not in (0, 1), or a count that is not a positive integer.
    """

    # --- players and region (KEEP-1) -------------------------------------------
    #: Keepers: 3 (SSK05 §2, 3 vs 2); 4 with ``n_takers = 3`` is the 4 vs 3 task.
    n_keepers: int = 3
    #: Takers: 2 (SSK05 §2).
    n_takers: int = 2
    #: Length of the region along x, 20 m (SSK05 §2; rcssserver ``keepaway_length``).
    length: float = 20.0
    #: Width of the region along y, 20 m (SSK05 §2; rcssserver ``keepaway_width``).
    width: float = 20.0

    # --- time and referee (KEEP-4, KEEP-5) --------------------------------------
    #: One simulation cycle, 0.1 s (rcssserver ``simulator_step`` 100 ms; SSK05 §2).
    cycle: float = 0.1
    #: Centre distance below which a player can kick the ball: player_size 0.3 + kickable_margin 0.7 +
    #: ball_size 0.085 = 1.085 m (rcssserver ``kickableArea()``).
    kickable_distance: float = 1.085
    #: Cycles of taker possession that end the episode, 4 (rcssserver ``KeepawayRef::TURNOVER_TIME``).
    turnover_cycles: int = 4
    #: Largest inward offset of a starting player from its corner, 3 m (rcssserver ``resetField``, ``drand(0, 3)``).
    start_jitter: float = 3.0
    #: The ball starts this far in from the first keeper's corner along both axes, 4 m (rcssserver ``resetField``).
    ball_inset: float = 4.0

    # --- bodies and motion (KEEP-3) ------------------------------------------------
    #: Radius of a player's body, 0.3 m (rcssserver ``player_size``).
    player_radius: float = 0.3
    #: Top speed of a player, 10 m/s: a full dash gives 0.6 m/cycle, kept 0.4 by ``player_decay``, 1.0 m a cycle
    #: (rcssserver ``dash_power_rate`` 0.006 x 100, ``player_decay`` 0.4; below ``player_speed_max`` 1.05).
    player_speed: float = 10.0
    #: Acceleration of a full dash, 60 m/s^2 = 0.6 m/cycle^2 (rcssserver ``dash_power_rate`` x ``maxpower``).
    player_accel: float = 60.0
    #: Mass of a player (*choice*: only collisions between players see it).
    player_mass: float = 60.0
    #: Fraction of the ball's velocity kept per cycle, 0.94 (rcssserver ``ball_decay``).
    ball_decay: float = 0.94
    #: Largest velocity change of one kick, 27 m/s = 2.7 m/cycle (rcssserver ``ball_accel_max``).
    kick_speed_max: float = 27.0
    #: Largest ball speed, 30 m/s = 3.0 m/cycle (rcssserver ``ball_speed_max``).
    ball_speed_max: float = 30.0
    #: Speed a pass arrives with, 12 m/s = 1.2 m/cycle (framework ``PlayerSettings::dPassEndSpeed``).
    pass_end_speed: float = 12.0
    #: Where HoldBall keeps the ball from the keeper's centre, 0.7 m (framework ``holdBall(dDistThr = 0.7)``).
    keeper_hold_distance: float = 0.7
    #: Where a taker holding the ball keeps it, 0.3 m (framework ``taker()``: ``holdBall(0.3)``).
    taker_hold_distance: float = 0.3
    #: HoldBall shields the ball from the closest opponent within this distance, 5 m (framework ``holdBall``).
    shield_range: float = 5.0

    # --- the fixed policies (KEEP-8, KEEP-9) -------------------------------------------
    #: GetOpen's grid: this many points a side, 5 (framework ``leastCongestedPointForPassInRectangle``).
    grid_points: int = 5
    #: GetOpen's grid leaves this fraction of the region free at each side, 0.15 (framework, ``x_buffer``).
    grid_border: float = 0.15
    #: Width ratio of the cone a pass lane must keep free of takers, 0.3 (framework ``getNrInSetInCone(..., 0.3,
    #: ...)``).
    cone_width: float = 0.3
    #: GetOpen stands still within this distance of its point, 1.5 m (framework ``getOpenForPassFromInRectangle``).
    get_open_buffer: float = 1.5
    #: Cycles ahead an intercept is looked for, 30 (framework ``getFastestInSetTo``: ``iCyclesFastestOpp = 30``).
    intercept_horizon: int = 30
    #: A third (and further) taker marks the most open keeper from this far, toward the ball, 4 m
    #: (framework ``markMostOpenOpponent``: ``mark(..., 4.0, MARK_BALL)``).
    mark_distance: float = 4.0

    # --- noise (KEEP-10), uniform, relative to the speed ---------------------------------
    #: Each velocity component of a player's drive is perturbed by up to this fraction of its speed, 0.1
    #: (rcssserver ``player_rand``).
    player_rand: float = 0.1
    #: Each velocity component of the ball is perturbed by up to this fraction of its speed each cycle, 0.05
    #: (rcssserver ``ball_rand``).
    ball_rand: float = 0.05
    #: Each component of a kick's velocity change is perturbed by up to this fraction of its size
    #: (*choice*, about rcssserver's ``kick_rand`` 0.1 scaled by its power and position factors).
    kick_rand: float = 0.03

    # --- solver (KEEP-3) ------------------------------------------------------------
    #: Physics steps per cycle (*choice*: at 10 m/s a player moves 0.25 m a step, less than its radius).
    substeps: int = 4
    #: Allowed overlap of shapes, 5 mm (pymunk's default 0.1 is sized for pixels).
    collision_slop: float = 0.005
    #: Iterations of the solver per step.
    solver_iterations: int = 10

    # derived, not arguments
    #: ``-ln(ball_decay) / cycle``: the ball's continuous rate of slowing (1/s); derived.
    decay_rate: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        positive = (
            "length",
            "width",
            "cycle",
            "kickable_distance",
            "ball_inset",
            "player_radius",
            "player_speed",
            "player_accel",
            "player_mass",
            "kick_speed_max",
            "ball_speed_max",
            "pass_end_speed",
            "keeper_hold_distance",
            "taker_hold_distance",
            "shield_range",
            "grid_border",
            "cone_width",
            "get_open_buffer",
            "mark_distance",
            "collision_slop",
        )
        for name in positive:
            check_positive(getattr(self, name), "KEEP-2", name)
        for name in ("start_jitter", "player_rand", "ball_rand", "kick_rand"):
            check_positive(getattr(self, name), "KEEP-2", name, zero=True)
        for name in ("turnover_cycles", "grid_points", "intercept_horizon", "substeps", "solver_iterations"):
            check_whole(getattr(self, name), "KEEP-2", name, low=1, error=ConfigError)
        check_whole(self.n_keepers, "KEEP-2", "n_keepers", low=3, error=ConfigError)
        check_whole(self.n_takers, "KEEP-2", "n_takers", low=2, error=ConfigError)
        if self.n_takers >= self.n_keepers:
            raise ConfigError("KEEP-2", "there must be fewer takers than keepers", (self.n_keepers, self.n_takers))
        if not 0.0 < check_positive(self.ball_decay, "KEEP-2", "ball_decay") < 1.0:
            raise ConfigError("KEEP-2", "ball_decay must lie in (0, 1)", self.ball_decay)
        if self.grid_border >= 0.5:
            raise ConfigError("KEEP-2", "grid_border must be below 0.5", self.grid_border)
        if 2 * self.start_jitter > min(self.length, self.width) or self.ball_inset >= min(self.length, self.width) / 2:
            raise ConfigError("KEEP-2", "the start positions must lie inside the region", (self.start_jitter,))
        object.__setattr__(self, "decay_rate", -math.log(self.ball_decay) / self.cycle)

    @property
    def n_state(self) -> int:
        """The number of state variables, ``4K + 2T - 3``: 13 for 3 vs 2, 19 for 4 vs 3 (KEEP-6)."""
        return 4 * self.n_keepers + 2 * self.n_takers - 3

    @property
    def n_actions(self) -> int:
        """HoldBall and a pass to each teammate: ``n_keepers`` actions (KEEP-7)."""
        return self.n_keepers


def make_config(config: KeepawayConfig | None = None, /, **overrides: Any) -> KeepawayConfig:
    """Return a :class:`KeepawayConfig` with ``overrides`` applied (KEEP-2).

    Raises
    ------
    ConfigError
        ``KEEP-2`` for a key that is not a field, or any value check.

    Examples
    --------
    >>> make_config(n_keepers=4, n_takers=3).n_state
    19
    >>> make_config(lenght=25)
    Traceback (most recent call last):
    ...
    xol.errors.ConfigError: [KEEP-2] unknown config key; got 'lenght'
    """
    return configure(KeepawayConfig, config, overrides, "KEEP-2")
