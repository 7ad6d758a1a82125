"""Per-pixel appearance features for segmentation inside a detection box.

`ColorFeatures` gives CIE Lab colour, usable with any detector. A learned detector gives its
own backbone features (see `perception.learned_detector`); both return (H, W, C) float32 arrays
at the frame's resolution, roughly unit scale per channel.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from vigil.hal.types import Frame


class FeatureSource(Protocol):
    def features(self, frame: Frame) -> np.ndarray:
        """(H, W, C) float32 features of every pixel of `frame`."""
        ...


class ColorFeatures:
    """CIE Lab colour, lightly blurred, each channel scaled to about [0, 1]."""

    def __init__(self, blur: int = 3) -> None:
        if blur < 1 or blur % 2 == 0:
            raise ValueError(f"blur: {blur} must be an odd number >= 1")
        self.blur = blur

    def features(self, frame: Frame) -> np.ndarray:
        import cv2

        image = frame.rgb if self.blur == 1 else cv2.GaussianBlur(frame.rgb, (self.blur, self.blur), 0)
        lab = cv2.cvtColor(image, cv2.COLOR_RGB2LAB).astype(np.float32)
        return lab / 255.0
