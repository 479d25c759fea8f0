"""The shared field model, xol.sim.field, that the soccer pass task and keepaway play on (KEEP-3, SOC-3 … SOC-5)."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from xol.sim.field import Field, FieldConfig, LeanField
from xol.sim.field import world as field_world
from xol.sim.keepaway import Game
from xol.sim.keepaway import make_config as keepaway_config
from xol.sim.soccer import make_config as soccer_config
from xol.sim.soccer import parallel_env as soccer_env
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
    # the lean build (its controls and joints bare Chipmunk objects), held to Field by the test below
    assert type(field) is LeanField and field.config.walls is None and field.config.rolling_force == 0.0
    # one shape per player and none for the ball; the drive joints and control bodies bare, one per player
    assert len(field.space.shapes) == 5 and len(field.space.constraints) == 0
    assert len(field.controls) == 5 and len(field._bare) == 2 * 5  # a control body and a joint per player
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


# A collection starting inside pymunk's walk of a space it frees (which a low threshold makes likely, and the
# redefined walk callbacks below make certain) freed bodies of that very space, whose removal Chipmunk refuses
# in a locked space: it aborted the process.  So the fields are built and dropped in a subprocess.
_TEARDOWN = """
import gc, json, sys
import numpy as np
from pymunk._chipmunk_cffi import ffi
from xol.sim import soccer
from xol.sim.field import Field, LeanField
from xol.sim.keepaway import Game, make_config
from xol.sim.soccer.env import SoccerPassSpecEnv
from xol.sim.soccer.geometry import Poses
from xol.sim.soccer.physics import LeanWorld, World, field_config

walked = {}

def walk(name):
    def found(pointer, data):  # pymunk's callback, after a collection started right there
        walked[case] = walked.get(case, 0) + 1
        if gc.isenabled():
            gc.collect()
        ffi.from_handle(data).append(pointer)
    ffi.def_extern(name)(found)

for kind in ("Shape", "Constraint", "Body"):
    walk("ext_cpSpace" + kind + "IteratorFunc")
thresholds = gc.get_threshold()
gc.set_threshold(1, 1, 1)
cfg = soccer.make_config()
start = Poses(cfg.learner_0_start, cfg.learner_1_start, cfg.opponent_start, cfg.ball_start)
case = "keepaway"
game = Game(make_config())
rng = np.random.default_rng(0)
for _ in range(8):
    game.reset(rng)
del game
for case, env in (("soccer", soccer.parallel_env()), ("soccer spec", SoccerPassSpecEnv())):
    for seed in range(8):
        env.reset(seed=seed)
        env.step({"learner_0": 0, "learner_1": 0})
    env.close()
case = "dropped"
for cls in (World, LeanWorld):
    for _ in range(4):
        world = cls(cfg, start)
        world.step([0.0] * 8)
        handles = world.handles()  # the space's pointer held past the world
        del world, handles
for cls in (Field, LeanField):
    for _ in range(4):
        field = cls(field_config(cfg), [(0.0, 0.0), (0.5, 0.0)], (0.2, 0.2))
        field.step(0.01)
        del field
case = "collected"  # fields in reference cycles, freed by the collector in an order of its own
for cls in (Field, LeanField):
    field = cls(field_config(cfg), [(0.0, 0.0), (0.5, 0.0)], (0.2, 0.2))
    field.cycle = field
    del field
    gc.collect()
gc.set_threshold(*thresholds)
print(json.dumps(walked))
"""


@pytest.mark.spec("KEEP-3", "SOC-3")
def test_fields_are_taken_apart_without_aborting_whenever_a_collection_starts():
    proc = subprocess.run([sys.executable, "-c", _TEARDOWN], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    walked = json.loads(proc.stdout.splitlines()[-1])
    # every field dropped or replaced was closed first: pymunk walked empty spaces, running no Python
    assert not {"keepaway", "soccer", "soccer spec", "dropped"} & walked.keys(), walked
    assert walked.get("collected", 0) > 0  # the collector's own frees walk full spaces (and survive)


@pytest.mark.spec("KEEP-3", "SOC-3")
@pytest.mark.parametrize("cls", [Field, LeanField])
def test_close_empties_the_space(cls):
    f = cls(WALLED, [(-0.6, -0.3), (0.6, 0.0)], (-0.4855, -0.3))
    f.step(0.03, 10)
    space, players, shapes = f.space, list(f.players), list(f.space.shapes)
    static, last = space.static_body, f.state()
    f.close()
    assert not space.bodies and not space.shapes and not space.constraints
    assert all(b.space is None for b in (*players, f.ball, static)) and all(s.space is None for s in shapes)
    cp = space._space
    assert not any(field_world._lib.cpSpaceContainsBody(cp, b._body) for b in (*players, f.ball, static))
    assert getattr(f, "_bare", []) == []  # the bare walls, controls and joints are freed
    f.close()  # twice: nothing
    with pytest.raises((TypeError, IndexError)):  # a closed field is not stepped or read
        f.step(0.03)
    assert [(b.position.x, b.position.y) for b in players] == list(zip(last[0], last[1]))  # the last state kept


@pytest.mark.spec("KEEP-3", "SOC-3")
def test_a_reset_closes_the_last_field():
    game = Game(keepaway_config())
    game.reset(np.random.default_rng(0))
    first = game.field
    game.reset(np.random.default_rng(1))
    assert game.field is not first and first._closed and not first.space.bodies
    assert not game.field._closed and len(game.field.space.bodies) == 5 + 1  # pymunk's: players, ball
    env = soccer_env()
    env.reset(seed=0)
    world = env.world
    env.reset(seed=0)
    assert world.field._closed and world.handles() == () and not world.space.bodies
    env.close()
    assert env.world is None
