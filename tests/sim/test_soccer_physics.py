"""Physics sanity of the soccer world: time step, friction, force-limited drive, walls, kicks, turns."""

import math

import pymunk
import pytest

from xol.sim.soccer import Poses, SoccerConfig, make_config, parallel_env
from xol.sim.soccer.config import DRIBBLE_KICK, FORWARD, PASS_KICK, STOP, TURN_LEFT, TURN_RIGHT, TURN_TO_BALL
from xol.sim.soccer.physics import World

CFG = SoccerConfig()
QUIET = [0.0] * 8  # no movement noise
# a layout with the robots far apart in three corners and the ball in the open
OPEN = Poses((-1.2, 0.8, 0.0), (1.2, 0.8, 0.0), (1.2, -0.8, 0.0), (-1.0, -0.5))


def world(poses=OPEN, config=CFG):
    return World(config, poses)


@pytest.mark.spec("SOC-1")
def test_time_step_and_decision_period():
    assert CFG.dt == 0.003 and CFG.decision_period == 1 and CFG.timeout_steps == 4000
    for period in (1, 7):
        env = parallel_env(decision_period=period)
        env.reset(seed=0)
        env.step({"learner_0": STOP, "learner_1": STOP})
        assert env.steps == period
        assert env.world.space.current_time_step == 0.003


@pytest.mark.spec("SOC-3")
def test_world_settings_and_rebuild():
    env = parallel_env()
    env.reset(seed=0)
    first = env.world
    space = first.space
    assert space.solver_mode == pymunk.SolverMode.BASELINE
    assert space.collision_slop == CFG.collision_slop and space.iterations == CFG.solver_iterations
    assert len([b for b in space.bodies if b.body_type == pymunk.Body.DYNAMIC]) == 4
    env.reset(seed=0)
    assert env.world is not first and env.world.space is not space


@pytest.mark.spec("SOC-5")
@pytest.mark.parametrize("v0", [0.5, 1.0, 1.5])
def test_ball_stops_as_the_rolling_friction_says(v0):
    w = world(OPEN._replace(ball=(-1.3, -0.5)))
    w.ball.velocity = (v0, 0.0)
    a = CFG.rolling_friction * CFG.gravity  # 0.4905 m/s^2
    x0, steps = w.ball.position.x, 0
    while w.ball.velocity.length > 1e-12:
        w.step(QUIET)
        steps += 1
        assert steps < 10_000
    # the speed falls by a*dt per step until it is gone: ceil(v0 / (a dt)) steps
    assert abs(steps - math.ceil(v0 / (a * CFG.dt))) <= 1
    # pymunk moves a body with the speed of the step before, so the stopping
    # distance exceeds v0^2/(2a) by about half a step of the initial speed
    assert abs(w.ball.position.x - x0 - v0 * v0 / (2 * a)) <= v0 * CFG.dt
    assert w.ball.position.y == -0.5


@pytest.mark.spec("SOC-4")
def test_drive_is_force_limited():
    w = world()
    w.drive(0, 0.5, 0.0)
    w.step(QUIET)
    # one step of the largest force: dv = F/m * dt = 10/2 * 0.003 = 0.015 m/s
    assert w.robots[0].velocity.x == pytest.approx(CFG.drive_max_force / CFG.robot_mass * CFG.dt, rel=1e-9)
    for _ in range(200):
        w.step(QUIET)
    assert w.robots[0].velocity.x == pytest.approx(0.5, rel=1e-9)


# Contacts are found after bodies move, so at impact two shapes may overlap by
# up to one step of their closing speed; once pressed together they overlap by
# no more than the collision slop.  "Not passing through" means: never more
# than that transient, never past the wall's centre line, and on the same side
# afterwards.


@pytest.mark.spec("SOC-4", "SOC-3")
@pytest.mark.parametrize("force", [CFG.drive_max_force, 200.0])
@pytest.mark.parametrize("vx, vy", [(-3.0, 0.0), (3.0, 0.0), (0.0, 3.0), (0.0, -3.0), (2.0, 2.0)])
def test_robots_do_not_pass_through_walls(vx, vy, force):
    config = make_config(drive_max_force=force)
    w = world(Poses((0.0, 0.0, 0.0), (1.2, 0.8, 0.0), (-1.2, -0.8, 0.0), (-1.0, 0.5)), config)
    w.drive(0, vx, vy)
    inner = (config.field_length / 2 - config.robot_radius, config.field_width / 2 - config.robot_radius)
    transient = math.hypot(vx, vy) * config.dt + config.collision_slop
    for _ in range(1500):
        w.step(QUIET)
        for coord, limit in zip(w.robots[0].position, inner):
            assert abs(coord) - limit <= transient
    for coord, limit in zip(w.robots[0].position, inner):
        assert abs(coord) - limit <= config.collision_slop + 1e-6


