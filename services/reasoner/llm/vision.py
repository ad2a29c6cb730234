"""The images a multimodal model is sent: bounded JPEGs, as base64 data URLs in the HTTP request only.

Perception attaches the frame and the salient crop to the scene as bounded, metadata-free JPEGs
(`shared.images`). Here each is checked against this reasoner's own bound before it leaves the process
(header only: no decode when it keeps the bound) and re-encoded only when it does not; one that is not
an image is left out and logged. The model gets them as OpenAI-compatible `image_url` content parts
with `data:image/jpeg;base64,...` URLs — never a link to anything internal, which a cloud model could
not reach and should not learn about. Base64 exists only in that request body.
"""

from __future__ import annotations

import base64
import logging
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

from services.reasoner.scene import SceneImage
from shared.contracts import SentImage
from shared.images import ImageRefused, bounded

log = logging.getLogger("sayso.reasoner.llm")

# What the model is told each image is, in the order they are sent.
ROLE_WORDS = {"frame": "the whole camera frame",
              "crop": "the salient crop: the part of the frame the visual attention (Grad-CAM) points at"}


@dataclass(frozen=True)
class ImagePart:
    """One image as it goes to the model."""

    role: Literal["frame", "crop"]
    jpeg: bytes = field(repr=False)
    width: int
    height: int

    def data_url(self) -> str:
        return "data:image/jpeg;base64," + base64.b64encode(self.jpeg).decode("ascii")

    def sent(self) -> SentImage:
        return SentImage(role=self.role, width=self.width, height=self.height, bytes=len(self.jpeg))


def prepare(images: Sequence[SceneImage], max_side: int, max_bytes: int) -> list[ImagePart]:
    """The scene's images within the bound, in order (frame first); unreadable ones are left out."""
    parts = []
    for image in images:
        try:
            encoded = bounded(image.data, max_side, max_bytes)
        except ImageRefused as exc:
            log.warning("the scene's %s image is left out of the model request: %s", image.role, exc)
            continue
        parts.append(ImagePart(image.role, encoded.data, encoded.width, encoded.height))
    return parts


def content(text: str, parts: Sequence[ImagePart]) -> list[dict[str, Any]]:
    """A user turn's content: the scene text, then each image as an `image_url` part."""
    return [{"type": "text", "text": text},
            *({"type": "image_url", "image_url": {"url": p.data_url()}} for p in parts)]
