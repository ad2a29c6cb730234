"""Images for a multimodal model (shared/images.py): bounded JPEGs with no metadata, checked without
a decode when they already are one; and the scene's image blobs on the wire."""

from __future__ import annotations

import io
from datetime import UTC, datetime
from pathlib import Path

import pytest
from PIL import Image

from shared.codec import decode, encode
from shared.contracts import Context, Scene
from shared.images import ImageRefused, bounded, bounded_jpeg, within_bounds

DEMO = Path(__file__).resolve().parents[2] / "services" / "demo_data"
GPS_IFD = 0x8825


def photo(size: tuple[int, int] = (1600, 1200)) -> Image.Image:
    """A real drawing from the demo data, scaled up: JPEG-like content, not a flat test card."""
    with Image.open(DEMO / "s3_person_down.jpg") as im:
        return im.convert("RGB").resize(size, Image.Resampling.BICUBIC)


def with_metadata(image: Image.Image) -> bytes:
    """A JPEG as a phone writes it: EXIF with a camera and a GPS position, an ICC profile, a comment."""
    exif = Image.Exif()
    exif[0x010F] = "PhoneMaker"  # Make
    exif[0x0110] = "Model X"  # Model
    exif.get_ifd(GPS_IFD)[2] = (52.0, 31.0, 12.0)  # GPSLatitude
    buf = io.BytesIO()
    image.save(buf, "JPEG", quality=95, exif=exif.tobytes(), icc_profile=b"\x00" * 128, comment=b"serial 1234")
    return buf.getvalue()


def markers(data: bytes) -> set[str]:
    with Image.open(io.BytesIO(data)) as im:
        return {m for m, _ in im.applist} | ({"COM"} if "comment" in im.info else set())


def test_a_big_photo_is_scaled_to_the_side_and_fits_the_bytes() -> None:
    out = bounded_jpeg(photo((1600, 1200)), max_side=768, max_bytes=120_000)
    assert (out.width, out.height) == (768, 576) and len(out.data) <= 120_000
    with Image.open(io.BytesIO(out.data)) as im:
        assert im.format == "JPEG" and im.size == (768, 576) and im.mode == "RGB"


def test_a_tight_byte_bound_lowers_quality_then_the_side() -> None:
    roomy = bounded_jpeg(photo(), 768, 1_000_000)
    tight = bounded_jpeg(photo(), 768, 9_000)
    assert len(tight.data) <= 9_000 < len(roomy.data)
    assert max(tight.width, tight.height) <= 768
    with pytest.raises(ImageRefused, match="fits in 200 bytes"):
        bounded_jpeg(photo(), 768, 200)


def test_a_small_image_keeps_its_size() -> None:
    out = bounded_jpeg(photo((320, 240)), 768, 256_000)
    assert (out.width, out.height) == (320, 240)


def test_metadata_never_survives() -> None:
    raw = with_metadata(photo((800, 600)))
    assert {"APP1", "APP2", "COM"} <= markers(raw)  # the input really carries EXIF, ICC and a comment
    assert within_bounds(raw, 1024, 10_000_000) is None  # not sent as it is, although within the bounds
    out = bounded(raw, 1024, 10_000_000)
    assert markers(out.data) == {"APP0"}
    with Image.open(io.BytesIO(out.data)) as im:
        assert not im.getexif() and "icc_profile" not in im.info
    assert b"PhoneMaker" not in out.data and b"serial 1234" not in out.data


def test_a_jpeg_within_the_bounds_is_kept_byte_for_byte() -> None:
    first = bounded_jpeg(photo((640, 480)), 768, 256_000)
    kept = within_bounds(first.data, 768, 256_000)
    assert kept is not None and kept.data is first.data and (kept.width, kept.height) == (640, 480)
    assert bounded(first.data, 768, 256_000).data is first.data
    assert within_bounds(first.data, 600, 256_000) is None  # too wide for a smaller bound
    assert within_bounds(first.data, 768, len(first.data) - 1) is None


def test_other_formats_are_re_encoded_and_garbage_is_refused() -> None:
    buf = io.BytesIO()
    photo((300, 200)).save(buf, "PNG")
    assert within_bounds(buf.getvalue(), 768, 256_000) is None
    out = bounded(buf.getvalue(), 768, 256_000)
    with Image.open(io.BytesIO(out.data)) as im:
        assert im.format == "JPEG" and im.size == (300, 200)
    with pytest.raises(ImageRefused, match="not an image"):
        bounded(b"\xff\xd8 not really a jpeg", 768, 256_000)


def test_scene_images_travel_as_blobs_and_observers_get_none() -> None:
    frame, crop = bounded_jpeg(photo(), 768, 256_000).data, bounded_jpeg(photo((200, 150)), 768, 256_000).data
    scene = Scene(observation_id="o1", robot_id="r1", context=Context(location_type="corridor", zone="z1"),
                  captured_at=datetime.now(UTC), caption="", overlay_jpeg=b"overlay", frame_jpeg=frame,
                  crop_jpeg=crop)
    payload, attachment = encode(scene)
    assert b"frame_jpeg" not in payload and b"base64" not in payload and len(payload) < 1000
    assert attachment is not None and frame in attachment and crop in attachment
    back = decode(Scene, payload, attachment)
    assert (back.frame_jpeg, back.crop_jpeg, back.overlay_jpeg) == (frame, crop, b"overlay")
    light = scene.without_images()
    assert light.frame_jpeg is None and light.crop_jpeg is None and light.overlay_jpeg == b"overlay"
    _, light_attachment = encode(light)
    assert light_attachment is not None and frame not in light_attachment
    assert scene.frame_jpeg == frame  # the original keeps its images