@pytest.mark.spec("SOC-4")
@pytest.mark.parametrize("force", [CFG.drive_max_force, 200.0])
def test_robots_do_not_pass_through_each_other(force):
    config = make_config(drive_max_force=force)
    w = world(Poses((-0.5, 0.0, 0.0), (0.5, 0.0, math.pi), (0.0, 0.8, 0.0), (-1.0, -0.8)), config)
    w.drive(0, 3.0, 0.0)
    w.drive(1, -3.0, 0.0)
    contact = 2 * config.robot_radius
    for _ in range(1000):
        w.step(QUIET)
        gap = w.robots[1].position.x - w.robots[0].position.x
        assert gap >= contact - 6.0 * config.dt - config.collision_slop
    assert gap >= contact - config.collision_slop - 1e-6


@pytest.mark.spec("SOC-3", "SOC-6")
@pytest.mark.parametrize("speed", [2.5, 10.0])
def test_ball_does_not_pass_through_walls(speed):
    w = world(Poses((-1.0, 0.0, math.pi), (1.2, 0.8, 0.0), (1.2, -0.8, 0.0), (-1.0 - 0.1145, 0.0)))
    assert w.kick(0, speed, 0.0)
    inner = CFG.field_length / 2 - CFG.ball_radius
    for _ in range(2000):
        w.step(QUIET)
        assert abs(w.ball.position.x) - inner <= speed * CFG.dt + CFG.collision_slop
        assert abs(w.ball.position.y) <= CFG.field_width / 2 - CFG.ball_radius
    assert abs(w.ball.position.x) <= inner


@pytest.mark.spec("SOC-6")
def test_kick_needs_the_ball_at_feet_and_sets_its_velocity():
    # ball 3 mm in front of learner_0 (default start): kicks connect
    start = Poses(CFG.learner_0_start, CFG.learner_1_start, CFG.opponent_start, CFG.ball_start)
    w = world(start)
    assert w.kick(0, CFG.pass_speed, 0.0)
    assert tuple(w.ball.velocity) == (CFG.pass_speed, 0.0)
    assert w.kick(0, CFG.dribble_speed, 0.0)  # a second kick replaces, not adds
    assert tuple(w.ball.velocity) == (CFG.dribble_speed, 0.0)
    # learner_1 is 1.1 m from the ball: no effect
    assert not w.kick(1, CFG.pass_speed, 0.0)
    assert tuple(w.ball.velocity) == (CFG.dribble_speed, 0.0)


@pytest.mark.spec("SOC-9", "SOC-6")
def test_actions_in_the_env():
    cfg = make_config(move_noise=0.0, angle_noise=0.0)
    env = parallel_env(move_noise=0.0, angle_noise=0.0)

    def after(a0, a1=STOP):
        env.reset(seed=0)
        env.step({"learner_0": a0, "learner_1": a1})
        return env.poses(), env.world

    poses, _ = after(TURN_LEFT)
    assert poses.learner_0[2] == pytest.approx(5 * math.pi / 180, abs=1e-15)
    poses, _ = after(TURN_RIGHT)
    assert poses.learner_0[2] == pytest.approx(-5 * math.pi / 180, abs=1e-15)
    # learner_1 faces 180°, the ball is at atan2(-0.3, -1.0855) = -164.55°, a
    # bearing of +15.45°: turning toward the ball turns left by 5°
    poses, _ = after(STOP, TURN_TO_BALL)
    assert poses.learner_1[2] == pytest.approx(math.pi + 5 * math.pi / 180, abs=1e-12)
    # learner_0 has the ball dead ahead (bearing 0): turning toward it turns by 0
    poses, _ = after(TURN_TO_BALL)
    assert poses.learner_0[2] == 0.0
    _, w = after(FORWARD)
    assert w.commands[0] == (cfg.forward_speed, 0.0)
    assert w.robots[0].velocity.x == pytest.approx(cfg.drive_max_force / cfg.robot_mass * cfg.dt)
    _, w = after(PASS_KICK)
    assert w.ball.velocity.x == pytest.approx(cfg.pass_speed - cfg.rolling_friction * cfg.gravity * cfg.dt)
    _, w = after(DRIBBLE_KICK)
    assert w.ball.velocity.x == pytest.approx(cfg.dribble_speed - cfg.rolling_friction * cfg.gravity * cfg.dt)
    # every action but forward commands standing still
    for a in (STOP, TURN_LEFT, TURN_RIGHT, TURN_TO_BALL, DRIBBLE_KICK, PASS_KICK):
        _, w = after(a)
        assert w.commands[0] == (0.0, 0.0)
