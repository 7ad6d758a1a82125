"""Simulated RGB-D camera on the tilt link; frames may carry ground-truth segmentation. A frame's
pose is the robot's estimate, as on a real robot: the camera's pose on the base (from the head's
joints) composed with the base's estimated pose, not the simulator's camera pose."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..config import CameraConfig
from ..geometry import Pose
from ..interfaces import Clock, RGBDCamera
from ..types import Frame, Intrinsics
from .camera_noise import CameraNoise, CameraNoiseConfig
from .world import SimWorld


class SimCamera(RGBDCamera):
    def __init__(self, world: SimWorld, clock: Clock, config: CameraConfig, segmentation: bool,
                 noise: CameraNoiseConfig | None = None, seed: int = 0,
                 base_estimate: Callable[[], Pose] | None = None) -> None:
        """`base_estimate`: the base's estimated pose (None: the simulator's own camera pose)."""
        super().__init__("camera", clock)
        self.world = world
        self.base_estimate = base_estimate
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

    def _pose(self) -> Pose:
        """The optical frame in the world, as the robot estimates it."""
        if self.base_estimate is None:
            return self.world.camera_pose()
        on_base = self.world.base_pose().inverse() @ self.world.camera_pose()
        return self.base_estimate() @ on_base

    def _render(self) -> Frame:
        images = self.world.render()
        if not self.segmentation:
            return Frame(images.rgb, images.depth, self._intrinsics, self.clock.now(), self._pose())
        ids = np.unique(images.segmentation)
        return Frame(
            images.rgb,
            images.depth,
            self._intrinsics,
            self.clock.now(),
            self._pose(),
            segmentation=images.segmentation,
            labels={int(i): self.world.labels[int(i)] for i in ids if int(i) in self.world.labels},
            names={int(i): self.world.names[int(i)] for i in ids if int(i) in self.world.names},
        )
