"""The speed bound that keeps the ball inside the field (SOC-3, SI-13; issue 16: the ball tunnelled at 20 m/s).

Chipmunk finds contacts after bodies move, so a ball that moves farther in
one step than ``ball_radius + wall_thickness / 2`` can end with its centre
beyond the wall's centre line and be pushed out.  The config refuses speeds
at which that can happen; at the bound the ball stays in.
"""

import math

import numpy as np
import pytest

from xol.errors import ConfigError
from xol.sim.soccer import Poses, make_config
from xol.sim.soccer.physics import World


def _bound(cfg):
    """The largest pass_speed the config accepts with its other speeds."""
    return (cfg.ball_radius + cfg.wall_thickness / 2) / cfg.dt - 2 * max(cfg.forward_speed, cfg.opponent_speed)


def _deepest(cfg, speed, shots, seed=0, steps=500):
    """How far past the field's edge the ball's centre ever gets, over random shots at ``speed``.

    And how many shots end outside.
    """
    rng = np.random.default_rng(seed)
    X, Y = cfg.field_length / 2, cfg.field_width / 2
    deepest, outside = -1.0, 0
    for _ in range(shots):
        w = World(cfg, Poses(cfg.learner_0_start, cfg.learner_1_start, cfg.opponent_start, cfg.ball_start))
        w.ball.position = (rng.uniform(-X + 0.2, X - 0.2), rng.uniform(-Y + 0.15, Y - 0.15))
        a = rng.uniform(0, 2 * math.pi)
        w.ball.velocity = (speed * math.cos(a), speed * math.sin(a))
        for _ in range(steps):
            w.step([0.0] * 8)
            x, y = w.ball.position
            deepest = max(deepest, abs(x) - X, abs(y) - Y)
        outside += abs(x) > X or abs(y) > Y
    return deepest, outside


@pytest.mark.spec("SOC-3", "SOC-2")
def test_speeds_beyond_the_bound_are_refused():
    cfg = make_config()
    assert _bound(cfg) == pytest.approx(14.5)  # (0.0215 + 0.025) / 0.003 - 2 * 0.5
    make_config(pass_speed=_bound(cfg) * (1 - 1e-9))
    for key, value in (
        ("pass_speed", 20.0),
        ("pass_speed", _bound(cfg) * (1 + 1e-9)),
        ("dribble_speed", 16.0),
        ("forward_speed", 7.0),
        ("dt", 0.02),
    ):
        with pytest.raises(ConfigError, match="SOC-3.*pass through a wall"):
            make_config(**{key: value})


@pytest.mark.spec("SOC-3")
def test_at_the_bound_the_ball_stays_inside():
    cfg = make_config(pass_speed=_bound(make_config()) * (1 - 1e-9))
    deepest, outside = _deepest(cfg, cfg.ball_top_speed, 150)
    # it may overlap a wall by one step's travel at most, and never ends outside
    assert outside == 0 and deepest < cfg.ball_top_speed * cfg.dt - cfg.ball_radius + 1e-3


@pytest.mark.spec("SOC-3")
def test_a_20_m_per_s_pass_with_walls_thick_enough():
    cfg = make_config(pass_speed=20.0, wall_thickness=0.1)  # bound (0.0215 + 0.05) / 0.003 - 1 = 22.8
    deepest, outside = _deepest(cfg, 20.0, 100)
    assert outside == 0 and deepest < 20.0 * cfg.dt


@pytest.mark.spec("SOC-3")
def test_the_bound_is_needed():
    # Bypassing the check, a ball at 16 m/s (one step 4.8 cm > 4.65 cm) escapes: the bound is not slack.
    cfg = make_config()
    object.__setattr__(cfg, "pass_speed", 16.0)
    _, outside = _deepest(cfg, 16.0, 150)
    assert outside > 0
