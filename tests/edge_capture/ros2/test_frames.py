"""Camera samples → frames through the edge's intake limits; bad ones refused with the REST intake's
statuses; the CDR decoder fuzzed with truncated, oversized and mutated samples."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from services.edge_capture.intake import Frame, IntakeError, Limits
from services.edge_capture.ros2.frames import frame_from_sample, max_sample_bytes
from services.edge_capture.ros2.messages import COMPRESSED_IMAGE, IMAGE, Codec
from tests.edge_capture.conftest import encode, scene_image
from tests.edge_capture.ros2.conftest import compressed_sample, raw_sample

LIMITS = Limits(max_bytes=200_000, max_pixels=400_000, min_side=16, max_side=320)
CODEC = Codec("humble")


def red(width: int = 40, height: int = 30) -> np.ndarray:
    pixels = np.zeros((height, width, 3), np.uint8)
    pixels[..., 0] = 255
    return pixels


def test_compressed_jpeg_and_png_become_frames(codec: Codec) -> None:
    for data in (encode(scene_image(320, 240)), encode(scene_image(64, 48), "PNG")):
        frame = frame_from_sample(codec, COMPRESSED_IMAGE, compressed_sample(codec, data), LIMITS)
        assert isinstance(frame, Frame) and frame.image.mode == "RGB"
    big = frame_from_sample(codec, COMPRESSED_IMAGE, compressed_sample(codec, encode(scene_image(640, 480))), LIMITS)
    assert big.size == (320, 240) and big.original_size == (640, 480)  # scaled like an upload


@pytest.mark.parametrize("encoding", ["rgb8", "bgr8", "mono8"])
def test_raw_images_keep_their_colours(codec: Codec, encoding: str) -> None:
    rgb = red()
    pixels = {"rgb8": rgb, "bgr8": rgb[..., ::-1], "mono8": np.full((30, 40, 1), 77, np.uint8)}[encoding]
    frame = frame_from_sample(codec, IMAGE, raw_sample(codec, np.ascontiguousarray(pixels), encoding), LIMITS)
    assert frame.size == (40, 30)
    expected = (77, 77, 77) if encoding == "mono8" else (255, 0, 0)
    assert frame.image.getpixel((5, 5)) == expected


def test_row_padding_in_step_is_skipped(codec: Codec) -> None:
    pixels = red()
    pixels[:, -1] = (0, 0, 255)  # the last real column is blue; padding after it is zeros
    frame = frame_from_sample(codec, IMAGE, raw_sample(codec, pixels, "rgb8", step=40 * 3 + 8), LIMITS)
    assert frame.image.getpixel((39, 3)) == (0, 0, 255) and frame.image.getpixel((0, 3)) == (255, 0, 0)


def refused(codec: Codec, typename: str, payload: bytes) -> IntakeError:
    with pytest.raises(IntakeError) as info:
        frame_from_sample(codec, typename, payload, LIMITS)
    return info.value


def test_bad_frames_get_the_intake_statuses_and_a_sentence(codec: Codec) -> None:
    assert refused(codec, IMAGE, raw_sample(codec, np.zeros((30, 40, 3), np.uint16).astype(np.uint8),
                                            "rgb16")).status == 415
    wrong = refused(codec, IMAGE, raw_sample(codec, red(), "yuv422"))
    assert wrong.status == 415 and "rgb8, bgr8 or mono8" in wrong.message
    assert refused(codec, COMPRESSED_IMAGE, compressed_sample(codec, b"GIF89a....")).status == 415
    tiny = refused(codec, IMAGE, raw_sample(codec, red(8, 8), "rgb8"))
    assert tiny.status == 400 and "at least 16" in tiny.message
    assert refused(codec, "std_msgs/msg/String", b"\x00\x01\x00\x00").status == 415


def test_truncated_samples_are_400(codec: Codec) -> None:
    raw = raw_sample(codec, red(), "rgb8")
    for cut in (3, 20, len(raw) // 2, len(raw) - 1):
        err = refused(codec, IMAGE, raw[:cut])
        assert err.status == 400 and "truncated" in err.message
    jpeg = encode(scene_image())
    err = refused(codec, COMPRESSED_IMAGE, compressed_sample(codec, jpeg[: len(jpeg) // 2]))
    assert err.status == 400


def test_data_that_does_not_match_step_times_height_is_400(codec: Codec) -> None:
    msg = codec.new("sensor_msgs/msg/Image", header=codec.header(), height=30, width=40, encoding="rgb8",
                    is_bigendian=0, step=120, data=np.zeros(120 * 29, np.uint8))
    err = refused(codec, IMAGE, codec.encode(msg))
    assert err.status == 400 and "step × height" in err.message
    short_step = codec.new("sensor_msgs/msg/Image", header=codec.header(), height=30, width=40, encoding="rgb8",
                           is_bigendian=0, step=100, data=np.zeros(3000, np.uint8))
    assert "shorter than" in refused(codec, IMAGE, codec.encode(short_step)).message


def test_huge_frames_are_413_before_anything_is_decoded(codec: Codec) -> None:
    # A raw image that claims 30000×30000 with a few bytes of data: refused on the claim.
    bomb = codec.new("sensor_msgs/msg/Image", header=codec.header(), height=30000, width=30000, encoding="rgb8",
                     is_bigendian=0, step=90000, data=np.zeros(16, np.uint8))
    err = refused(codec, IMAGE, codec.encode(bomb))
    assert err.status == 413 and "SAYSO_MAX_IMAGE_PIXELS" in err.message
    oversized = b"\x00\x01\x00\x00" + bytes(max_sample_bytes(COMPRESSED_IMAGE, LIMITS))
    assert refused(codec, COMPRESSED_IMAGE, oversized).status == 413
    jpeg_bomb = encode(scene_image(800, 600))  # 480 000 pixels > 400 000
    assert refused(codec, COMPRESSED_IMAGE, compressed_sample(codec, jpeg_bomb)).status == 413


SEEDS = [compressed_sample(CODEC, encode(scene_image(64, 48))), raw_sample(CODEC, red(), "rgb8"),
         raw_sample(CODEC, red()[..., :1].copy(), "mono8")]


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.sampled_from(range(len(SEEDS))), typename=st.sampled_from([COMPRESSED_IMAGE, IMAGE]),
       cut=st.integers(min_value=0, max_value=5000), flips=st.lists(st.tuples(st.integers(0, 5000),
                                                                              st.integers(0, 255)), max_size=8),
       tail=st.binary(max_size=64))
def test_fuzzed_samples_give_a_frame_or_an_intake_error(seed: int, typename: str, cut: int,
                                                        flips: list[tuple[int, int]], tail: bytes) -> None:
    data = bytearray(SEEDS[seed][: max(0, len(SEEDS[seed]) - cut)] if cut % 2 else SEEDS[seed])
    for where, value in flips:
        if data:
            data[where % len(data)] = value
    data += tail
    try:
        frame = frame_from_sample(CODEC, typename, bytes(data), LIMITS)
    except IntakeError as exc:
        assert exc.status in (400, 413, 415) and exc.message
    else:
        assert frame.image.mode == "RGB" and min(frame.size) >= 1


@settings(max_examples=200, deadline=None)
@given(length=st.integers(min_value=0, max_value=2**32 - 1), typename=st.sampled_from([COMPRESSED_IMAGE, IMAGE]))
def test_sequence_lengths_far_beyond_the_sample_are_refused(length: int, typename: str) -> None:
    # A real sample whose `data` length field (the last uint32 before the bytes) is rewritten to claim up
    # to 4 GiB: no allocation, no crash, an IntakeError (or a frame when the claim happens to be true).
    data = np.full(1200, 0xAB, np.uint8)
    if typename == COMPRESSED_IMAGE:
        sample = CODEC.encode(CODEC.new(COMPRESSED_IMAGE, header=CODEC.header(), format="jpeg", data=data))
    else:
        sample = CODEC.encode(CODEC.new(IMAGE, header=CODEC.header(), height=20, width=20, encoding="rgb8",
                                        is_bigendian=0, step=60, data=data))
    at = len(sample) - len(data) - 4
    assert int.from_bytes(sample[at:at + 4], "little") == len(data)  # it is the length field
    patched = sample[:at] + length.to_bytes(4, "little") + sample[at + 4:]
    try:
        frame_from_sample(CODEC, typename, patched, LIMITS)
    except IntakeError as exc:
        assert exc.status in (400, 413, 415)
    else:
        assert length == len(data) and typename == IMAGE
