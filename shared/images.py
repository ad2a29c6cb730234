"""Images for a multimodal model: JPEG, bounded in side and bytes, with no metadata.

Perception encodes the frame and the salient crop with `bounded_jpeg` once, where it has the pixels,
and attaches them to the scene as raw bytes (never base64 in JSON on the bus). The reasoner checks
each attachment with `within_bounds` before it goes to a model and re-encodes only one that is not
(a scene from an older or foreign sender). Nothing here does I/O beyond memory.

"No metadata" means no EXIF (GPS, camera serials, timestamps), XMP, ICC profile or comment. Pillow
writes EXIF, XMP and ICC only when asked, but copies a decoded JPEG's comment unless told otherwise
(tested), so the encoder says so; `within_bounds` refuses a JPEG that carries any, so a re-encode
strips them.
"""

from __future__ import annotations

import io
from dataclasses import dataclass

from PIL import Image, UnidentifiedImageError

# Quality steps tried in turn until the JPEG fits its byte bound; then the side is reduced.
QUALITIES = (85, 70, 55, 40)
MIN_SIDE = 32  # below this a model sees nothing useful: give up rather than send a smudge
_METADATA = ("exif", "xmp", "icc_profile", "comment", "photoshop", "adobe_transform")


class ImageRefused(ValueError):
    """Bytes that cannot be made into a bounded JPEG (not an image, or it would not fit)."""


@dataclass(frozen=True)
class EncodedImage:
    data: bytes
    width: int
    height: int


def bounded_jpeg(image: Image.Image, max_side: int, max_bytes: int) -> EncodedImage:
    """`image` as an RGB JPEG whose longest side is at most `max_side` and whose size is at most
    `max_bytes`, with no metadata. Raises ImageRefused when even a small, low-quality one is too big."""
    rgb = image if image.mode == "RGB" else image.convert("RGB")
    side = max_side
    while side >= MIN_SIDE:
        scaled = _fit(rgb, side)
        for quality in QUALITIES:
            buf = io.BytesIO()
            # comment=b"": Pillow would copy the source's own comment; no exif/xmp/icc_profile: none written
            scaled.save(buf, "JPEG", quality=quality, comment=b"")
            if buf.tell() <= max_bytes:
                return EncodedImage(buf.getvalue(), scaled.width, scaled.height)
        side = side * 3 // 4
    raise ImageRefused(f"no JPEG of at least {MIN_SIDE} px fits in {max_bytes} bytes")


def _fit(image: Image.Image, side: int) -> Image.Image:
    if max(image.size) <= side:
        return image
    scale = side / max(image.size)
    size = (max(1, round(image.width * scale)), max(1, round(image.height * scale)))
    return image.resize(size, Image.Resampling.BICUBIC)


def within_bounds(data: bytes, max_side: int, max_bytes: int) -> EncodedImage | None:
    """The JPEG as it is when it already keeps the bounds and carries no metadata; else None.
    Reads the header only (no pixel decode)."""
    if len(data) > max_bytes:
        return None
    try:
        with Image.open(io.BytesIO(data)) as im:
            if im.format != "JPEG" or im.mode != "RGB" or max(im.size) > max_side:
                return None
            # Only the JFIF header (APP0) may stay: APP1 is EXIF or XMP, APP2 ICC, APP13 IPTC, ...
            markers = {marker for marker, _ in getattr(im, "applist", [])}
            if markers - {"APP0"} or any(key in im.info for key in _METADATA):
                return None
            return EncodedImage(data, im.width, im.height)
    except (UnidentifiedImageError, OSError, ValueError, Image.DecompressionBombError):
        return None


def bounded(data: bytes, max_side: int, max_bytes: int) -> EncodedImage:
    """`data` (any image Pillow reads) as a bounded, metadata-free JPEG: as it is when it already is
    one, else decoded and re-encoded. Raises ImageRefused for bytes that are not an image."""
    kept = within_bounds(data, max_side, max_bytes)
    if kept is not None:
        return kept
    try:
        with Image.open(io.BytesIO(data)) as im:
            im.load()
            return bounded_jpeg(im, max_side, max_bytes)
    except (UnidentifiedImageError, OSError, ValueError, Image.DecompressionBombError) as exc:
        raise ImageRefused(f"not an image Pillow can read ({type(exc).__name__})") from exc
