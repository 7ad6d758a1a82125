"""Simulated differential base: (v, omega) becomes velocity targets of the planar joints."""

from __future__ import annotations

import numpy as np

from ..config import BaseConfig
from ..interfaces import Clock, DifferentialBase
from ..types import Odometry
from .robot_model import BASE_JOINTS
from .world import SimWorld


class SimBase(DifferentialBase):
    def __init__(self, world: SimWorld, clock: Clock, config: BaseConfig, poll_period: float) -> None:
        super().__init__("base", clock, config, poll_period)
        self.world = world
        self._command = (0.0, 0.0)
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

    def _read_odometry(self) -> Odometry:
        x, y, yaw = self.world.robot.qpos(BASE_JOINTS)
        return Odometry(float(x), float(y), float((yaw + np.pi) % (2 * np.pi) - np.pi), self.clock.now())
