"""The coarse and fine readings of the observation bins, a configuration option (SOC-10a, SI-15).

Expected bins are worked out by hand from the clause: octant 0 front
[-22.5°, 22.5°), counting counter-clockwise in 45° steps; decant 0 front
[-18°, 18°), in 36° steps; ring 0 below 0.5 m; ball 0 at the feet (surface
gap <= 1 cm within ±30°); mate 0 at <= 0.40 m.  ``coarse`` is fig5 without
the rings: ball 1 + quadrant, opponent pentant.  ``fine``: ball
1 + 2*octant + ring, opponent 2*decant + ring, mate 1 + octant.
Robot radius 0.09 m, ball radius 0.0215 m.
"""

import math

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol.sim.soccer as soccer
from xol.errors import ConfigError, ObservationError
from xol.sim.soccer import (
    GYM_ID,
    OBSERVATION_BINS,
    Poses,
    flatten,
    make_config,
    n_observations,
    observation_from_poses,
    pass_policy,
    sizes,
    unflatten,
)
from xol.sim.soccer.env import SoccerPassEnv, SoccerPassSpecEnv
from xol.sim.soccer.observation import READING_SIZES, coarse_from_fig5, decant, octant
from xol.sim.soccer.policies import policy_for
from xol.sim.soccer.trial import run_trial

DEG = math.pi / 180
COARSE, FIG5, FINE = (make_config(observation_bins=b) for b in ("coarse", "fig5", "fine"))


def polar(r, bearing_deg, origin=(0.0, 0.0)):
    a = bearing_deg * DEG
    return (origin[0] + r * math.cos(a), origin[1] + r * math.sin(a))


# --- the option ----------------------------------------------------------------------------


@pytest.mark.spec("SOC-10a")
def test_the_option_and_its_sizes():
    assert OBSERVATION_BINS == ("coarse", "fig5", "fine")
    assert tuple(sorted(READING_SIZES)) == OBSERVATION_BINS
    assert soccer.SoccerConfig().observation_bins == "fig5"
    assert [sizes(c) for c in (COARSE, FIG5, FINE)] == [(5, 5, 5, 4, 5), (9, 10, 5, 4, 5), (17, 20, 9, 4, 9)]
    # 5*5*5*4*5, 9*10*5*4*5, 17*20*9*4*9
    assert [n_observations(c) for c in (COARSE, FIG5, FINE)] == [2500, 9000, 110160]
    assert sizes(FIG5) == soccer.SIZES and n_observations(FIG5) == soccer.N_OBSERVATIONS


@pytest.mark.spec("SOC-10a")
@pytest.mark.parametrize("value", ["medium", "Fig5", "", None, 5, ("fig5",)])
def test_an_unknown_reading_is_a_config_error(value):
    with pytest.raises(ConfigError, match=r"\[SOC-10a\] observation_bins must be one of"):
        make_config(observation_bins=value)
    with pytest.raises(ConfigError, match="SOC-10a"):
        soccer.SoccerConfig(observation_bins=value)


@pytest.mark.spec("SOC-10a", "REP-3a")
def test_the_option_is_neutral_in_the_job_digest():
    from xol.sim.reproduce.experiment import JobConfig, digest_fields

    assert "observation_bins" not in digest_fields(FIG5)
    assert digest_fields(COARSE)["observation_bins"] == "coarse"
    plain, fig5 = JobConfig(), JobConfig(soccer=(("observation_bins", "fig5"),))
    assert plain.digest() == fig5.digest()
    assert (
        len({plain.digest(), *(JobConfig(soccer=(("observation_bins", b),)).digest() for b in ("coarse", "fine"))}) == 3
    )
    with pytest.raises(ConfigError, match="SOC-10a"):
        JobConfig(soccer=(("observation_bins", "medium"),))


# --- bins worked out by hand ---------------------------------------------------------------


def worked_example():
    # spec/soccer.md, SOC-10a: learner_0 at the origin facing +x; the ball 0.3 m at bearing 30°;
    # the opponent 0.8 m at 100°; learner_1 1 m at -60°, facing 90° (it sees learner_0 at 30°)
    return Poses((0.0, 0.0, 0.0), (*polar(1.0, -60), 90 * DEG), (*polar(0.8, 100), 0.0), polar(0.3, 30))


