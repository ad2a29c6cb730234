"""A camera sample from ROS 2 (CDR) → a normalised frame, through the edge's own intake limits.

- `sensor_msgs/msg/CompressedImage`: its `data` is a JPEG or PNG, decoded by `intake.decode_image`
  exactly as an upload is (format by content, byte / pixel / side limits, decompression bombs refused).
- `sensor_msgs/msg/Image`: encodings `rgb8`, `bgr8` and `mono8`; the claimed size is checked against
  SAYSO_MAX_IMAGE_PIXELS before a pixel is touched, and `step` × `height` must match the data.

Every failure is an `IntakeError` with the status the REST intake would give (400 truncated / corrupt,
413 too large, 415 not an image or an unsupported encoding) and a sentence saying what to fix.
Pure, no I/O; blocking (decoding), so call it from a worker thread.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from services.edge_capture.intake import Frame, IntakeError, Limits, decode_image, from_array_bgr
from services.edge_capture.ros2.messages import COMPRESSED_IMAGE, IMAGE, CdrError, Codec

ENCODINGS = {"rgb8": 3, "bgr8": 3, "mono8": 1}
_CDR_SLACK = 64 * 1024  # header, frame id, format string: far less than this


def max_sample_bytes(typename: str, limits: Limits) -> int:
    """The largest CDR sample worth decoding: a compressed image up to SAYSO_MAX_IMAGE_BYTES, a raw one
    up to SAYSO_MAX_IMAGE_PIXELS of rgb8."""
    return (limits.max_bytes if typename == COMPRESSED_IMAGE else 3 * limits.max_pixels) + _CDR_SLACK


def frame_from_sample(codec: Codec, typename: str, payload: bytes, limits: Limits) -> Frame:
    """Decode one camera sample. Raises IntakeError; nothing else escapes."""
    if typename not in (COMPRESSED_IMAGE, IMAGE):
        raise IntakeError(415, f"ROS 2 type {typename} is not a camera image; publish {COMPRESSED_IMAGE} "
                               f"(topic …/compressed) or {IMAGE}.")
    limit = max_sample_bytes(typename, limits)
    if len(payload) > limit:
        raise IntakeError(413, f"The {typename} sample has {len(payload)} bytes; at most {limit} are taken "
                               "(SAYSO_MAX_IMAGE_BYTES / SAYSO_MAX_IMAGE_PIXELS). Publish a smaller frame.")
    try:
        message = codec.decode(payload, typename)
    except CdrError as exc:
        raise IntakeError(400, f"The sample could not be decoded: {exc}. It is truncated, or the topic "
                               f"carries another type than {typename}.") from exc
    if typename == COMPRESSED_IMAGE:
        return decode_image(bytes(message.data), limits)
    return _raw_frame(message, limits)


def _raw_frame(message: Any, limits: Limits) -> Frame:
    encoding = str(message.encoding)
    width, height, step = int(message.width), int(message.height), int(message.step)
    data: np.ndarray = np.asarray(message.data, dtype=np.uint8)
    channels = ENCODINGS.get(encoding)
    if channels is None:
        raise IntakeError(415, f"sensor_msgs/Image encoding {encoding!r} is not supported; publish rgb8, "
                               "bgr8 or mono8, or a CompressedImage on …/compressed.")
    if width * height > limits.max_pixels:
        raise IntakeError(413, f"The image claims {width}×{height} = {width * height} pixels; the limit is "
                               f"{limits.max_pixels} pixels (SAYSO_MAX_IMAGE_PIXELS). Scale it down before "
                               "publishing.")
    if min(width, height) < limits.min_side:
        raise IntakeError(400, f"The image is {width}×{height} pixels; both sides must be at least "
                               f"{limits.min_side} (SAYSO_MIN_IMAGE_SIDE).")
    if step < width * channels:
        raise IntakeError(400, f"step {step} is shorter than a {encoding} row of {width} pixels "
                               f"({width * channels} bytes); the message is malformed.")
    if data.size != step * height:
        raise IntakeError(400, f"The image has {data.size} data bytes; step × height = {step * height}. "
                               "It is truncated or malformed.")
    rows = data.reshape(height, step)[:, : width * channels].reshape(height, width, channels)
    if encoding == "mono8":
        bgr = np.repeat(rows, 3, axis=2)
    elif encoding == "rgb8":
        bgr = rows[:, :, ::-1]
    else:
        bgr = rows
    return from_array_bgr(bgr, limits)
