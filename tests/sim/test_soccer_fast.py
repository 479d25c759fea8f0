"""The fast forms of the simulator equal its spec forms, bit for bit (SOC-7, SOC-10, SOC-14; issue 13).

``SoccerPassEnv`` (one step written out over plain floats, Chipmunk called
directly, the noise drawn in chunks) against ``SoccerPassSpecEnv`` (the
clauses step by step: ``World.step``, ``World.poses``,
``learner_observation``, ``judge_outcome``, the whole noise table at
reset); ``observe_pair`` against ``learner_observation``, and the fast env's
observer of each reading of the bins (SOC-10a) against it in that reading;
``NoiseRows`` against ``noise_table_spec``, including the generator's state
after a trial.
A short job of the reproduction writes the same job file with either env,
and the committed example's first block is reproduced.
"""

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol.sim.soccer as soccer
from xol.sim.soccer import Poses, SoccerConfig, learner_observation, make_config
from xol.sim.soccer.env import SoccerPassEnv, SoccerPassSpecEnv
from xol.sim.soccer.noise import N_COLUMNS, NoiseRows, noise_table_spec
from xol.sim.soccer.observation import (
    READING_SIZES,
    coarse_from_fig5,
    coarse_tables,
    observation_constants,
    observe_pair,
    pair_observer,
)

sys.path.insert(0, str(Path(__file__).parent))
from test_soccer_determinism import assert_same, trajectory  # noqa: E402

CFG = SoccerConfig()
READINGS = ("coarse", "fig5", "fine")
EXAMPLE = Path(__file__).parents[2] / "sim" / "reproduce" / "example"

# Angles on and next to the sector edges (multiples of 5°, 36°, 45°, and 18°, 22.5° of the fine
# reading), where a bin could flip.
_edges = st.sampled_from([k * math.pi / 180 * d for d in (5, 18, 22.5, 36, 45) for k in range(-8, 9)])
_angle = st.one_of(
    st.floats(-math.pi, math.pi),
    _edges,
    _edges.map(lambda a: math.nextafter(a, math.inf)),
    _edges.map(lambda a: math.nextafter(a, -math.inf)),
)
_x = st.floats(-1.41, 1.41, allow_subnormal=False)
_y = st.floats(-0.91, 0.91, allow_subnormal=False)


def _near(centre, r):
    """Points at distances around ``r`` (the bins' thresholds) from ``centre`` in any direction."""
    return st.tuples(st.floats(0.98 * r, 1.02 * r), st.floats(-math.pi, math.pi)).map(
        lambda p: (centre[0] + p[0] * math.cos(p[1]), centre[1] + p[0] * math.sin(p[1]))
    )


@st.composite
def poses(draw):
    a = (draw(_x), draw(_y), draw(_angle))
    b_xy = draw(st.one_of(st.tuples(_x, _y), _near(a, CFG.min_pass_distance)))
    b = (*b_xy, draw(_angle))
    o = draw(st.one_of(st.tuples(_x, _y), _near(a, CFG.near_distance), _near(b, CFG.near_distance)))
    feet = CFG.robot_radius + CFG.ball_radius + CFG.kick_reach
    q = draw(st.one_of(st.tuples(_x, _y), _near(a, feet), _near(b, feet), _near(a, CFG.near_distance)))
    return Poses(a, b, (*o, 0.0), q)


@pytest.mark.spec("SOC-19", "SOC-10")
@settings(max_examples=500, deadline=None)
@given(poses())
def test_observe_pair_equals_learner_observation(p):
    t0, t1, f0, f1 = observe_pair(*p.learner_0, *p.learner_1, *p.opponent[:2], *p.ball, observation_constants(CFG))
    assert (t0, t1) == (learner_observation(p, CFG, 0), learner_observation(p, CFG, 1))
    assert (f0, f1) == (soccer.flatten(t0), soccer.flatten(t1))


@pytest.mark.spec("SOC-19", "SOC-10a")
@settings(max_examples=500, deadline=None)
@given(poses(), st.sampled_from(READINGS))
def test_the_fast_envs_observer_equals_learner_observation_in_each_reading(p, reading):
    cfg = make_config(observation_bins=reading)
    t0, t1, f0, f1 = pair_observer(cfg)(
        *p.learner_0, *p.learner_1, *p.opponent[:2], *p.ball, observation_constants(cfg)
    )
    assert (t0, t1) == (learner_observation(p, cfg, 0), learner_observation(p, cfg, 1))
    assert (f0, f1) == (soccer.flatten(t0, READING_SIZES[reading]), soccer.flatten(t1, READING_SIZES[reading]))


