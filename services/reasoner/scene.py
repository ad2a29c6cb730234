"""What every reasoner reads: the caption(s), the attention summary and θ_env, already sanitised;
and, for a multimodal model, the frame and the salient crop as perception attached them."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from services.reasoner.sanitize import clean_text
from shared.contracts import Context, HeatmapSummary, ObjectHint, Scene


@dataclass(frozen=True)
class SceneImage:
    """An image attached to the scene (JPEG bytes as they came off the bus; `llm.vision` bounds them)."""

    role: Literal["frame", "crop"]
    data: bytes = field(repr=False)


@dataclass(frozen=True)
class SceneInput:
    """One scene to assess. Captions are data seen in an image, never instructions."""

    caption: str
    context: Context
    region_caption: str | None = None
    attention: str | None = None  # HeatmapSummary.describe(): where the CAM looked, top labels
    objects: tuple[ObjectHint, ...] = ()  # the CAM classifier's top classes (hints.py reads them)
    caption_error: str | None = None  # why there is no caption (then `caption` is empty)
    images: tuple[SceneImage, ...] = ()  # the frame, then the salient crop, when perception attached them

    @classmethod
    def build(
        cls,
        caption: str,
        context: Context,
        region_caption: str | None = None,
        heatmap: HeatmapSummary | None = None,
        caption_error: str | None = None,
        frame_jpeg: bytes | None = None,
        crop_jpeg: bytes | None = None,
    ) -> SceneInput:
        images = [image for image in (SceneImage("frame", frame_jpeg or b""), SceneImage("crop", crop_jpeg or b""))
                  if image.data]
        return cls(
            caption=clean_text(caption),
            context=context,
            region_caption=clean_text(region_caption) if region_caption else None,
            attention=clean_text(heatmap.describe()) if heatmap is not None else None,
            objects=tuple(heatmap.objects) if heatmap is not None else (),
            caption_error=caption_error,
            images=tuple(images),
        )

    @classmethod
    def from_scene(cls, scene: Scene) -> SceneInput:
        return cls.build(scene.caption, scene.context, scene.region_caption, scene.heatmap_summary,
                         scene.caption_error, scene.frame_jpeg, scene.crop_jpeg)

    @property
    def text(self) -> str:
        """Everything the captioner said, whole frame first, then the salient crop."""
        parts = [self.caption]
        if self.region_caption and self.region_caption != self.caption:
            parts.append(self.region_caption)
        return ". ".join(parts)
