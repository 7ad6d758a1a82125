"""Simulated pan-tilt unit: position-driven pan and tilt joints."""

from __future__ import annotations

from ..config import PanTiltConfig
from ..interfaces import Clock, PanTilt
from .robot_model import HEAD_JOINTS
from .world import SimWorld


class SimPanTilt(PanTilt):
    def __init__(self, world: SimWorld, clock: Clock, config: PanTiltConfig, poll_period: float) -> None:
        super().__init__("pan_tilt", clock, config, poll_period)
        self.world = world

    def _connect(self) -> None:
        """The simulated head is always powered."""

    def _disconnect(self) -> None:
        """Nothing to release."""

    def _command_angles(self, pan: float, tilt: float) -> None:
        self.world.robot.set_targets(HEAD_JOINTS, (pan, tilt))

    def _read_angles(self) -> tuple[float, float]:
        pan, tilt = self.world.robot.qpos(HEAD_JOINTS)
        return float(pan), float(tilt)