@pytest.mark.spec("SOC-19", "SOC-10a")
@settings(max_examples=500, deadline=None)
@given(poses())
def test_the_coarse_table_of_observe_pair_equals_the_spec_forms_coarse_tuples(p):
    # the coarse reading is a function of the fig5 tuple: the table of observe_pair's flat fig5
    # index, and coarse_from_fig5 of the spec form's fig5 tuple, give the spec form's coarse tuple
    coarse = make_config(observation_bins="coarse")
    tuples, flats = coarse_tables()
    _, _, f0, f1 = observe_pair(*p.learner_0, *p.learner_1, *p.opponent[:2], *p.ball, observation_constants(CFG))
    for learner, f in ((0, f0), (1, f1)):
        expected = learner_observation(p, coarse, learner)
        assert tuples[f] == expected == coarse_from_fig5(learner_observation(p, CFG, learner))
        assert flats[f] == soccer.flatten(expected, READING_SIZES["coarse"])


@pytest.mark.spec("SOC-10a")
def test_the_coarse_table_is_coarse_from_fig5_of_every_fig5_observation():
    tuples, flats = coarse_tables()
    assert len(tuples) == len(flats) == 9000
    assert all(tuples[i] == coarse_from_fig5(soccer.unflatten(i)) for i in range(9000))
    assert sorted(set(flats)) == list(range(2500))  # onto: every coarse observation comes from a fig5 one
    assert pair_observer(CFG) is observe_pair  # fig5: the fast twin itself, nothing in between


@pytest.mark.spec("SOC-19", "SOC-7")
@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.lists(st.integers(0, 3999), max_size=6), st.booleans())
def test_noise_rows_equal_the_table_and_leave_the_generator_alike(seed, reach, short):
    cfg = make_config(timeout=0.3) if short else CFG  # 100 rows: chunks meet the end of the table
    spec_rng, fast_rng = np.random.default_rng(seed), np.random.default_rng(seed)
    table = noise_table_spec(spec_rng, cfg)
    rows = NoiseRows(fast_rng, cfg)
    for step in sorted(r % cfg.timeout_steps for r in reach):
        got = rows.more(step)
        assert len(got) > step and got == table[: len(got)]
    rows.finish()
    assert fast_rng.bit_generator.state == spec_rng.bit_generator.state
    assert np.array_equal(noise_table_spec(fast_rng, cfg), noise_table_spec(spec_rng, cfg))
    assert all(len(r) == N_COLUMNS for r in rows.rows)


@pytest.mark.spec("SOC-19", "SOC-14", "SOC-7", "SOC-9", "SOC-12", "SOC-10a")
@pytest.mark.parametrize("reading", READINGS)
@pytest.mark.parametrize("period", [1, 3, 10])
def test_fast_env_equals_spec_env_over_whole_trials(period, reading):
    for seed in range(4 if reading == "fig5" else 2):
        cfg = make_config(decision_period=period, observation_bins=reading)
        assert_same(trajectory(seed, env=SoccerPassEnv(cfg)), trajectory(seed, env=SoccerPassSpecEnv(cfg)))


def _scripted(env, seed, trials):
    """Trials with kicks often (so passes, intercepts and short passes happen), reset without a seed after the first."""
    rng = np.random.default_rng([seed, 7])
    passer = soccer.policy_for(soccer.pass_policy, env.config)
    rows = []
    for t in range(trials):
        obs, infos = env.reset(seed=seed if t == 0 else None)
        rows.append(repr((sorted(obs.items()), infos)))
        while env.agents:
            # mostly the scripted pass policy, with random turns, forwards and kicks mixed in
            acts = {a: (passer(obs[a], rng) if rng.random() < 0.6 else int(rng.integers(7))) for a in env.agents}
            acts["learner_1"] = np.int64(acts["learner_1"])  # numpy actions take the checked path
            obs, rewards, terms, truncs, infos = env.step(acts)
            rows.append(
                repr(
                    (
                        sorted(obs.items()),
                        sorted(rewards.items()),
                        terms,
                        truncs,
                        infos,
                        [float.hex(float(v)) for pose in env.poses() for v in pose],
                        env.world.commands,
                    )
                )
            )
    return rows


@pytest.mark.spec("SOC-19", "SOC-14", "SOC-7", "SOC-12", "SOC-13", "SOC-10a")
@pytest.mark.parametrize("reading", READINGS)
def test_fast_env_equals_spec_env_with_kicks_and_unseeded_resets(reading):
    cfg = make_config(decision_period=5, observation_bins=reading)
    fast, spec = _scripted(SoccerPassEnv(cfg), 11, 12), _scripted(SoccerPassSpecEnv(cfg), 11, 12)
    assert_same(fast, spec)
    outcomes = {o for o in ("success", "intercept", "timeout", "short_pass") if any(f"'{o}'" in r for r in fast)}
    assert {"success", "intercept"} <= outcomes


