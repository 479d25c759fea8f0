"""The rendered camera view: resolution, colours, markers, seeded noise (VIS-1, VIS-2)."""

import math

import numpy as np
import pytest

from xol.errors import ConfigError
from xol.sim.soccer import SoccerConfig
from xol.sim.vision import RENDER_COLOURS, Camera, CameraConfig, camera_config, classify
from xol.sim.vision.camera import NOISE_LEVELS


@pytest.mark.spec("VIS-1")
def test_default_resolution_and_scale(camera, start):
    frame = camera.render(start)
    assert frame.shape == (480, 640, 3) and frame.dtype == np.uint8
    # 3.1 m x 2.1 m with walls, one scale: the width fills the image
    assert camera.scale == pytest.approx(640 / 3.1)


@pytest.mark.spec("VIS-1")
@pytest.mark.parametrize("size", [(320, 240), (1280, 720), (100, 300)])
def test_resolution_is_configurable(config, start, size):
    cam = Camera(config, CameraConfig(width=size[0], height=size[1]))
    assert cam.render(start).shape == (size[1], size[0], 3)


@pytest.mark.spec("VIS-1")
def test_noiseless_frame_has_exactly_the_render_colours(camera, scene):
    frame = camera.render(scene)
    colours = {tuple(c) for c in np.unique(frame.reshape(-1, 3), axis=0)}
    assert colours == set(RENDER_COLOURS.values()) | {(40, 40, 40)}


@pytest.mark.spec("VIS-1")
def test_what_is_drawn_where(camera, config, scene):
    frame = camera.render(scene)
    classes = classify(frame)
    from xol.sim.vision import CLASS_ID

    def at(x, y):
        u, v = camera.to_image(x, y)
        return classes[int(v), int(u)]

    assert at(0.0, -0.9) == CLASS_ID["field"]
    assert at(0.0, config.field_width / 2 + 0.025) == CLASS_ID["wall"]
    assert at(*scene.ball) == CLASS_ID["ball"]
    x, y, theta = scene.learner_1
    r = config.robot_radius
    assert (
        at(x + 0.85 * r * math.cos(theta + math.pi / 2), y + 0.85 * r * math.sin(theta + math.pi / 2))
        == CLASS_ID["robot"]
    )
    (cx, cy), (ox, oy) = camera.marker_centres(scene.learner_1)
    assert at(cx, cy) == CLASS_ID["yellow"] and at(ox, oy) == CLASS_ID["cyan"]
    (cx, cy), (ox, oy) = camera.marker_centres(scene.opponent)
    assert at(cx, cy) == CLASS_ID["blue"] and at(ox, oy) == CLASS_ID["light_green"]


@pytest.mark.spec("VIS-2")
def test_noise_comes_from_the_generator(config, scene):
    cam = Camera(config, camera_config("high"))
    a = cam.render(scene, np.random.default_rng(5))
    b = cam.render(scene, np.random.default_rng(5))
    c = cam.render(scene, np.random.default_rng(6))
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    clean = cam.clean_frame(scene).astype(float)
    noise = a.astype(float) - clean
    assert 1.0 < noise.std() < 30.0


@pytest.mark.spec("VIS-2")
def test_pixel_noise_has_the_configured_spread(config, scene):
    cam = Camera(config, CameraConfig(pixel_noise=5.0))
    frame = cam.render(scene, np.random.default_rng(0)).astype(float)
    field = frame[200:280, 100:200] - np.array(RENDER_COLOURS["field"])
    assert field.mean() == pytest.approx(0.0, abs=0.2)
    assert field.std() == pytest.approx(5.0, rel=0.05)


@pytest.mark.spec("VIS-2")
def test_lighting_changes_brightness_only_within_its_bound(config, scene):
    cam = Camera(config, CameraConfig(lighting=0.1))
    for seed in range(5):
        frame = cam.render(scene, np.random.default_rng(seed)).astype(float)
        clean = cam.clean_frame(scene).astype(float)
        bright = clean > 50
        ratio = frame[bright] / clean[bright]
        assert ratio.max() <= 1.1 * (1 + 0.1 * math.sqrt(2)) + 0.01
        assert ratio.min() >= 0.9 * (1 - 0.1 * math.sqrt(2)) - 0.01


@pytest.mark.spec("VIS-2")
def test_a_noisy_camera_needs_a_generator(config, scene):
    with pytest.raises(ConfigError, match="VIS-2"):
        Camera(config, camera_config("low")).render(scene)


@pytest.mark.spec("VIS-1", "VIS-2")
@pytest.mark.parametrize(
    "kwargs, clause",
    [
        ({"width": 0}, "VIS-1"),
        ({"height": 480.0}, "VIS-1"),
        ({"width": True}, "VIS-1"),
        ({"pixel_noise": -1.0}, "VIS-2"),
        ({"lighting": 0.7}, "VIS-2"),
        ({"pixel_noise": math.nan}, "VIS-2"),
        ({"marker_radius": 0.5}, "VIS-1"),
        ({"marker_offset": 0.9}, "VIS-1"),
    ],
)
def test_bad_camera_config(kwargs, clause):
    with pytest.raises(ConfigError) as info:
        CameraConfig(**kwargs)
    assert info.value.clause == clause


@pytest.mark.spec("VIS-1", "VIS-2")
def test_noise_levels_by_name():
    assert camera_config("none") == CameraConfig()
    assert (camera_config("low").pixel_noise, camera_config("low").lighting) == NOISE_LEVELS["low"]
    assert camera_config("high", width=320).width == 320
    with pytest.raises(ConfigError, match="VIS-2"):
        camera_config("loud")
    with pytest.raises(ConfigError, match="VIS-1"):
        camera_config("low", colour="red")


@pytest.mark.spec("VIS-1")
def test_field_to_image_round_trip(camera):
    u, v = camera.to_image(0.3, 0.2)
    assert v < camera.cv and u > camera.cu  # y up in the field is up (smaller v) in the image
    assert camera.to_field(u, v) == pytest.approx((0.3, 0.2))
    assert SoccerConfig().field_length * camera.scale < 640
