"""Table 2 as data, the classifier it defines, and the render colours (VIS-1, VIS-3, VIS-4)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from xol.errors import ConfigError
from xol.sim.vision import CLASS_ID, PRIORITY, RENDER_COLOURS, THRESHOLDS, check_colour, classify, classify_pixel
from xol.sim.vision.colours import channel_tables

#: Table 2 of the paper, typed in again from the text (Blue's G "40-30" read as 30-40, VI-1).
TABLE_2 = {
    "field": ((10, 40), (75, 100), (40, 65)),
    "robot": ((0, 20), (0, 55), (0, 220)),
    "wall": ((255, 255), (255, 255), (255, 255)),
    "ball": ((125, 200), (95, 125), (45, 85)),
    "yellow": ((170, 255), (180, 255), (110, 190)),
    "blue": ((30, 110), (30, 40), (80, 200)),
    "light_green": ((40, 130), (130, 230), (60, 180)),
    "cyan": ((100, 170), (140, 240), (140, 240)),
}


@pytest.mark.spec("VIS-3")
def test_thresholds_are_table_2():
    assert dict(THRESHOLDS) == TABLE_2
    assert set(PRIORITY) == set(THRESHOLDS)


@pytest.mark.spec("VIS-3")
@pytest.mark.parametrize("name", ["magenta", "Yellow", "", None, 3])
def test_unknown_colour_name(name):
    with pytest.raises(ConfigError) as info:
        check_colour(name)
    assert info.value.clause == "VIS-3" and info.value.value == name


@pytest.mark.spec("VIS-3")
def test_bad_threshold_tables_are_rejected():
    with pytest.raises(ConfigError, match="VIS-3"):
        channel_tables({"purple": ((0, 1), (0, 1), (0, 1))})
    with pytest.raises(ConfigError, match="VIS-3"):
        channel_tables({"blue": ((40, 30), (0, 1), (0, 1))})
    with pytest.raises(ConfigError, match="VIS-3"):
        channel_tables(THRESHOLDS, colours=("blue", "blue"))


@pytest.mark.spec("VIS-1", "VIS-4")
@pytest.mark.parametrize("name", list(RENDER_COLOURS))
def test_each_render_colour_lies_in_its_own_box_and_no_higher_priority_box(name):
    rgb = RENDER_COLOURS[name]
    for channel, (lo, hi) in zip(rgb, THRESHOLDS[name]):
        assert lo <= channel <= hi
    assert classify_pixel(rgb) == name
    frame = np.array([[rgb]], dtype=np.uint8)
    assert classify(frame)[0, 0] == CLASS_ID[name]


@pytest.mark.spec("VIS-4")
def test_overlap_is_resolved_by_priority():
    both = (120, 200, 160)  # inside light green's and cyan's boxes
    assert all(lo <= v <= hi for v, (lo, hi) in zip(both, THRESHOLDS["light_green"]))
    assert all(lo <= v <= hi for v, (lo, hi) in zip(both, THRESHOLDS["cyan"]))
    assert classify_pixel(both) == "cyan"
    assert classify_pixel((0, 255, 0)) is None


@pytest.mark.spec("VIS-4")
def test_classify_agrees_with_the_literal_rule_on_random_pixels():
    rng = np.random.default_rng(7)
    # half uniform, half near the render colours, so every class is hit
    centres = np.array(list(RENDER_COLOURS.values()), dtype=np.int16)
    near = centres[rng.integers(len(centres), size=3000)] + rng.integers(-40, 41, size=(3000, 3))
    pixels = np.concatenate([rng.integers(0, 256, size=(3000, 3)), near]).clip(0, 255).astype(np.uint8)
    got = classify(pixels.reshape(1, -1, 3))[0]
    want = [CLASS_ID[c] if (c := classify_pixel(p)) else 0 for p in pixels]
    assert got.tolist() == want
    assert set(want) == set(range(len(PRIORITY) + 1))


@pytest.mark.spec("VIS-4")
@given(st.tuples(*[st.integers(0, 255)] * 3))
def test_classify_agrees_with_the_literal_rule(rgb):
    got = classify(np.array([[rgb]], dtype=np.uint8))[0, 0]
    want = classify_pixel(rgb)
    assert got == (CLASS_ID[want] if want else 0)
