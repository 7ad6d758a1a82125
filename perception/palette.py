"""Fixed colours per class of L, and colour maps for depth and segmentation images."""

from __future__ import annotations

import numpy as np

CLASS_COLORS: dict[str, tuple[int, int, int]] = {
    "brush": (31, 119, 180),
    "chair": (255, 127, 14),
    "cup": (44, 160, 44),
    "floor": (90, 90, 90),
    "hammer": (214, 39, 40),
    "person": (148, 103, 189),
    "spray_bottle": (140, 86, 75),
    "screwdriver": (227, 119, 194),
    "spanner": (188, 189, 34),
    "shelf": (23, 190, 207),
    "toolbox": (255, 187, 120),
    "tv_monitor": (152, 223, 138),
    "table": (255, 152, 150),
    "door": (197, 176, 213),
    "robot": (40, 40, 40),
    "wall": (200, 200, 200),
}
UNKNOWN_COLOR = (0, 0, 0)


def colorize_segmentation(segmentation: np.ndarray, labels: dict[int, str]) -> np.ndarray:
    """RGB image with each pixel in the colour of its instance's class."""
    out = np.zeros((*segmentation.shape, 3), dtype=np.uint8)
    for instance, label in labels.items():
        out[segmentation == instance] = CLASS_COLORS.get(label, UNKNOWN_COLOR)
    return out


def colorize_depth(depth: np.ndarray, max_depth: float | None = None) -> np.ndarray:
    """Turbo-coloured depth; pixels without depth are black."""
    import cv2

    valid = depth > 0
    top = max_depth or (float(depth[valid].max()) if valid.any() else 1.0)
    scaled = np.clip(depth / top * 255.0, 0, 255).astype(np.uint8)
    colored = cv2.applyColorMap(scaled, cv2.COLORMAP_TURBO)[..., ::-1].copy()
    colored[~valid] = 0
    return colored
