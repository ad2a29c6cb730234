"""ψ(H, X): the part of the frame the heatmap points at, for the second (region) caption.

The edge summarises H = g(X) as a normalised box around the salient region. The crop keeps a
margin around the box, so the region caption still sees what the object stands on or lies beside,
and is never smaller than a minimum side. A box that already covers most of the frame gives no
crop: its caption would only repeat the whole-frame one.
"""

from __future__ import annotations

import math

from PIL import Image

from shared.contracts import Box

CROP_MARGIN = 0.15  # of the box's width/height, on each side
MIN_CROP_SIDE_PX = 16  # below this BLIP sees only an upsampled blur
WHOLE_FRAME_SHARE = 0.8  # a box covering this share of the frame is the frame


def crop_box_px(width: int, height: int, box: Box, margin: float = CROP_MARGIN) -> tuple[int, int, int, int] | None:
    """The crop in pixels (left, top, right, bottom), or None when there is nothing worth cropping."""
    if width < MIN_CROP_SIDE_PX or height < MIN_CROP_SIDE_PX:
        return None
    bw, bh = box.x1 - box.x0, box.y1 - box.y0
    if bw * bh >= WHOLE_FRAME_SHARE:
        return None
    left = math.floor((box.x0 - margin * bw) * width)
    right = math.ceil((box.x1 + margin * bw) * width)
    top = math.floor((box.y0 - margin * bh) * height)
    bottom = math.ceil((box.y1 + margin * bh) * height)
    left, right = _at_least(left, right, MIN_CROP_SIDE_PX, width)
    top, bottom = _at_least(top, bottom, MIN_CROP_SIDE_PX, height)
    return left, top, right, bottom


def _at_least(lo: int, hi: int, side: int, limit: int) -> tuple[int, int]:
    """Clamp [lo, hi) into [0, limit), growing it around its centre to at least `side` pixels."""
    if hi - lo < side:
        centre = (lo + hi) / 2
        lo, hi = math.floor(centre - side / 2), math.floor(centre - side / 2) + side
    if lo < 0:
        lo, hi = 0, hi - lo
    if hi > limit:
        lo, hi = max(0, lo - (hi - limit)), limit
    return lo, hi


def salient_crop(image: Image.Image, box: Box, margin: float = CROP_MARGIN) -> Image.Image | None:
    """ψ(H, X): the salient region of `image` with context, or None (see `crop_box_px`)."""
    px = crop_box_px(image.width, image.height, box, margin)
    return image.crop(px) if px is not None else None


# Words that carry no content of their own in a caption: the region caption "can change the decision"
# only when it names something the frame's caption did not.
_FILLER = frozenset(
    "a an the of on in at with and or is are was were there this that it its some two three several to from "
    "by near next beside close up down into onto over under behind front top side view picture photo image "
    "shot close-up closeup blurry blurred dark black white background".split()
)


def content_words(caption: str) -> set[str]:
    return {w for w in "".join(c if c.isalnum() or c in "-'" else " " for c in caption.lower()).split()
            if w not in _FILLER and len(w) > 1}


def adds_content(frame_caption: str, region_caption: str | None) -> bool:
    """True when the crop's caption names something the frame's caption does not (so reading both can
    change the decision); False when it only repeats it, or is empty."""
    if not region_caption:
        return False
    return bool(content_words(region_caption) - content_words(frame_caption))
