"""Simulated differential base: (v, omega) becomes velocity targets of the planar joints."""

from __future__ import annotations

import numpy as np

from ..config import BaseConfig
from ..interfaces import Clock, DifferentialBase
from ..types import Odometry
from .odometry_drift import DriftingOdometry, OdometryDriftConfig
from .robot_model import BASE_JOINTS
from .world import SimWorld


class SimBase(DifferentialBase):
    """With `drift` enabled the odometry reports a drifting estimate of the true pose; the base is
    placed by hand (a reset, a set-up) at its estimate."""

    def __init__(self, world: SimWorld, clock: Clock, config: BaseConfig, poll_period: float,
                 drift: OdometryDriftConfig | None = None, seed: int = 0) -> None:
        super().__init__("base", clock, config, poll_period)
        self.world = world
        self._command = (0.0, 0.0)
        self._drift = DriftingOdometry(drift, seed) if drift is not None and drift.enabled else None
        self._placements = -1
        world.add_pre_step(self._control)

    def _connect(self) -> None:
        self._command = (0.0, 0.0)

    def _disconnect(self) -> None:
        self._command = (0.0, 0.0)

    def _command_velocity(self, v: float, omega: float) -> None:
        self._command = (v, omega)

    def _control(self) -> None:
        v, omega = self._command
        yaw = self.world.robot.qpos(("base_yaw",))[0]
        self.world.robot.set_velocity_targets(BASE_JOINTS, (v * np.cos(yaw), v * np.sin(yaw), omega))
        if self._drift is not None:
            self._track()

    def _track(self) -> tuple[float, float, float]:
        """The wheels' estimate now: the true pose, or with drift the drifting estimate advanced
        to it. A placement by hand restarts both from the truth and ends any relocalisation."""
        true = tuple(self.world.robot.qpos(BASE_JOINTS))
        if self._placements != self.world.base_placements:
            self._placements = self.world.base_placements
            self.forget_relocalisation()
            if self._drift is not None:
                self._drift.reset(true)
        return true if self._drift is None else tuple(self._drift.update(true))

    def _read_odometry(self) -> Odometry:
        x, y, yaw = self._track()
        return Odometry(float(x), float(y), float((yaw + np.pi) % (2 * np.pi) - np.pi), self.clock.now())