@pytest.mark.spec("SOC-10a", "SOC-10", "SOC-11")
@pytest.mark.parametrize(
    "config, expected, flat",
    [
        # ball 1+2*0+0, opponent 2*1+1 (pentant 1 = [36°, 108°), far), mate 1+3 (right), dest right 2, self 1+0
        (FIG5, (1, 3, 4, 2, 1), 1391),
        # ball 1+0, opponent pentant 1, the rest as fig5
        (COARSE, (1, 1, 4, 2, 1), 691),
        # ball 1+2*1+0 (octant 1 = [22.5°, 67.5°)), opponent 2*3+1 (decant 3 = [90°, 126°)),
        # mate 1+7 (octant 7 = [-67.5°, -22.5°)), dest 2, self 1+1 (30°, octant 1)
        (FINE, (3, 7, 8, 2, 2), 22016),
    ],
)
def test_the_worked_example_of_the_clause(config, expected, flat):
    assert observation_from_poses(worked_example(), config)[0] == expected
    assert flatten(expected, sizes(config)) == flat and unflatten(flat, sizes(config)) == expected


@pytest.mark.spec("SOC-10a")
def test_scene_two_in_the_coarse_and_fine_readings():
    # test_soccer_observation.test_scene_two: learner_0 at the origin facing +y; ball 0.3 m to its
    # left; opponent 1 m behind; learner_1 close (0.36 m) at (0.3, 0.2) facing +x
    p = Poses((0.0, 0.0, math.pi / 2), (0.3, 0.2, 0.0), (0.0, -1.0, 0.0), (-0.3, 0.0))
    # l0: ball at 90°, near: coarse 1+1, fine 1+2*2+0; opponent at 180°: pentant 3, decant 5, far
    #     -> 2*5+1; mates close -> 0; ball->mate -71.6° -> right 2
    # l1: ball at -161.6° (198.4°), 0.63 m far: coarse 1+2, fine octant 4 -> 1+8+1;
    #     opponent at -104.0° (256°): pentant 4, decant 7 -> 2*7+1; mates close; aligned 0
    assert observation_from_poses(p, COARSE) == ((2, 3, 0, 2, 0), (3, 4, 0, 0, 0))
    assert observation_from_poses(p, FINE) == ((5, 11, 0, 2, 0), (10, 15, 0, 0, 0))


@pytest.mark.spec("SOC-10a")
@pytest.mark.parametrize(
    "r, bearing_deg, fig5, coarse, fine",
    [
        (0.3, 30, 1, 1, 3),  # quadrant 0 near: 1+0+0; 1+0; octant 1 near: 1+2+0
        (0.7, 200, 6, 3, 10),  # quadrant 2 far: 1+4+1; 1+2; octant 4 far: 1+8+1
        (0.2, -100, 7, 4, 13),  # quadrant 3 near: 1+6+0; 1+3; octant 6 ([247.5°, 292.5°)) near: 1+12+0
        (0.6, 10, 2, 1, 2),  # quadrant 0 far: 1+0+1; 1+0; octant 0 far: 1+0+1
        (0.12, 0, 0, 0, 0),  # 8.5 mm gap straight ahead: at the feet in every reading
        (0.12, 40, 1, 1, 3),  # touching but outside the ±30° cone: octant 1 near
    ],
)
def test_ball_bin_in_each_reading(r, bearing_deg, fig5, coarse, fine):
    p = Poses((0.0, 0.0, 0.0), (-1.0, -0.8, 0.0), (1.0, 0.8, 0.0), polar(r, bearing_deg))
    assert [observation_from_poses(p, c)[0][0] for c in (FIG5, COARSE, FINE)] == [fig5, coarse, fine]


