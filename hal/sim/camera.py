"""Simulated RGB-D camera on the tilt link; frames may carry ground-truth segmentation."""

from __future__ import annotations

import numpy as np

from ..config import CameraConfig
from ..interfaces import Clock, RGBDCamera
from ..types import Frame, Intrinsics
from .camera_noise import CameraNoise, CameraNoiseConfig
from .world import SimWorld


class SimCamera(RGBDCamera):
    def __init__(self, world: SimWorld, clock: Clock, config: CameraConfig, segmentation: bool,
                 noise: CameraNoiseConfig | None = None, seed: int = 0) -> None:
        super().__init__("camera", clock)
        self.world = world
        self.config = config
        self.segmentation = segmentation
        self.noise = CameraNoise(noise or CameraNoiseConfig(), seed)
        camera = world.camera
        self._intrinsics = Intrinsics(
            config.width,
            config.height,
            float(camera.fx),
            float(camera.fy),
            float(camera.cx),
            float(camera.cy),
        )

    @property
    def intrinsics(self) -> Intrinsics:
        return self._intrinsics

    def _connect(self) -> None:
        """The simulated camera is always streaming."""

    def _disconnect(self) -> None:
        """Nothing to release."""

    def _capture(self, timeout: float | None) -> Frame:
        return self.noise.apply(self._render())

    def _render(self) -> Frame:
        images = self.world.render()
        if not self.segmentation:
            return Frame(
                images.rgb, images.depth, self._intrinsics, self.clock.now(), self.world.camera_pose()
            )
        ids = np.unique(images.segmentation)
        return Frame(
            images.rgb,
            images.depth,
            self._intrinsics,
            self.clock.now(),
            self.world.camera_pose(),
            segmentation=images.segmentation,
            labels={int(i): self.world.labels[int(i)] for i in ids if int(i) in self.world.labels},
            names={int(i): self.world.names[int(i)] for i in ids if int(i) in self.world.names},
        )
