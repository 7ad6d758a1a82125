"""Detections and the detector interface: a frame in, a list of detections out."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from vigil.hal.types import Frame


@dataclass(frozen=True)
class Detection:
    """One detected object: class label, confidence in [0, 1], box (x0, y0, x1, y1) in pixels
    (x1, y1 exclusive), and a boolean mask of the frame's size when the detector gives one."""

    label: str
    score: float
    box: tuple[int, int, int, int]
    mask: np.ndarray | None = None

    def region(self, shape: tuple[int, int]) -> np.ndarray:
        """The mask, or the filled box when there is no mask."""
        if self.mask is not None:
            return self.mask
        region = np.zeros(shape, dtype=bool)
        x0, y0, x1, y1 = self.box
        region[y0:y1, x0:x1] = True
        return region


def box_area(box: tuple[int, int, int, int]) -> int:
    return max(0, box[2] - box[0]) * max(0, box[3] - box[1])


def box_intersection(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> int:
    """Pixels the two boxes share."""
    return box_area((max(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), min(a[3], b[3])))


class Detector(Protocol):
    classes: tuple[str, ...]
    frame_size: tuple[int, int] | None  # (width, height) it works best at; None: any
    needs_segmentation: bool  # it reads the simulator's ground-truth segmentation (an oracle)

    def detect(self, frame: Frame) -> list[Detection]: ...

    def reset(self, seed: int | None = None) -> None:
        """Re-seed any randomness (noise models); a no-op for deterministic detectors."""
