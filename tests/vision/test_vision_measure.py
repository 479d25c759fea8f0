"""Frames to poses: blobs, identity by colour pair, Eq. 2, missing bodies, accuracy (VIS-5..VIS-10, VIS-13)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from xol.errors import ObservationError
from xol.sim.soccer import Poses
from xol.sim.soccer.geometry import wrap_angle
from xol.sim.vision import RENDER_COLOURS, check_frame, find_blobs, marker_pairs, robot_pose
from xol.sim.vision.accuracy import errors, random_poses, summary


def angle_error_deg(a, b):
    return math.degrees(abs(wrap_angle(a - b)))


def paint(frame, camera, point, radius_m, colour):
    """Overwrite a disc of ``frame`` (a test's way of hiding a marker)."""
    u, v = camera.to_image(*point)
    rp = radius_m * camera.scale
    jj, ii = np.meshgrid(np.arange(frame.shape[1]) + 0.5, np.arange(frame.shape[0]) + 0.5)
    frame[(jj - u) ** 2 + (ii - v) ** 2 <= rp * rp] = colour


@pytest.mark.spec("VIS-8", "VIS-13")
def test_start_poses_are_measured(camera, vision, start):
    seen = vision.measure(camera.render(start))
    assert seen.missing == ()
    px = 1 / camera.scale
    for true, got in zip(start[:3], seen[:3]):
        assert math.dist(true[:2], got[:2]) <= px
        assert angle_error_deg(true[2], got[2]) <= 2.0
    assert math.dist(start.ball, seen.ball) <= px


@pytest.mark.spec("VIS-8")
def test_orientation_sign(camera, vision, config):
    """A robot facing +y (up in the field) has its outside marker up in the image (smaller v); θ is +90°."""
    poses = Poses((0.0, 0.0, math.pi / 2), (0.8, 0.5, 0.0), (-0.8, -0.5, math.pi), (0.5, -0.7))
    frame = camera.render(poses)
    near = [b for b in find_blobs(frame, 10) if math.dist(camera.to_field(b.u, b.v), (0.0, 0.0)) < config.robot_radius]
    centre = next(b for b in near if b.colour == "yellow")
    outside = next(b for b in near if b.colour == "light_green")
    assert outside.v < centre.v and outside.u == pytest.approx(centre.u, abs=0.2)
    # Eq. 2 on image points would give -90 degrees; on field points +90
    assert math.degrees(math.atan2(outside.v - centre.v, outside.u - centre.u)) == pytest.approx(-90, abs=2)
    seen = vision.measure(frame)
    assert math.degrees(seen.learner_0[2]) == pytest.approx(90, abs=2)
    assert math.degrees(seen.learner_1[2]) == pytest.approx(0, abs=2)
    assert angle_error_deg(seen.opponent[2], math.pi) < 2


@pytest.mark.spec("VIS-8")
def test_robot_pose_is_eq_2():
    assert robot_pose((0.0, 0.0), (0.1, 0.0)) == (0.05, 0.0, 0.0)
    assert robot_pose((1.0, 1.0), (0.9, 0.9))[2] == pytest.approx(-3 * math.pi / 4)
    assert robot_pose((0.0, 0.0), (-0.1, 0.0))[2] == pytest.approx(math.pi)  # (-π, π]


@pytest.mark.spec("VIS-13")
def test_zero_noise_error_is_within_one_pixel_and_two_degrees():
    result = errors("none", frames=150, seed=11)
    px = result["mm_per_pixel"]
    assert result["missing"] == 0
    assert result["position_mm"].max() <= px and result["ball_mm"].max() <= px
    assert result["orientation_deg"].max() <= 2.0


@pytest.mark.spec("VIS-13")
@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_zero_noise_error_bound_on_any_scene(camera, vision, config, seed):
    true = random_poses(config, np.random.default_rng(seed))
    seen = vision.measure(camera.render(true))
    px = 1 / camera.scale
    assert seen.missing == ()
    for t, s in zip(true[:3], seen[:3]):
        assert math.dist(t[:2], s[:2]) <= px and angle_error_deg(t[2], s[2]) <= 2.0
    assert math.dist(true.ball, seen.ball) <= px


@pytest.mark.spec("VIS-13")
def test_errors_grow_with_noise_but_stay_small_at_low():
    low = summary(errors("low", frames=60, seed=2))
    assert low["missing_pct"] < 1.0
    assert low["position_mm"][1] < 5.0 and low["orientation_deg"][1] < 3.0


@pytest.mark.spec("VIS-13")
def test_the_committed_table_is_there():
    from xol.sim.vision.accuracy import TABLE_PATH

    text = TABLE_PATH.read_text(encoding="utf-8")
    assert "| none |" in text and "| low |" in text and "| high |" in text


@pytest.mark.spec("VIS-7")
def test_identity_needs_both_markers(camera, vision, scene, config):
    """Robots 1 and 2 share yellow, robots 1 and 3 light green: each is found by its pair alone."""
    seen = vision.measure(camera.render(scene))
    for name in ("learner_0", "learner_1", "opponent"):
        assert math.dist(getattr(seen, name)[:2], getattr(scene, name)[:2]) < 0.005


@pytest.mark.spec("VIS-7")
def test_touching_robots_are_not_confused(camera, vision, config):
    """Two robots in contact, headings chosen so that cross-robot marker pairs are as close as they get."""
    r = config.robot_radius
    poses = Poses((0.0, 0.0, 0.0), (0.8, 0.6, 1.0), (2 * r, 0.0, math.pi), (-0.9, -0.8))
    seen = vision.measure(camera.render(poses))
    assert seen.missing == ()
    assert angle_error_deg(seen.learner_0[2], 0.0) < 2 and angle_error_deg(seen.opponent[2], math.pi) < 2


@pytest.mark.spec("VIS-7")
def test_marker_pairs_by_spacing():
    blobs = {
        "yellow": [(0.0, 0.0), (1.0, 0.0)],
        "light_green": [(0.07, 0.0)],
        "cyan": [(1.0, 0.072)],
        "blue": [(3.0, 3.0)],
    }
    pairs = marker_pairs(blobs, spacing=0.072, tolerance=0.0135)
    assert pairs == {"learner_0": ((0.0, 0.0), (0.07, 0.0)), "learner_1": ((1.0, 0.0), (1.0, 0.072))}


@pytest.mark.spec("VIS-9")
@pytest.mark.parametrize(
    "body, which", [("learner_0", 0), ("learner_0", 1), ("learner_1", 1), ("opponent", 0), ("opponent", 1)]
)
def test_a_hidden_marker_makes_its_robot_missing(camera, vision, scene, config, body, which):
    frame = camera.render(scene)
    marker = camera.marker_centres(getattr(scene, body))[which]
    paint(frame, camera, marker, 0.3 * config.robot_radius, RENDER_COLOURS["robot"])
    seen = vision.measure(frame)
    assert seen.missing == (body,)
    assert getattr(seen, body) is None


@pytest.mark.spec("VIS-9", "VIS-10")
def test_a_hidden_ball_is_missing(camera, vision, scene, config):
    frame = camera.render(scene)
    paint(frame, camera, scene.ball, 1.2 * config.ball_radius, RENDER_COLOURS["field"])
    seen = vision.measure(frame)
    assert seen.missing == ("ball",) and seen.ball is None


@pytest.mark.spec("VIS-9")
def test_an_empty_field_has_everything_missing(camera, vision, scene):
    frame = camera.render(scene)
    frame[:] = RENDER_COLOURS["field"]
    assert vision.measure(frame).missing == ("learner_0", "learner_1", "opponent", "ball")


@pytest.mark.spec("VIS-10")
def test_the_largest_orange_blob_is_the_ball(camera, vision, scene, config):
    frame = camera.render(scene)
    paint(frame, camera, (-1.2, -0.8), 0.5 * config.ball_radius, RENDER_COLOURS["ball"])  # a smaller orange blob
    seen = vision.measure(frame)
    assert math.dist(seen.ball, scene.ball) < 0.005


@pytest.mark.spec("VIS-5")
def test_blobs_are_components_with_centroids(camera, scene):
    frame = camera.render(scene)
    blobs = find_blobs(frame, 10)
    assert sorted(b.colour for b in blobs) == sorted(
        ["ball", "yellow", "light_green", "yellow", "cyan", "blue", "light_green"]
    )
    ball = next(b for b in blobs if b.colour == "ball")
    assert math.dist(camera.to_field(ball.u, ball.v), scene.ball) < 1 / camera.scale


@pytest.mark.spec("VIS-5")
def test_specks_are_ignored_and_diagonal_pixels_connect(vision):
    frame = np.zeros((480, 640, 3), dtype=np.uint8)
    frame[100, 100] = RENDER_COLOURS["yellow"]  # a speck
    for k in range(30):  # a diagonal line: one 8-connected blob
        frame[200 + k, 300 + k] = RENDER_COLOURS["cyan"]
    blobs = find_blobs(frame, vision.min_area)
    assert [(b.colour, b.area) for b in blobs] == [("cyan", 30)]
    assert (blobs[0].u, blobs[0].v) == pytest.approx((300 + 14.5 + 0.5, 200 + 14.5 + 0.5))


@pytest.mark.spec("VIS-6")
@pytest.mark.parametrize(
    "frame, what",
    [
        (np.zeros((480, 640, 3), dtype=np.float64), "dtype"),
        (np.zeros((480, 640), dtype=np.uint8), "shape"),
        (np.zeros((480, 640, 4), dtype=np.uint8), "shape"),
        (np.zeros((240, 320, 3), dtype=np.uint8), "shape"),
        ([[[0, 0, 0]]], "numpy array"),
        (None, "numpy array"),
    ],
)
def test_a_bad_frame_is_rejected(vision, frame, what):
    with pytest.raises(ObservationError) as info:
        vision.measure(frame)
    assert info.value.clause == "VIS-6" and what in str(info.value)


@pytest.mark.spec("VIS-6")
def test_check_frame_without_a_shape():
    frame = np.zeros((5, 7, 3), dtype=np.uint8)
    assert check_frame(frame) is frame
    with pytest.raises(ObservationError, match="VIS-6"):
        check_frame(np.zeros((0, 7, 3), dtype=np.uint8))
