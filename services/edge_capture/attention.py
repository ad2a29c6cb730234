"""The paper's "visual attention summary": a Grad-CAM map in words and numbers, and an overlay.

Pure functions on arrays. Coordinates are normalised to the whole frame (0..1, x right, y down):
the model saw the entire frame squeezed to a square, so the map lines up with the frame.
"""

from __future__ import annotations

import cv2
import numpy as np
from PIL import Image

from shared.contracts import Box, HeatmapSummary, LabelScore, ObjectHint

_ROWS = ("upper", "middle", "lower")
_COLS = ("left", "center", "right")


def peak_words(x: float, y: float) -> str:
    """Where a point sits in a 3×3 grid of the frame: 'upper left', 'center', 'lower right'..."""
    row = _ROWS[min(2, int(y * 3))]
    col = _COLS[min(2, int(x * 3))]
    if row == "middle":
        return "center" if col == "center" else f"middle {col}"
    return f"{row} {col}"


def summarise(
    cam: np.ndarray,
    probabilities: np.ndarray,
    id2label: dict[int, str],
    *,
    threshold: float = 0.5,
    side: int = 224,
    top_k: int = 3,
) -> HeatmapSummary:
    """Peak in words, salient share above `threshold`, the box of the salient region around the
    peak, and the top-k labels with probabilities (as `top_labels` and as the `objects` hints)."""
    heat = upsample(cam, side, side)
    peak_y, peak_x = np.unravel_index(int(np.argmax(heat)), heat.shape)
    h, w = heat.shape
    mask = (heat >= threshold * float(heat.max())) if heat.max() > 0 else np.zeros_like(heat, dtype=bool)
    share = float(mask.mean())
    box = _region_box(mask, int(peak_x), int(peak_y))
    order = np.argsort(probabilities)[::-1][:top_k]
    labels = [
        LabelScore(label=_label(id2label, int(i)), probability=min(1.0, max(0.0, float(probabilities[i]))))
        for i in order
    ]
    return HeatmapSummary(
        peak=peak_words((peak_x + 0.5) / w, (peak_y + 0.5) / h) if heat.max() > 0 else "nowhere (flat map)",
        salient_share=round(share, 4),
        box=box,
        top_labels=labels,
        objects=[ObjectHint(label=x.label, p=round(x.probability, 4)) for x in labels],
    )


def upsample(cam: np.ndarray, width: int, height: int) -> np.ndarray:
    return np.asarray(cv2.resize(cam.astype(np.float32), (width, height), interpolation=cv2.INTER_LINEAR))


def _region_box(mask: np.ndarray, peak_x: int, peak_y: int) -> Box:
    """The bounding box of the connected salient region that holds the peak (what ψ crops)."""
    h, w = mask.shape
    if not mask.any():
        return Box(x0=0.0, y0=0.0, x1=1.0, y1=1.0)
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    region = int(labels[peak_y, peak_x])
    if region == 0:  # the peak is below threshold only if the map is flat; take the largest region
        region = 1 + int(np.argmax(stats[1:count, cv2.CC_STAT_AREA]))
    x, y, bw, bh = (int(v) for v in stats[region, :4])
    return Box(x0=round(x / w, 4), y0=round(y / h, 4), x1=round((x + bw) / w, 4), y1=round((y + bh) / h, 4))


def _label(id2label: dict[int, str], index: int) -> str:
    name = id2label.get(index, f"class {index}")
    return (name.split(",")[0].strip() or f"class {index}")[:200]


def overlay_jpeg(frame: Image.Image, cam: np.ndarray, *, max_side: int = 640, alpha: float = 0.45) -> bytes:
    """The heatmap in colour over the frame, for people (the dashboard, the incident mail)."""
    img = frame.convert("RGB")
    if max(img.size) > max_side:
        scale = max_side / max(img.size)
        img = img.resize((max(1, round(img.width * scale)), max(1, round(img.height * scale))))
    bgr = cv2.cvtColor(np.asarray(img), cv2.COLOR_RGB2BGR)
    heat = upsample(cam, img.width, img.height)
    colour = cv2.applyColorMap(np.clip(heat * 255, 0, 255).astype(np.uint8), cv2.COLORMAP_JET)
    blended = cv2.addWeighted(colour, alpha, bgr, 1 - alpha, 0)
    ok, encoded = cv2.imencode(".jpg", blended, [cv2.IMWRITE_JPEG_QUALITY, 85])
    if not ok:
        raise RuntimeError("OpenCV could not encode the overlay JPEG")
    return bytes(encoded.tobytes())