@pytest.mark.spec("SOC-10a")
@pytest.mark.parametrize(
    "r, bearing_deg, fig5, coarse, fine",
    [
        (0.3, 170, 4, 2, 10),  # pentant 2 ([108°, 180°)) near: 4; 2; decant 5 ([162°, 198°)) near: 10
        (1.0, -20, 1, 0, 19),  # pentant 0 far: 1; 0; decant 9 ([-54°, -18°)) far: 2*9+1
        (0.7, 20, 1, 0, 3),  # pentant 0 far; decant 1 ([18°, 54°)) far: 2*1+1
        (0.4, 110, 4, 2, 6),  # pentant 2 near; decant 3 ([90°, 126°)) near: 6
    ],
)
def test_opponent_bin_in_each_reading(r, bearing_deg, fig5, coarse, fine):
    p = Poses((0.0, 0.0, 0.0), (-1.0, -0.8, 0.0), (*polar(r, bearing_deg), 0.0), (0.0, -0.6))
    assert [observation_from_poses(p, c)[0][1] for c in (FIG5, COARSE, FINE)] == [fig5, coarse, fine]


@pytest.mark.spec("SOC-10a")
@pytest.mark.parametrize(
    "r, bearing_deg, fig5, fine",
    [
        (0.40, 0, 0, 0),  # at most 40 cm: close in every reading
        (0.6, 80, 2, 3),  # quadrant 1: 1+1; octant 2 ([67.5°, 112.5°)): 1+2
        (0.6, 50, 2, 2),  # quadrant 1; octant 1
        (1.0, 170, 3, 5),  # quadrant 2; octant 4 ([157.5°, 202.5°))
        (1.0, -30, 1, 8),  # quadrant 0; octant 7
    ],
)
def test_mate_bin_in_each_reading(r, bearing_deg, fig5, fine):
    p = Poses((0.0, 0.0, 0.0), (*polar(r, bearing_deg), 0.0), (1.0, 0.8, 0.0), (0.0, -0.6))
    got = [observation_from_poses(p, c)[0][2] for c in (FIG5, COARSE, FINE)]
    assert got == [fig5, fig5, fine]  # coarse keeps fig5's mate


@pytest.mark.spec("SOC-10a")
def test_octant_and_decant_edges():
    # an edge belongs to the sector counter-clockwise of it
    assert octant(math.pi / 8) == 1  # (π/8 + π/8) // (π/4), exactly 1
    assert octant(-math.pi / 8) == 0
    assert [octant(b * DEG) for b in (0, 22.4, 67.4, 67.6, 180, -180, -22.6, -67.6)] == [0, 0, 1, 2, 4, 4, 7, 6]
    assert decant(math.pi / 10) == 1
    assert decant(-math.pi / 10) == 0
    assert [decant(b * DEG) for b in (0, 17.9, 53.9, 54.1, 180, -180, -18.1, -54.1)] == [0, 0, 1, 2, 5, 5, 9, 8]


# --- flatten, unflatten ----------------------------------------------------------------------


@pytest.mark.spec("SOC-10a", "SOC-10")
def test_flat_encoding_over_each_readings_sizes():
    # the place values of (ball, opponent, mate, destination, self): coarse 500, 100, 20, 5, 1;
    # fine 20*9*4*9 = 6480, 9*4*9 = 324, 36, 9, 1
    units = [(1, 0, 0, 0, 0), (0, 1, 0, 0, 0), (0, 0, 1, 0, 0), (0, 0, 0, 1, 0), (0, 0, 0, 0, 1)]
    assert [flatten(u, sizes(COARSE)) for u in units] == [500, 100, 20, 5, 1]
    assert [flatten(u, sizes(FINE)) for u in units] == [6480, 324, 36, 9, 1]
    assert flatten((4, 4, 4, 3, 4), sizes(COARSE)) == 2499
    assert flatten((16, 19, 8, 3, 8), sizes(FINE)) == 110159
    for n, radix in ((2500, sizes(COARSE)), (110160, sizes(FINE))):
        assert all(flatten(unflatten(i, radix), radix) == i for i in range(0, n, 7))
        assert flatten(unflatten(np.int64(n - 1), list(radix)), radix) == n - 1


