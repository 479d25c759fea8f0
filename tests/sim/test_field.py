"""The shared field model, xol.sim.field, that the soccer pass task and keepaway play on (KEEP-3, SOC-3 … SOC-5)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from xol.sim.field import Field, FieldConfig, LeanField
from xol.sim.field import world as field_world
from xol.sim.keepaway import Game
from xol.sim.keepaway import make_config as keepaway_config
from xol.sim.soccer import make_config as soccer_config
from xol.sim.soccer.geometry import Poses
from xol.sim.soccer.physics import LeanWorld, World, field_config

WALLED = FieldConfig(
    player_radius=0.09,
    player_mass=2.0,
    drive_max_force=10.0,
    player_elasticity=0.3,
    ball_mass=0.046,
    ball_radius=0.0215,
    ball_elasticity=0.6,
    rolling_force=0.02,
    contact_friction=0.2,
    walls=(3.0, 2.0, 0.05),
    wall_elasticity=0.7,
    collision_slop=0.0005,
)


def _start(cfg):
    return Poses(cfg.learner_0_start, cfg.learner_1_start, cfg.opponent_start, cfg.ball_start)


def _trace(cls, config, seed, cycles, players, ball, substeps):
    """Drive a field with random commands and kicks; every body's state after each cycle, as float.hex."""
    rng = np.random.default_rng(seed)
    field = cls(config, players, ball)
    trace = []
    for c in range(cycles):
        for i in range(len(players)):
            x, y = field.player_xy(i)
            field.drive(
                i, -x + float(rng.uniform(-1, 1)), -y + float(rng.uniform(-1, 1))
            )  # toward the centre: they meet
        if c % 5 == 0:
            field.set_ball_velocity(*rng.uniform(-2, 2, 2).tolist())
        field.step(0.03, substeps)
        xs, ys, vxs, vys, b, bv = field.state()
        trace.append([float.hex(v) for v in (*xs, *ys, *vxs, *vys, *b, *bv)])
    del field
    return trace


@pytest.mark.spec("SOC-4", "SOC-5", "KEEP-3")
def test_soccer_plays_on_the_shared_field_with_its_constants():
    cfg = soccer_config()
    w, lean = World(cfg, _start(cfg)), LeanWorld(cfg, _start(cfg))
    assert type(w.field) is Field and type(lean.field) is LeanField
    assert w.robots is w.field.players and w.ball is w.field.ball and w.space is w.field.space
    fc = w.field.config
    # the joints' force limits: the drive's (SOC-4) and the ball's rolling friction, 0.05 x 0.046 kg x 9.81 m/s^2
    assert fc.drive_max_force == 10.0 and fc.rolling_force == pytest.approx(0.0225630, rel=1e-9)
    assert fc.walls == (3.0, 2.0, 0.05) and fc.damping == 1.0 and fc.player_radius == 0.09
    joints = w.space.constraints
    assert sorted(j.max_force for j in joints) == [fc.rolling_force, 10.0, 10.0, 10.0]
    assert all(j.max_bias == 0.0 for j in joints)
    # the headings of the poses are the players' angles
    assert [r.angle for r in w.robots] == [0.0, math.pi, -math.pi / 2]
    assert field_config(cfg) is field_config(soccer_config())  # equal configs share one field config


@pytest.mark.spec("KEEP-3")
def test_keepaway_plays_on_the_open_field_with_a_ball_without_a_shape():
    game = Game(keepaway_config())
    game.reset(np.random.default_rng(0))
    field = game.field
    assert type(field) is Field and field.config.walls is None and field.config.rolling_force == 0.0
    # one shape per player and none for the ball, one drive joint per player, no walls
    assert len(field.space.shapes) == 5 and len(field.space.constraints) == 5
    assert all(s.body in field.players for s in field.space.shapes)
    assert field.space.damping == pytest.approx(0.94**10)


@pytest.mark.spec("KEEP-3", "SOC-3")
@settings(max_examples=10, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from(["open", "walled"]))
def test_a_lean_field_steps_as_the_field(seed, kind):
    # bare Chipmunk walls, controls and joints (LeanField) against pymunk ones (Field): the same bodies, bit for bit
    if kind == "open":
        config, players, ball, substeps = FieldConfig(), [(-3.0, 0.0), (3.0, 0.5), (0.0, 4.0)], (1.0, 1.0), 4
    else:
        config, players, ball, substeps = WALLED, [(-0.6, -0.3), (0.6, 0.0), (0.0, 0.6)], (-0.4855, -0.3), 10
    assert _trace(Field, config, seed, 60, players, ball, substeps) == _trace(
        LeanField, config, seed, 60, players, ball, substeps
    )


@pytest.mark.spec("KEEP-3", "SOC-3")
def test_the_fast_add_builds_the_field_space_add_builds(monkeypatch):
    players, ball = [(-3.0, 0.0), (3.0, 0.5), (0.0, 4.0)], (1.0, 1.0)
    fast = _trace(Field, FieldConfig(), 1, 80, players, ball, 4)
    f = Field(WALLED, players[:2], ball)
    assert set(f.space.bodies) == {*f.players, *f.controls, f.ball}
    assert len(f.space.shapes) == 4 + 2 + 1 and len(f.space.constraints) == 2 + 1
    assert all(s.space is f.space for s in f.space.shapes) and all(b.space is f.space for b in f.space.bodies)
    monkeypatch.setattr(
        field_world, "_add", lambda space, bodies, shapes, constraints: space.add(*bodies, *shapes, *constraints)
    )
    assert _trace(Field, FieldConfig(), 1, 80, players, ball, 4) == fast


@pytest.mark.spec("KEEP-3")
def test_players_collide_and_the_shapeless_ball_passes_through_them():
    # two players driven into each other stop at contact (KEEP-3: no passing through); a ball
    # shot through a player keeps its speed (it has no shape)
    f = Field(FieldConfig(), [(-1.0, 0.0), (1.0, 0.0)], (-3.0, 0.0))
    f.set_ball_velocity(10.0, 0.0)
    for _ in range(20):
        f.drive(0, 5.0, 0.0)
        f.drive(1, -5.0, 0.0)
        f.step(0.1, 4)
    gap = f.player_xy(1)[0] - f.player_xy(0)[0]
    assert 2 * 0.3 - 0.02 < gap < 2 * 0.3 + 0.01
    assert f.ball_v() == (10.0, 0.0) and f.ball_xy()[0] == pytest.approx(-3.0 + 10.0 * 2.0)