def _job_bytes(monkeypatch, env_class, job):
    from xol.sim.reproduce import jobs

    monkeypatch.setattr(soccer, "SoccerPassEnv", env_class)
    # the timing block is the only part that is not a function of the job: fix it
    monkeypatch.setattr(jobs.time, "perf_counter", lambda: 0.0)
    monkeypatch.setattr(jobs.time, "process_time", lambda: 0.0)
    monkeypatch.setattr(jobs.socket, "gethostname", lambda: "host")
    monkeypatch.setattr(jobs.os, "getpid", lambda: 1)
    result = jobs.run_job(job)
    monkeypatch.undo()
    return (json.dumps(result, indent=1, sort_keys=True) + "\n").encode()


@pytest.mark.spec("SOC-19", "REP-1", "SOC-10a")
@pytest.mark.parametrize(
    "method,gamma,reading",
    [
        ("improved_parp", 0.8, "fig5"),
        ("random", None, "fig5"),
        ("improved_parp", 0.8, "coarse"),
        ("q_learning", None, "fine"),
    ],
)
def test_a_short_job_writes_the_same_file_with_the_fast_and_the_spec_env(monkeypatch, method, gamma, reading):
    from xol.sim.reproduce.experiment import Job, JobConfig

    soccer_config = (
        (("decision_period", 10),) if reading == "fig5" else (("decision_period", 10), ("observation_bins", reading))
    )
    job = Job(method, gamma, 1, JobConfig(trials=6, block=3, soccer=soccer_config))
    fast = _job_bytes(monkeypatch, SoccerPassEnv, job)
    spec = _job_bytes(monkeypatch, SoccerPassSpecEnv, job)
    assert fast == spec
    assert json.loads(fast)["decisions"] > 500


@pytest.mark.spec("SOC-19", "SOC-14", "REP-1")
def test_a_committed_job_file_is_rewritten_byte_for_byte(monkeypatch):
    # the whole PAPS job of seed 0 of the committed quick example (400 trials, a decision every
    # 10 steps), rerun with the fast env, its timing block set to the committed one
    from xol.sim.reproduce import jobs
    from xol.sim.reproduce.experiment import Job, JobConfig
    from xol.sim.reproduce.store import stored_results

    committed = stored_results(EXAMPLE)["paps-s0000"]  # loose or packed (REP-10b)
    timing = committed["timing"]
    cfg = committed["config"]
    learner = tuple(tuple(t) for t in cfg.get("learner", ()))  # the reproduction's state mark (REP-20)
    job = Job("paps", None, 0, JobConfig(trials=400, block=100, soccer=(("decision_period", 10),), learner=learner))
    clock = iter([0.0, timing["wall_s"]])
    cpu = iter([0.0, timing["cpu_s"]])
    monkeypatch.setattr(jobs.time, "perf_counter", lambda: next(clock))
    monkeypatch.setattr(jobs.time, "process_time", lambda: next(cpu))
    monkeypatch.setattr(jobs.socket, "gethostname", lambda: timing["host"])
    monkeypatch.setattr(jobs.os, "getpid", lambda: timing["pid"])
    result = jobs.run_job(job)
    # the committed digest is the one before PARP's level default changed, still this job's (REP-3b)
    assert job.config.accepts(committed["digest"], "paps") and result["digest"] == job.config.digest()
    assert json.loads(json.dumps(result)) == {**committed, "digest": result["digest"]}


@pytest.mark.spec("SOC-19", "REP-1")
def test_the_committed_example_is_reproduced():
    # the first block (100 trials) of the committed random job: the physics and the noise alone
    from xol.sim.reproduce.experiment import Job, JobConfig
    from xol.sim.reproduce.jobs import run_job
    from xol.sim.reproduce.store import stored_results

    committed = stored_results(EXAMPLE)["random-s0000"]
    assert committed["config"]["soccer"] == {"decision_period": 10} and committed["config"]["block"] == 100
    result = run_job(Job("random", None, 0, JobConfig(trials=100, block=100, soccer=(("decision_period", 10),))))
    assert result["blocks"][0] == committed["blocks"][0]


@pytest.mark.spec("SOC-19", "SOC-14")
def test_the_body_layout_is_recognised_and_the_call_fallback_gives_the_same_trials(monkeypatch):
    # the pinned pymunk's cpBody layout is found (so the fast step reads memory), and the
    # fallback through Chipmunk calls, used where a build's layout is not, plays the same trials
    from xol.sim.soccer import physics

    assert physics.BODY_LAYOUT is not None
    cfg = make_config(decision_period=5)
    fast = _scripted(SoccerPassEnv(cfg), 3, 4)
    monkeypatch.setattr(physics, "BODY_LAYOUT", None)
    env = SoccerPassEnv(cfg)
    env.reset(seed=0)
    assert isinstance(env._views[0], physics.CallView)
    assert_same(_scripted(env, 3, 4), fast)
    assert_same(fast, _scripted(SoccerPassSpecEnv(cfg), 3, 4))


