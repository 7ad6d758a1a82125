"""Pan-tilt driver over the MAVLink gimbal protocol v2."""

from __future__ import annotations

import math

import numpy as np

from ..config import PanTiltConfig
from ..interfaces import Clock, PanTilt
from .config import PanTiltLinkConfig
from .dialect import common
from .link import MavlinkLink


class MavlinkPanTilt(PanTilt):
    """GIMBAL_MANAGER_SET_PITCHYAW targets (yaw = -pan, pitch = tilt, vehicle frame) and
    GIMBAL_DEVICE_ATTITUDE_STATUS feedback. On a lost link the driver sends a hold, the device
    holds by itself and the driver goes to FAULT until reconnect()."""

    def __init__(self, name: str, clock: Clock, config: PanTiltConfig, link: PanTiltLinkConfig,
                 key: bytes | None = None, link_id: int = 0, poll_period: float = 0.01) -> None:
        super().__init__(name, clock, config, poll_period)
        self.link_config = link
        self.link = MavlinkLink(name, link, common(), "GIMBAL_DEVICE_ATTITUDE_STATUS", key, link_id,
                                on_lost=self._on_lost)

    def _connect(self) -> None:
        mav = common()
        self.link.open()
        self.link.command_long(mav.MAV_CMD_SET_MESSAGE_INTERVAL,
                               mav.MAVLINK_MSG_ID_GIMBAL_DEVICE_ATTITUDE_STATUS,
                               1e6 / self.link_config.telemetry_hz)

    def _disconnect(self) -> None:
        self.link.close()

    def _on_lost(self, reason: str) -> None:
        self._halt()
        self._link_lost(self.link.down_error())

    def _command_angles(self, pan: float, tilt: float) -> None:
        self.link.require_healthy()
        self.link.send(self._target(pan, tilt))

    def _read_angles(self) -> tuple[float, float]:
        q = np.asarray(self.link.latest("GIMBAL_DEVICE_ATTITUDE_STATUS").q, dtype=np.float64)
        w, x, y, z = q / np.linalg.norm(q)
        pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
        yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        return -yaw, pitch

    def _halt(self) -> None:
        """No angles and zero rates: the gimbal stops where it is. Best effort; the device also
        holds on link loss."""
        self.link.try_send(self._target(math.nan, math.nan, rate=0.0))

    def _target(self, pan: float, tilt: float, rate: float = math.nan):
        mav = common()
        return mav.MAVLink_gimbal_manager_set_pitchyaw_message(
            self.link_config.target_system, self.link_config.target_component,
            mav.GIMBAL_MANAGER_FLAGS_YAW_IN_VEHICLE_FRAME, 0, tilt, -pan, rate, rate)
