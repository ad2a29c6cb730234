"""ψ(H, X): the crop follows the heatmap's box, with context, clamped, never degenerate."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from PIL import Image

from services.perception.crop import MIN_CROP_SIDE_PX, crop_box_px, salient_crop
from shared.contracts import Box


def test_box_is_widened_by_the_margin() -> None:
    # 0.2 wide box, 15 % margin each side = 0.03 → x 0.37..0.63 of 200 px, y 0.37..0.63 of 100 px.
    assert crop_box_px(200, 100, Box(x0=0.4, y0=0.4, x1=0.6, y1=0.6)) == (74, 37, 126, 63)


def test_a_box_covering_the_frame_gives_no_second_caption() -> None:
    assert crop_box_px(640, 480, Box(x0=0, y0=0, x1=1, y1=1)) is None
    assert crop_box_px(640, 480, Box(x0=0.05, y0=0.05, x1=0.95, y1=0.95)) is None
    assert crop_box_px(640, 480, Box(x0=0, y0=0, x1=0.88, y1=0.88)) is not None  # 0.77 of the frame


def test_a_point_box_grows_to_the_minimum_side() -> None:
    left, top, right, bottom = crop_box_px(640, 480, Box(x0=0.5, y0=0.5, x1=0.5, y1=0.5)) or (0, 0, 0, 0)
    assert right - left == MIN_CROP_SIDE_PX and bottom - top == MIN_CROP_SIDE_PX
    assert left <= 320 <= right and top <= 240 <= bottom


def test_corner_boxes_are_clamped_inside_the_image() -> None:
    assert crop_box_px(100, 100, Box(x0=0.99, y0=0.99, x1=1, y1=1)) == (84, 84, 100, 100)
    assert crop_box_px(100, 100, Box(x0=0, y0=0, x1=0.01, y1=0.01)) == (0, 0, 16, 16)


def test_images_too_small_to_crop() -> None:
    assert crop_box_px(15, 200, Box(x0=0.2, y0=0.2, x1=0.4, y1=0.4)) is None


def test_crop_holds_the_pixels_of_the_region() -> None:
    xs = np.tile(np.arange(200, dtype=np.uint8), (100, 1))
    image = Image.fromarray(np.stack([xs, xs, xs], axis=-1))  # red = x coordinate
    crop = salient_crop(image, Box(x0=0.4, y0=0.4, x1=0.6, y1=0.6))
    assert crop is not None and crop.size == (52, 26)
    red = np.asarray(crop)[..., 0]
    assert red[0, 0] == 74 and red[0, -1] == 125


unit = st.floats(0, 1, allow_nan=False)


@given(a=unit, b=unit, c=unit, d=unit, w=st.integers(16, 2000), h=st.integers(16, 2000))
def test_crop_always_lies_inside_the_image_and_contains_the_box(
    a: float, b: float, c: float, d: float, w: int, h: int
) -> None:
    box = Box(x0=min(a, b), x1=max(a, b), y0=min(c, d), y1=max(c, d))
    px = crop_box_px(w, h, box)
    if (box.x1 - box.x0) * (box.y1 - box.y0) >= 0.8:
        assert px is None
        return
    assert px is not None
    left, top, right, bottom = px
    assert 0 <= left < right <= w and 0 <= top < bottom <= h
    assert right - left >= MIN_CROP_SIDE_PX and bottom - top >= MIN_CROP_SIDE_PX
    assert left <= math.floor(box.x0 * w) and math.ceil(box.x1 * w) <= right
    assert top <= math.floor(box.y0 * h) and math.ceil(box.y1 * h) <= bottom