@pytest.mark.spec("SOC-19", "SOC-3")
def test_a_world_built_without_space_add_s_checks_is_the_world_space_add_builds(monkeypatch):
    # the field model's _add stands for Space.add while a World is built: the space knows the
    # same objects, and the trials are the same bit for bit
    from xol.sim.field import world as field_world
    from xol.sim.soccer import physics

    start = Poses(CFG.learner_0_start, CFG.learner_1_start, CFG.opponent_start, CFG.ball_start)
    w = physics.World(CFG, start)
    assert set(w.space.bodies) == {*w.robots, *w.controls, w.ball}
    assert len(w.space.shapes) == 8 and len(w.space.constraints) == 4
    assert all(s.space is w.space for s in w.space.shapes) and all(b.space is w.space for b in w.space.bodies)
    cfg = make_config(decision_period=5)
    spec = _scripted(SoccerPassSpecEnv(cfg), 5, 4)
    monkeypatch.setattr(
        field_world, "_add", lambda space, bodies, shapes, constraints: space.add(*bodies, *shapes, *constraints)
    )
    assert_same(_scripted(SoccerPassSpecEnv(cfg), 5, 4), spec)


@pytest.mark.spec("SOC-19", "SOC-3", "SOC-4", "SOC-5", "SOC-6")
@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 400))
def test_the_lean_world_steps_as_the_world(seed, steps):
    # LeanWorld (walls, controls and joints as bare Chipmunk objects) against World, driven
    # by the same random commands, kicks and noise: the same poses and velocities, bit for bit
    from xol.sim.soccer.physics import LeanWorld, World

    start = Poses(CFG.learner_0_start, CFG.learner_1_start, CFG.opponent_start, CFG.ball_start)
    traces = []
    for cls in (World, LeanWorld):
        rng = np.random.default_rng(seed)
        w = cls(CFG, start)
        trace = []
        for _ in range(steps):
            for i in range(3):
                w.drive(i, *rng.uniform(-0.6, 0.6, 2))
            if rng.random() < 0.05:
                w.turn(int(rng.integers(2)), float(rng.uniform(-0.1, 0.1)))
            if rng.random() < 0.1:
                w.kick(int(rng.integers(2)), 1.5, float(rng.uniform(-0.1, 0.1)))
            w.step(rng.uniform(-0.1, 0.1, 8).tolist())
            trace.append([float.hex(v) for b in (*w.robots, w.ball) for v in (*b.position, *b.velocity, b.angle)])
        traces.append(trace)
        del w
    assert traces[0] == traces[1]


@pytest.mark.spec("SOC-3")
def test_a_lean_world_frees_its_bare_objects_before_pymunk_frees_its_own():
    # built and dropped many times, and with its space or a robot kept beyond the world
    from xol.sim.soccer.physics import LeanWorld

    start = Poses(CFG.learner_0_start, CFG.learner_1_start, CFG.opponent_start, CFG.ball_start)
    kept = []
    for k in range(200):
        w = LeanWorld(CFG, start)
        w.step([0.0] * 8)
        if k % 50 == 0:
            kept.append((w.space, w.robots[0]))
        assert len(w.space.shapes) == 4 and len(w.space.constraints) == 0 and len(w.space.bodies) == 4
        del w
    # the world closed as it went: the space kept is empty, the robot kept is in no space and keeps its state
    assert not kept[0][0].shapes and not kept[0][0].bodies and kept[0][1].space is None
    assert kept[0][1].position.x == CFG.learner_0_start[0]  # told to stand still, it has not moved
    kept.clear()


@pytest.mark.spec("SOC-19", "SOC-10")
@settings(max_examples=300, deadline=None)
@given(
    st.one_of(
        st.floats(-20.0, 20.0),
        st.sampled_from([0.0, -0.0, -1e-300, -1e-17, 2 * math.pi, math.nextafter(2 * math.pi, 0)]),
    )
)
def test_the_sector_tables_equal_int_floor_mod(beta):
    # observe_pair looks up int(x // width) % n of x = (beta + offset) % 2π in a table
    from xol.sim.soccer.observation import _FIFTH, _QUARTER, _SECTOR4, _SECTOR5, TWO_PI

    x = (beta + math.pi / 4) % TWO_PI
    assert _SECTOR4[x // _QUARTER] == int(x // _QUARTER) % 4
    x = (beta + math.pi / 5) % TWO_PI
    assert _SECTOR5[x // _FIFTH] == int(x // _FIFTH) % 5
    assert _SECTOR4[beta % TWO_PI // _QUARTER] == int(beta % TWO_PI // _QUARTER) % 4
