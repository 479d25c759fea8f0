"""The observation bins (SOC-10, SOC-11), checked on scenes worked out by hand.

Bins, from spec/soccer.md: quadrant 0 front [-45°, 45°), 1 left, 2 back,
3 right; pentant 0 front [-36°, 36°), counting counter-clockwise; ring 0
below 0.5 m; ball 0 "at feet" (surface gap <= 1 cm within ±30°); mate 0 at
<= 0.40 m; destination 0 aligned (<= 5°), 1 left, 2 right, 3 behind.
Robot radius 0.09 m, ball radius 0.0215 m.
"""

import math

import pytest

from xol.errors import ObservationError
from xol.sim.soccer import Poses, SoccerConfig, flatten, observation_from_poses, parallel_env, unflatten
from xol.sim.soccer.observation import pentant, quadrant

CFG = SoccerConfig()
DEG = math.pi / 180


@pytest.mark.spec("SOC-10")
def test_sector_edges():
    # half-open sectors: an edge belongs to the sector counter-clockwise of it
    assert [quadrant(b * DEG) for b in (0, 44.9, 45, 134.9, 135, 180, -135.1, -135, -45.1, -45)] == [
        0,
        0,
        1,
        1,
        2,
        2,
        2,
        3,
        3,
        0,
    ]
    assert [pentant(b * DEG) for b in (0, 35.9, 36, 107.9, 108, 179, -180, -108.1, -108, -36.1, -36)] == [
        0,
        0,
        1,
        1,
        2,
        2,
        3,
        3,
        4,
        4,
        0,
    ]


@pytest.mark.spec("SOC-10", "SOC-11")
def test_scene_one():
    # learner_0 at the origin facing +x with the ball 8.5 mm in front of its surface;
    # learner_1 1 m ahead facing back; opponent 1 m to the left of learner_0.
    p = Poses((0.0, 0.0, 0.0), (1.0, 0.0, math.pi), (0.0, 1.0, 0.0), (0.12, 0.0))
    l0, l1 = observation_from_poses(p, CFG)
    # l0: ball at feet 0; opponent at 90°, pentant 1, far -> 2*1+1 = 3; mate 1 m
    #     in front -> 1+0; kick direction 0° = ball->mate direction -> aligned 0;
    #     l1 sees l0 straight ahead -> 1.
    assert l0 == (0, 3, 1, 0, 1)
    # l1: ball 0.88 m straight ahead but not at feet -> 1+2*0+1 = 2; opponent at
    #     135°-180° = -45°, pentant 4, far (1.41 m) -> 9; mate ahead -> 1;
    #     ball->mate points to 180° = l1's heading -> aligned 0; l0 sees l1 ahead -> 1.
    assert l1 == (2, 9, 1, 0, 1)


@pytest.mark.spec("SOC-10", "SOC-11")
def test_scene_two():
    # learner_0 at the origin facing +y; ball 0.3 m to its left (world -x);
    # opponent 1 m behind it; learner_1 close at (0.3, 0.2) facing +x.
    p = Poses((0.0, 0.0, math.pi / 2), (0.3, 0.2, 0.0), (0.0, -1.0, 0.0), (-0.3, 0.0))
    l0, l1 = observation_from_poses(p, CFG)
    # l0: ball bearing 180°-90° = 90° (left, quadrant 1), 0.3 m near -> 1+2*1+0 = 3;
    #     opponent bearing -90°-90° = -180° -> pentant 3, far -> 7;
    #     mate 0.36 m <= 0.40 -> 0; ball->mate atan2(0.2, 0.6) = 18.4°, minus 90°
    #     = -71.6° -> right 2; seen from mate: also 0.36 m -> 0.
    assert l0 == (3, 7, 0, 2, 0)
    # l1: ball at (-0.6, -0.2): 198.4° -> -161.6° (back, 2), 0.63 m far -> 1+4+1 = 6;
    #     opponent at (-0.3, -1.2): -104.0° -> pentant 4, far -> 9; mate close -> 0;
    #     ball->mate (0.3, 0) -> 0° = heading -> aligned 0; close -> 0.
    assert l1 == (6, 9, 0, 0, 0)


