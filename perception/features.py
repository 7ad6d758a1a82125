"""Per-pixel appearance features for segmentation inside a detection box.

`ColorFeatures` gives CIE Lab colour and works with any detector; a learned detector adds its
backbone features (see `perception.learned_detector`), and `FeatureStack` joins sources. Each
source samples its features at given pixels, whatever resolution it computes them at.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from vigil.hal.types import Frame


class FeatureSource(Protocol):
    def sample(self, frame: Frame, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """(N, C) float32 features of the pixels (rows, cols) of `frame`, about unit scale."""
        ...


class ColorFeatures:
    """CIE Lab colour, lightly blurred, each channel scaled to about [0, 1]."""

    def __init__(self, blur: int = 3) -> None:
        if blur < 1 or blur % 2 == 0:
            raise ValueError(f"blur: {blur} must be an odd number >= 1")
        self.blur = blur
        self._cache: tuple[Frame, np.ndarray] | None = None

    def sample(self, frame: Frame, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        if self._cache is None or self._cache[0] is not frame:
            import cv2

            image = frame.rgb if self.blur == 1 else cv2.GaussianBlur(frame.rgb, (self.blur, self.blur), 0)
            self._cache = (frame, cv2.cvtColor(image, cv2.COLOR_RGB2LAB).astype(np.float32) / 255.0)
        return self._cache[1][rows, cols]


class FeatureStack:
    """Several sources side by side, each scaled by its weight."""

    def __init__(self, sources: list[tuple[FeatureSource, float]]) -> None:
        if not sources:
            raise ValueError("FeatureStack needs at least one source")
        self.sources = sources

    def sample(self, frame: Frame, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        return np.concatenate([weight * source.sample(frame, rows, cols) for source, weight in self.sources],
                              axis=-1)
