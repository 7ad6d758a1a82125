"""What a real RGB-D camera of the Xtion/Kinect class does to a rendered frame: depth noise
growing with the square of the distance (structured light: a few mm at 1 m, centimetres at 4 m),
no depth at depth edges (the projector's shadow and mixed pixels) nor on dark or glaring
surfaces, and pixel noise, so that no two frames of a batch are alike."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from vigil.config import check

from ..types import Frame


@dataclass(frozen=True)
class CameraNoiseConfig:
    enabled: bool = False
    depth_sigma_at_1m: float = 0.0015  # m; the depth noise's standard deviation grows with d**2
    edge_step: float = 0.1  # m of depth between neighbouring pixels that marks a depth edge
    edge_dropout: float = 0.5  # share of the pixels at a depth edge that read no depth
    dark_level: int = 25  # grey level below which a surface returns too little light
    glare_level: int = 250  # grey level from which a surface glares (specular highlights)
    surface_dropout: float = 0.6  # share of the dark or glaring pixels that read no depth
    rgb_sigma: float = 3.0  # grey levels of pixel noise (a camera indoors)

    def __post_init__(self) -> None:
        for name in ("edge_dropout", "surface_dropout"):
            value = getattr(self, name)
            check(0.0 <= value <= 1.0, f"camera_noise.{name}: {value} is outside [0, 1]")
        for name in ("depth_sigma_at_1m", "edge_step", "rgb_sigma"):
            check(getattr(self, name) >= 0.0, f"camera_noise.{name} must be >= 0")
        check(0 <= self.dark_level < self.glare_level <= 256,
              "camera_noise: need 0 <= dark_level < glare_level <= 256")


class CameraNoise:
    """Applies `CameraNoiseConfig` to frames, from its own seeded generator."""

    def __init__(self, config: CameraNoiseConfig, seed: int) -> None:
        self.config = config
        self.rng = np.random.default_rng([seed, 9176])

    def apply(self, frame: Frame) -> Frame:
        if not self.config.enabled:
            return frame
        return replace(frame, rgb=self._rgb(frame.rgb), depth=self._depth(frame.depth, frame.rgb))

    def _depth(self, depth: np.ndarray, rgb: np.ndarray) -> np.ndarray:
        c = self.config
        valid = depth > 0
        noisy = depth + self.rng.normal(0.0, 1.0, depth.shape) * c.depth_sigma_at_1m * depth**2
        lost = self._at_edges(depth, valid) & (self.rng.random(depth.shape) < c.edge_dropout)
        grey = rgb.mean(axis=2)
        bad_surface = (grey < c.dark_level) | (grey >= c.glare_level)
        lost |= bad_surface & (self.rng.random(depth.shape) < c.surface_dropout)
        return np.where(valid & ~lost, noisy, 0.0).astype(np.float32)

    def _at_edges(self, depth: np.ndarray, valid: np.ndarray) -> np.ndarray:
        """Pixels whose depth differs from a 4-neighbour's by more than `edge_step`."""
        step = self.config.edge_step
        edge = np.zeros(depth.shape, dtype=bool)
        rows = np.abs(np.diff(depth, axis=0)) > step
        cols = np.abs(np.diff(depth, axis=1)) > step
        edge[:-1] |= rows
        edge[1:] |= rows
        edge[:, :-1] |= cols
        edge[:, 1:] |= cols
        return edge & valid

    def _rgb(self, rgb: np.ndarray) -> np.ndarray:
        if self.config.rgb_sigma <= 0:
            return rgb
        noise = self.rng.normal(0.0, self.config.rgb_sigma, rgb.shape)
        return np.clip(rgb + noise, 0, 255).astype(np.uint8)