@pytest.mark.spec("SOC-10")
@pytest.mark.parametrize(
    "gap, angle_deg, expected",
    [
        (0.005, 0, 0),  # at feet
        (0.005, 29, 0),  # still inside the ±30° kick cone
        (0.005, 31, 1),  # front quadrant, near: 1+2*0+0
        (0.005, 180, 5),  # touching but behind: back quadrant, near: 1+2*2+0
        (0.015, 0, 1),  # 1.5 cm gap is beyond the 1 cm kick reach
        (0.6, -90, 8),  # right quadrant, far: 1+2*3+1
    ],
)
def test_ball_bin(gap, angle_deg, expected):
    d = CFG.robot_radius + CFG.ball_radius + gap
    a = angle_deg * DEG
    p = Poses((0.0, 0.0, 0.0), (-1.0, -0.8, 0.0), (1.0, 0.8, 0.0), (d * math.cos(a), d * math.sin(a)))
    assert observation_from_poses(p, CFG)[0][0] == expected


@pytest.mark.spec("SOC-10")
def test_destination_and_mate_distance_edges():
    # ball at (0.2, 0); mate on the ray from the ball at angle 4.9° / 5.1° / 100°
    def dest(angle_deg, heading=0.0):
        a = angle_deg * DEG
        p = Poses((0.0, 0.0, heading), (0.2 + math.cos(a), math.sin(a), 0.0), (-1.0, 0.8, 0.0), (0.2, 0.0))
        return observation_from_poses(p, CFG)[0][3]

    assert [dest(4.9), dest(-4.9), dest(5.1), dest(-5.1), dest(89), dest(-89), dest(100), dest(-170)] == [
        0,
        0,
        1,
        2,
        1,
        2,
        3,
        3,
    ]
    # mates exactly 0.40 m apart count as close (the short-pass threshold), 0.41 m not
    near = Poses((0.0, 0.0, 0.0), (0.40, 0.0, 0.0), (-1.0, 0.8, 0.0), (0.0, -0.5))
    far = near._replace(learner_1=(0.41, 0.0, 0.0))
    assert observation_from_poses(near, CFG)[0][2] == 0
    assert observation_from_poses(far, CFG)[0][2] == 1


@pytest.mark.spec("SOC-10")
def test_flat_encoding():
    assert [flatten(t) for t in [(1, 0, 0, 0, 0), (0, 1, 0, 0, 0), (0, 0, 1, 0, 0), (0, 0, 0, 1, 0)]] == [
        1000,
        100,
        20,
        5,
    ]
    assert flatten((8, 9, 4, 3, 4)) == 8999
    assert all(flatten(unflatten(i)) == i for i in range(0, 9000, 7))
    for bad in [(9, 0, 0, 0, 0), (0, 0, 0, 0), (0, 0, 0, 0, -1), (0.0, 0, 0, 0, 0)]:
        with pytest.raises(ObservationError, match="SOC-10"):
            flatten(bad)
    for bad in [9000, -1, 1.0, True]:
        with pytest.raises(ObservationError, match="SOC-10"):
            unflatten(bad)


@pytest.mark.spec("SOC-11")
@pytest.mark.parametrize(
    "poses",
    [
        None,
        ((0, 0, 0), (1, 0, 0), (0, 1, 0)),
        ((0, 0), (1, 0, 0), (0, 1, 0), (0.5, 0.5)),
        ((0, 0, 0), (1, 0, 0), (0, 1, 0), (0.5, math.nan)),
        ((0, 0, 0), (1, 0, 0), (0, 1, 0), ("a", 0)),
    ],
)
def test_malformed_poses(poses):
    with pytest.raises(ObservationError, match="SOC-11"):
        observation_from_poses(poses, CFG)


@pytest.mark.spec("SOC-11", "SOC-15")
def test_env_observation_is_the_function_of_its_poses():
    env = parallel_env(decision_period=20)
    obs, infos = env.reset(seed=3)
    for k in range(150):
        tup0, tup1 = observation_from_poses(env.poses(), env.config)
        assert infos["learner_0"]["observation_tuple"] == tup0 and obs["learner_0"] == flatten(tup0)
        assert infos["learner_1"]["observation_tuple"] == tup1 and obs["learner_1"] == flatten(tup1)
        if not env.agents:
            break
        obs, _, _, _, infos = env.step({"learner_0": k % 7, "learner_1": (3 * k) % 7})
