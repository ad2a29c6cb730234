"""Image intake: format by content, limits before decoding, normalisation to 8-bit RGB; fuzzed."""

from __future__ import annotations

import io
import struct
import time
import zlib

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

from services.edge_capture.intake import (
    IntakeError,
    Limits,
    decode_image,
    encode_jpeg,
    from_array_bgr,
    header_size,
    sniff_format,
    to_rgb8,
)
from tests.edge_capture.conftest import encode, scene_image

LIMITS = Limits(max_bytes=2_000_000, max_pixels=4_000_000, min_side=16, max_side=640)


def png_claiming(width: int, height: int) -> bytes:
    """A valid-looking PNG whose header claims width×height, with one tiny IDAT: a decompression bomb."""

    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\0" * 64)) + chunk(b"IEND", b"")


def test_format_is_decided_by_content_not_name() -> None:
    assert sniff_format(encode(scene_image(), "PNG")) == "png"
    assert sniff_format(encode(scene_image(), "JPEG")) == "jpeg"
    assert sniff_format(b"GIF89a....") is None
    frame = decode_image(encode(scene_image(), "PNG"), LIMITS)
    assert frame.source_format == "png" and frame.image.mode == "RGB"


@pytest.mark.parametrize(
    ("data", "status", "words"),
    [
        (b"", 400, "empty"),
        (b"this is plain text, not a picture\n" * 4, 415, "not a JPEG or PNG"),
        (b"GIF89a" + b"\0" * 100, 415, "not a JPEG or PNG"),
        (encode(scene_image())[:300], 400, "truncated"),
        (encode(scene_image())[: len(encode(scene_image())) * 2 // 3], 400, "truncated"),
        (encode(scene_image(1, 1)), 400, "at least 16"),
        (png_claiming(30000, 30000), 413, "30000×30000"),
        (b"\xff\xd8\xff" + b"\0" * 50, 400, "corrupt"),
    ],
    ids=["empty", "text", "gif", "truncated-header", "truncated-scan", "1x1", "bomb", "garbage-after-magic"],
)
def test_bad_images_get_a_status_and_a_sentence(data: bytes, status: int, words: str) -> None:
    with pytest.raises(IntakeError) as info:
        decode_image(data, LIMITS)
    assert info.value.status == status
    assert words in info.value.message
    assert info.value.field == "image"


def test_bomb_is_refused_from_the_header_without_decoding() -> None:
    started = time.perf_counter()
    with pytest.raises(IntakeError) as info:
        decode_image(png_claiming(30000, 30000), Limits(max_pixels=40_000_000))
    assert info.value.status == 413 and "SAYSO_MAX_IMAGE_PIXELS" in info.value.message
    assert time.perf_counter() - started < 0.5  # 900 M pixels were never allocated


def jpeg_claiming(width: int, height: int) -> bytes:
    """A JPEG whose start-of-frame claims width×height; the rest is a normal small JPEG's."""
    data = bytearray(encode(scene_image(32, 32)))
    sof = next(i for i in range(2, len(data) - 1) if data[i] == 0xFF and data[i + 1] in (0xC0, 0xC2))
    data[sof + 5 : sof + 9] = struct.pack(">HH", height, width)
    return bytes(data)


def test_header_size_is_read_without_decoding() -> None:
    assert header_size(png_claiming(30000, 20000), "png") == (30000, 20000)
    assert header_size(jpeg_claiming(30000, 20000), "jpeg") == (30000, 20000)
    assert header_size(encode(scene_image(50, 40)), "jpeg") == (50, 40)


def test_jpeg_bomb_is_413() -> None:
    with pytest.raises(IntakeError) as info:
        decode_image(jpeg_claiming(30000, 30000), LIMITS)
    assert info.value.status == 413


def test_byte_limit_is_413() -> None:
    data = encode(scene_image(400, 300), "PNG")
    with pytest.raises(IntakeError) as info:
        decode_image(data, Limits(max_bytes=len(data) - 1))
    assert info.value.status == 413 and str(len(data)) in info.value.message


def test_cmyk_jpeg_becomes_rgb() -> None:
    frame = decode_image(encode(scene_image(mode="CMYK"), "JPEG"), LIMITS)
    assert frame.image.mode == "RGB" and frame.size == (320, 240)


def test_16_bit_png_is_scaled_not_clipped() -> None:
    grey = np.full((32, 48), 32768, dtype=np.uint16)
    grey[:, :8] = 65535
    frame = decode_image(encode(Image.fromarray(grey), "PNG"), LIMITS)
    arr = np.asarray(frame.image)
    assert frame.image.mode == "RGB"
    assert arr[0, 0].tolist() == [255, 255, 255]
    assert 126 <= int(arr[0, 20, 0]) <= 129  # half scale stays mid-grey, not clipped to white


def test_alpha_png_is_composited_on_white() -> None:
    rgba = np.zeros((32, 32, 4), dtype=np.uint8)
    rgba[..., 0] = 200  # red, fully transparent in the left half, opaque on the right
    rgba[:, 16:, 3] = 255
    frame = decode_image(encode(Image.fromarray(rgba, "RGBA"), "PNG"), LIMITS)
    arr = np.asarray(frame.image)
    assert arr[5, 2].tolist() == [255, 255, 255]
    assert arr[5, 30].tolist() == [200, 0, 0]


def test_palette_with_transparency_and_grey_modes() -> None:
    for mode in ("P", "L", "LA", "1", "I"):
        img = scene_image().convert(mode)
        out = to_rgb8(img)
        assert out.mode == "RGB" and out.size == img.size


def test_exif_orientation_is_applied() -> None:
    img = scene_image(64, 32)
    exif = Image.Exif()
    exif[0x0112] = 6  # rotate 90° clockwise to view
    frame = decode_image(encode(img, "JPEG", exif=exif.tobytes()), LIMITS)
    assert frame.size == (32, 64)
    assert frame.original_size == (32, 64)


def test_no_metadata_of_the_upload_reaches_the_observation_jpeg() -> None:
    """A client's JPEG comment, EXIF or ICC profile (a GPS note, a camera serial) must not travel on in
    the observation's JPEG: Pillow copies a decoded JPEG's comment unless told not to."""
    exif = Image.Exif()
    exif[0x8298] = "Copyright owner serial 1234"
    upload = encode(scene_image(64, 48), "JPEG", comment=b"GPS 51.50,-0.12", exif=exif.tobytes(),
                    icc_profile=b"\0" * 128)
    out = encode_jpeg(decode_image(upload, LIMITS).image)
    reread = Image.open(io.BytesIO(out))
    assert b"GPS" not in out and b"serial" not in out
    assert not {"comment", "exif", "icc_profile"} & set(reread.info)


def test_large_frames_are_scaled_to_max_side() -> None:
    frame = decode_image(encode(scene_image(1600, 1200), "JPEG"), LIMITS)
    assert frame.size == (640, 480) and frame.original_size == (1600, 1200)


def test_big_rotated_jpeg_is_drafted_scaled_and_turned() -> None:
    exif = Image.Exif()
    exif[0x0112] = 8  # rotate 90° counter-clockwise to view
    frame = decode_image(encode(scene_image(2400, 1600), "JPEG", exif=exif.tobytes()), LIMITS)
    assert frame.original_size == (1600, 2400)
    assert frame.size == (427, 640) and frame.image.mode == "RGB"


def test_camera_frames_are_bgr_to_rgb() -> None:
    bgr = np.zeros((40, 60, 3), dtype=np.uint8)
    bgr[..., 0] = 255  # blue in OpenCV order
    frame = from_array_bgr(bgr, LIMITS)
    assert np.asarray(frame.image)[0, 0].tolist() == [0, 0, 255]


_VALID = [encode(scene_image(48, 40, seed=1), "JPEG"), encode(scene_image(40, 48, seed=2), "PNG")]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    base=st.sampled_from(_VALID),
    cut=st.integers(min_value=0, max_value=4000),
    flips=st.lists(st.tuples(st.integers(0, 4000), st.integers(0, 255)), max_size=8),
)
def test_fuzz_mutated_images_never_escape_as_other_errors(
    base: bytes, cut: int, flips: list[tuple[int, int]]
) -> None:
    data = bytearray(base[: max(1, len(base) - cut)])
    for pos, value in flips:
        if data:
            data[pos % len(data)] = value
    try:
        frame = decode_image(bytes(data), LIMITS)
    except IntakeError as exc:
        assert exc.status in (400, 413, 415) and exc.message
    else:
        assert frame.image.mode == "RGB" and min(frame.size) >= 16


@settings(max_examples=100, deadline=None)
@given(st.binary(max_size=2048))
def test_fuzz_random_bytes(data: bytes) -> None:
    for prefix in (b"", b"\xff\xd8\xff", b"\x89PNG\r\n\x1a\n"):
        try:
            decode_image(prefix + data, LIMITS)
        except IntakeError as exc:
            assert exc.status in (400, 413, 415)


def test_16bit_rgb_png_from_opencv() -> None:
    import cv2

    arr = (np.random.default_rng(0).random((24, 30, 3)) * 65535).astype(np.uint16)
    ok, enc = cv2.imencode(".png", arr)
    assert ok
    frame = decode_image(enc.tobytes(), LIMITS)
    assert frame.image.mode == "RGB" and frame.size == (30, 24)
    assert np.asarray(frame.image).std() > 10  # real content, not a clipped blank