@pytest.mark.spec("SOC-10a")
@settings(max_examples=300, deadline=None)
@given(st.sampled_from(OBSERVATION_BINS), st.data())
def test_flatten_and_unflatten_are_inverse(reading, data):
    radix = READING_SIZES[reading]
    tup = tuple(data.draw(st.integers(0, n - 1)) for n in radix)
    index = flatten(tup, radix)
    assert 0 <= index < math.prod(radix) and unflatten(index, radix) == tup


@pytest.mark.spec("SOC-10a", "SOC-10")
def test_flatten_and_unflatten_reject_what_lies_outside_the_readings_bins():
    for bad in [(5, 0, 0, 0, 0), (0, 5, 0, 0, 0), (0, 0, 0, 4, 0), (4, 4, 4, 3)]:
        with pytest.raises(ObservationError, match=r"\[SOC-10\]"):
            flatten(bad, sizes(COARSE))
    for bad in [(17, 0, 0, 0, 0), (0, 20, 0, 0, 0), (0, 0, 9, 0, 0), (0, 0, 0, 0, 9)]:
        with pytest.raises(ObservationError, match=r"\[SOC-10\]"):
            flatten(bad, sizes(FINE))
    for bad, radix in [(2500, sizes(COARSE)), (110160, sizes(FINE)), (-1, sizes(FINE)), (True, sizes(COARSE))]:
        with pytest.raises(ObservationError, match=r"\[SOC-10\]"):
            unflatten(bad, radix)
    for radix in [(9, 10, 5, 4), (1, 2, 3, 4, 5), "fig5", None, (9, 10, 5, 5, 4)]:
        with pytest.raises(ObservationError, match=r"\[SOC-10a\] sizes are those of a reading"):
            flatten((0, 0, 0, 0, 0), radix)
        with pytest.raises(ObservationError, match="SOC-10a"):
            unflatten(0, radix)


@pytest.mark.spec("SOC-10a")
def test_coarse_from_fig5_drops_the_rings():
    # ball 0 stays; 1+2q+ring -> 1+q; opponent 2p+ring -> p
    assert [coarse_from_fig5((b, 0, 0, 0, 0))[0] for b in range(9)] == [0, 1, 1, 2, 2, 3, 3, 4, 4]
    assert [coarse_from_fig5((0, o, 0, 0, 0))[1] for o in range(10)] == [0, 0, 1, 1, 2, 2, 3, 3, 4, 4]
    assert coarse_from_fig5((5, 7, 3, 2, 4)) == (3, 3, 3, 2, 4)


# --- the envs and what is built on them --------------------------------------------------------


@pytest.mark.spec("SOC-10a", "SOC-11", "SOC-15")
@pytest.mark.parametrize("reading", ["coarse", "fine"])
@pytest.mark.parametrize("env_class", [SoccerPassEnv, SoccerPassSpecEnv])
def test_env_observations_are_the_readings(env_class, reading):
    cfg = make_config(decision_period=20, observation_bins=reading)
    env = env_class(cfg)
    space = env.observation_space("learner_0")
    assert space.n == n_observations(cfg) and env.observation_space("learner_1") is space
    obs, infos = env.reset(seed=3)
    for k in range(150):
        tuples = observation_from_poses(env.poses(), cfg)
        for agent, tup in zip(("learner_0", "learner_1"), tuples):
            assert infos[agent]["observation_tuple"] == tup
            assert obs[agent] == flatten(tup, sizes(cfg)) and type(obs[agent]) is np.int64
            assert space.contains(obs[agent])
        if not env.agents:
            break
        obs, _, _, _, infos = env.step({"learner_0": k % 7, "learner_1": (3 * k) % 7})


@pytest.mark.spec("SOC-10a", "SOC-15")
@pytest.mark.parametrize("reading", ["coarse", "fine"])
def test_parallel_api_under_each_reading(reading):
    from pettingzoo.test import parallel_api_test

    env = soccer.parallel_env(decision_period=50, observation_bins=reading)
    parallel_api_test(env, num_cycles=200)


