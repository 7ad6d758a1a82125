"""Where the search has looked and where it glimpsed its target (our addition to the paper's
mental map, which forgets a view after a few frames and does not know where the head points).

Headings are camera headings in the odometry frame (base yaw + pan), so the memory works on any
robot with odometry and a pan-tilt unit. They fall in `heading_bins` equal sectors. The
vector the policy reads is egocentric: sector 0 is the one the camera faces now, counting
anticlockwise (towards LOOK_LEFT / TURN_LEFT). It holds, per sector, whether the camera looked
there low and high (tilt below or above `tilt_split_deg`) and the best target score seen
there, then the pan and tilt (scaled to [-1, 1] over their limits) and the fraction of the
episode spent.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vigil.config import check
from vigil.hal.geometry import wrap_angle
from vigil.hal.types import Intrinsics
from vigil.perception.detection import Detection

EXTRA_FEATURES = 3  # pan, tilt, fraction of the episode spent


@dataclass(frozen=True)
class ViewMemoryConfig:
    enabled: bool = False
    heading_bins: int = 12
    tilt_split_deg: float = -12.0  # views below this tilt count as low ones

    def __post_init__(self) -> None:
        check(4 <= self.heading_bins <= 72, f"heading_bins: {self.heading_bins} is outside [4, 72]")

    @property
    def size(self) -> int:
        return 3 * self.heading_bins + EXTRA_FEATURES


def _scaled(value: float, limits: tuple[float, float]) -> float:
    low, high = limits
    return float(np.clip(2.0 * (value - low) / (high - low) - 1.0, -1.0, 1.0))


class ViewMemory:
    def __init__(self, config: ViewMemoryConfig) -> None:
        self.config = config
        self.reset()

    def reset(self) -> None:
        bins = self.config.heading_bins
        self._looked = np.zeros((bins, 2), dtype=np.float32)  # [sector, low/high]
        self._best = np.zeros(bins, dtype=np.float32)
        self._heading = 0.0

    def _sector(self, heading: float) -> int:
        width = 2.0 * np.pi / self.config.heading_bins
        return int(np.floor(wrap_angle(heading) / width + 0.5)) % self.config.heading_bins

    def update(self, camera_heading: float, tilt: float, detections: list[Detection], target: str,
               intrinsics: Intrinsics) -> None:
        """Record a view from `camera_heading` (rad, odometry frame) at `tilt` and the
        target's detections in it, each at the bearing of its box centre."""
        self._heading = camera_heading
        self._looked[self._sector(camera_heading), int(tilt >= np.deg2rad(self.config.tilt_split_deg))] = 1.0
        for detection in detections:
            if detection.label != target:
                continue
            u = 0.5 * (detection.box[0] + detection.box[2])
            bearing = camera_heading + float(np.arctan2(intrinsics.cx - u, intrinsics.fx))
            sector = self._sector(bearing)
            self._best[sector] = max(self._best[sector], detection.score)

    def vector(self, pan: float, tilt: float, pan_limits: tuple[float, float],
               tilt_limits: tuple[float, float], progress: float) -> np.ndarray:
        """The egocentric memory (config.size,), float32."""
        shift = -self._sector(self._heading)
        looked = np.roll(self._looked, shift, axis=0).reshape(-1)
        best = np.roll(self._best, shift)
        extra = [_scaled(pan, pan_limits), _scaled(tilt, tilt_limits), float(np.clip(progress, 0.0, 1.0))]
        return np.concatenate([looked, best, np.asarray(extra, dtype=np.float32)]).astype(np.float32)
