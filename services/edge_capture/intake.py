"""Image intake: bytes from a client (or a frame from a camera) → one normalised RGB frame.

Pure functions, no I/O. The format is decided by the content (magic bytes), never by a file name
or a client's content type. The pixel count is read from the header and checked *before* any
pixel is decoded, so a small file that claims 30000×30000 (a decompression bomb) costs nothing.
Every valid JPEG / PNG becomes 8-bit RGB: CMYK, 16-bit, palette and alpha images included.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from typing import Literal

import numpy as np
from PIL import Image, ImageOps, UnidentifiedImageError

ImageFormat = Literal["jpeg", "png"]

_JPEG_MAGIC = b"\xff\xd8\xff"
_PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


class IntakeError(ValueError):
    """An image the edge will not take: an HTTP status and a sentence saying what to fix."""

    def __init__(self, status: int, message: str, field: str = "image") -> None:
        super().__init__(message)
        self.status = status
        self.message = message
        self.field = field


@dataclass(frozen=True)
class Limits:
    max_bytes: int = 10 * 1024 * 1024
    max_pixels: int = 40_000_000
    min_side: int = 16
    max_side: int = 1280  # the frame that is published is scaled down to this


@dataclass(frozen=True)
class Frame:
    """A normalised frame: 8-bit RGB, EXIF orientation applied, longest side ≤ Limits.max_side."""

    image: Image.Image
    source_format: ImageFormat
    original_size: tuple[int, int]  # width, height as sent (after orientation)

    @property
    def size(self) -> tuple[int, int]:
        return self.image.size


def sniff_format(data: bytes) -> ImageFormat | None:
    if data.startswith(_JPEG_MAGIC):
        return "jpeg"
    if data.startswith(_PNG_MAGIC):
        return "png"
    return None


def decode_image(data: bytes, limits: Limits) -> Frame:
    """Validate and normalise an uploaded image. Raises IntakeError; nothing else escapes."""
    if not data:
        raise IntakeError(400, "The image is empty (0 bytes); attach the JPEG or PNG file itself.")
    if len(data) > limits.max_bytes:
        raise IntakeError(
            413,
            f"The image has {len(data)} bytes; the limit is {limits.max_bytes} "
            "(SAYSO_MAX_IMAGE_BYTES). Send a smaller or more compressed image.",
        )
    fmt = sniff_format(data)
    if fmt is None:
        raise IntakeError(
            415,
            f"The upload is not a JPEG or PNG image (it starts with {data[:8]!r}); "
            "send a JPEG or PNG file, whatever its name.",
        )
    claimed = header_size(data, fmt)
    if claimed is not None and claimed[0] * claimed[1] > limits.max_pixels:
        raise _too_many_pixels(claimed, limits)
    try:
        img = Image.open(io.BytesIO(data), formats=["JPEG"] if fmt == "jpeg" else ["PNG"])
    except Image.DecompressionBombError as exc:
        raise _too_many_pixels(claimed, limits) from exc
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError, EOFError) as exc:
        raise IntakeError(
            400, f"The {fmt.upper()} header could not be read ({exc}); the file is truncated or corrupt. "
            "Re-send the complete file."
        ) from exc
    width, height = img.size
    if width * height > limits.max_pixels:  # from the header only: nothing decoded yet
        raise _too_many_pixels((width, height), limits)
    _check_small(width, height, limits)
    try:
        if fmt == "jpeg":  # decode big JPEGs at a reduced DCT scale: less time, less memory
            img.draft("RGB", (limits.max_side, limits.max_side))
        img.load()
        frame = _normalise(img, limits, original=(width, height))
    except IntakeError:
        raise
    except Image.DecompressionBombError as exc:
        raise _too_many_pixels((width, height), limits) from exc
    except Exception as exc:  # PIL raises many types for broken data; all mean the same to a client
        raise IntakeError(
            400,
            f"The {fmt.upper()} image could not be decoded ({type(exc).__name__}: {exc}); it is truncated "
            "or corrupt. Re-send the complete file.",
        ) from exc
    return Frame(frame.image, fmt, frame.original_size)


def header_size(data: bytes, fmt: ImageFormat) -> tuple[int, int] | None:
    """Width and height as the header claims them, read without decoding anything."""
    if fmt == "png":
        if len(data) >= 24 and data[12:16] == b"IHDR":
            return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
        return None
    pos = 2  # JPEG: walk the markers to the first start-of-frame
    while pos + 4 <= len(data):
        if data[pos] != 0xFF:
            return None
        marker = data[pos + 1]
        if marker == 0xFF:
            pos += 1
            continue
        if marker in (0xD8, 0x01) or 0xD0 <= marker <= 0xD7:
            pos += 2
            continue
        length = int.from_bytes(data[pos + 2 : pos + 4], "big")
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            if pos + 9 > len(data):
                return None
            height = int.from_bytes(data[pos + 5 : pos + 7], "big")
            width = int.from_bytes(data[pos + 7 : pos + 9], "big")
            return width, height
        if length < 2:
            return None
        pos += 2 + length
    return None


def from_array_bgr(pixels: np.ndarray, limits: Limits) -> Frame:
    """A camera / video frame (OpenCV's BGR uint8) → a normalised frame."""
    if pixels.ndim != 3 or pixels.shape[2] != 3:
        raise IntakeError(400, f"A camera frame must be H×W×3; got shape {pixels.shape}.")
    rgb = np.ascontiguousarray(pixels[:, :, ::-1])
    return _normalise(Image.fromarray(rgb.astype(np.uint8), "RGB"), limits)


def _too_many_pixels(size: tuple[int, int] | None, limits: Limits) -> IntakeError:
    claimed = f"{size[0]}×{size[1]} = {size[0] * size[1]} pixels" if size else "too many pixels"
    return IntakeError(
        413,
        f"The image claims {claimed}; the limit is {limits.max_pixels} pixels (SAYSO_MAX_IMAGE_PIXELS). "
        "Scale it down before sending.",
    )


def _check_small(width: int, height: int, limits: Limits) -> None:
    if min(width, height) < limits.min_side:
        raise IntakeError(
            400,
            f"The image is {width}×{height} pixels; both sides must be at least {limits.min_side} "
            "(SAYSO_MIN_IMAGE_SIDE). Send the camera frame itself, not a thumbnail.",
        )


def _normalise(img: Image.Image, limits: Limits, original: tuple[int, int] | None = None) -> Frame:
    before = img.size
    original = original or before
    try:
        img = ImageOps.exif_transpose(img) or img
    except Exception:  # a broken EXIF block does not make the pixels wrong: keep them as stored
        pass
    if img.size != before:  # rotated by 90°: the sent size turns with it
        original = (original[1], original[0])
    _check_small(*img.size, limits)
    rgb = to_rgb8(img)
    if max(rgb.size) > limits.max_side:
        scale = limits.max_side / max(rgb.size)
        size = (max(1, round(rgb.width * scale)), max(1, round(rgb.height * scale)))
        rgb = rgb.resize(size, Image.Resampling.BILINEAR, reducing_gap=2.0)
    return Frame(rgb, "jpeg", original)


def to_rgb8(img: Image.Image) -> Image.Image:
    """Any PIL mode → 8-bit RGB. 16-bit is scaled (not clipped); alpha is composited on white."""
    mode = img.mode
    if mode == "RGB":
        return img
    if mode in ("I;16", "I;16L", "I;16B", "I;16N", "I", "F"):
        arr = np.asarray(img, dtype=np.float64)
        top = 65535.0 if mode.startswith("I;16") or arr.max(initial=0) > 255 else 255.0
        if mode == "F":
            lo, hi = float(np.nanmin(arr, initial=0.0)), float(np.nanmax(arr, initial=1.0))
            arr, top = arr - lo, (hi - lo) or 1.0
        grey = np.clip(np.nan_to_num(arr) * (255.0 / top), 0, 255).astype(np.uint8)
        return Image.fromarray(grey, "L").convert("RGB")
    if mode in ("RGBA", "LA", "PA", "La", "RGBa") or (mode == "P" and "transparency" in img.info):
        rgba = img.convert("RGBA")
        background = Image.new("RGBA", rgba.size, (255, 255, 255, 255))
        return Image.alpha_composite(background, rgba).convert("RGB")
    return img.convert("RGB")


def encode_jpeg(img: Image.Image, quality: int = 90) -> bytes:
    """The observation's JPEG. No metadata travels on: Pillow writes no EXIF, XMP or ICC unless
    asked, but it copies a decoded JPEG's comment (a client's GPS note, a serial) unless told not to."""
    buf = io.BytesIO()
    img.save(buf, "JPEG", quality=quality, comment=b"")
    return buf.getvalue()


def model_input(img: Image.Image, side: int) -> Image.Image:
    """The whole frame squeezed to side×side: no crop, so the heatmap covers the entire frame."""
    return img.resize((side, side), Image.Resampling.BILINEAR)