@pytest.mark.spec("SOC-10a", "SOC-16")
@pytest.mark.parametrize("reading", ["coarse", "fine"])
def test_gym_view_follows_the_reading_and_tells_the_pass_policy(reading):
    from gymnasium.utils.env_checker import check_env

    check_env(gym.make(GYM_ID, decision_period=10, observation_bins=reading).unwrapped)
    # learner_1 stands still; the partner, pass_policy, reads the bins of the reading and passes
    env = gym.make(GYM_ID, agent="learner_1", partner_policy=pass_policy, observation_bins=reading).unwrapped
    assert env.observation_space.n == n_observations(env.env.config)
    obs, info = env.reset(seed=4)
    assert unflatten(obs, sizes(env.env.config)) == info["observation_tuple"]
    done = False
    while not done:
        obs, reward, done, _, info = env.step(0)
    assert info["outcome"] == "success" and reward == 1.0


@pytest.mark.spec("SOC-10a", "SOC-12")
def test_the_pass_policy_plays_the_same_trial_in_every_reading():
    # pass_policy reads only "ball at the feet" (bin 0) and the destination, which every reading
    # has alike, so its trial from the start is the same: the 144-step success of SI-12
    results = {
        b: run_trial(SoccerPassEnv(make_config(observation_bins=b)), (pass_policy, pass_policy), 0)
        for b in OBSERVATION_BINS
    }
    assert set(results.values()) == {results["fig5"]}
    assert results["fig5"].outcome == "success" and results["fig5"].steps == 144


@pytest.mark.spec("SOC-10a")
def test_policy_for_binds_the_sizes_of_a_decoding_policy_only():
    assert policy_for(pass_policy, FIG5) is pass_policy
    assert policy_for(soccer.random_policy, FINE) is soccer.random_policy
    bound = policy_for(pass_policy, FINE)
    rng = np.random.default_rng(0)
    # at the feet and aligned -> pass; at the feet, mate to the right -> turn right
    assert bound(flatten((0, 0, 1, 0, 1), sizes(FINE)), rng) == 6
    assert bound(flatten((0, 0, 1, 2, 1), sizes(FINE)), rng) == 3
    assert bound(flatten((3, 0, 1, 0, 1), sizes(FINE)), rng) == 0  # not at the feet: stop
    with pytest.raises(ObservationError, match="SOC-10"):
        pass_policy(flatten((16, 0, 0, 0, 0), sizes(FINE)), rng)  # a fine index is beyond fig5's 9000


@pytest.mark.spec("SOC-10a", "VIS-12")
@pytest.mark.parametrize("reading", ["coarse", "fine"])
def test_the_camera_in_the_loop_bins_in_the_simulators_reading(reading):
    from xol.sim.vision import make_camera_env

    env = make_camera_env(decision_period=100, noise="none", seed=0, observation_bins=reading)
    radix = sizes(env.config)
    assert env.observation_space("learner_0").n == math.prod(radix)
    obs, infos = env.reset(seed=0)
    for _ in range(3):
        for agent in env.possible_agents:
            tup = infos[agent]["observation_tuple"]
            assert obs[agent] == flatten(tup, radix)
            assert len(tup) == 5 and all(0 <= v < n for v, n in zip(tup, radix))
        obs, _, _, _, infos = env.step({"learner_0": 4, "learner_1": 1})
    # without noise the camera's reading of the poses is the simulator's, as in the fig5 reading
    assert infos["learner_0"]["observation_tuple"] == infos["learner_0"]["true_observation_tuple"]


@pytest.mark.spec("SOC-10a", "REP-9")
@pytest.mark.parametrize("reading, n", [("coarse", 2500), ("fine", 110160)])
def test_the_reproductions_learners_are_sized_by_the_reading(reading, n):
    from xol.sim.reproduce.experiment import Job, JobConfig
    from xol.sim.reproduce.jobs import run_job

    cfg = JobConfig(trials=2, block=2, soccer=(("decision_period", 50), ("observation_bins", reading)))
    result = run_job(Job("improved_parp", 0.8, 0, cfg))
    assert result["status"] == "complete" and result["config"]["soccer"]["observation_bins"] == reading
    assert all(m["rules"] == n * 7 for m in result["memory"].values())
