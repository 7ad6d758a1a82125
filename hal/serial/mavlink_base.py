"""Differential base driver over MAVLink 2: body-frame velocity setpoints, ODOMETRY feedback."""

from __future__ import annotations

import time
from collections.abc import Callable

from ..config import BaseConfig
from ..geometry import yaw_of
from ..interfaces import Clock
from ..types import Odometry
from .config import BaseLinkConfig
from .dialect import common
from .link import MavlinkLink
from .streaming_base import StreamingBase

# SET_POSITION_TARGET_LOCAL_NED type mask: use vx, vy, vz and yaw rate only.
VELOCITY_YAW_RATE_MASK = 0x05E7


class MavlinkBase(StreamingBase):
    """SET_POSITION_TARGET_LOCAL_NED in MAV_FRAME_BODY_NED (vx, yaw rate), ODOMETRY back; armed
    with COMMAND_LONG on connect, disarmed on close."""

    telemetry_kind = "ODOMETRY"

    def __init__(self, name: str, clock: Clock, config: BaseConfig, link: BaseLinkConfig,
                 key: bytes | None = None, link_id: int = 0, poll_period: float = 0.01) -> None:
        self._key, self._link_id = key, link_id
        super().__init__(name, clock, config, link, poll_period)

    def _make_link(self, on_tick: Callable[[], None], on_lost: Callable[[str], None]) -> MavlinkLink:
        return MavlinkLink(self.name, self.link_config, common(), "ODOMETRY", self._key, self._link_id,
                           on_tick=on_tick, on_lost=on_lost)

    def _connect(self) -> None:
        mav = common()
        self.link.open()
        self.link.command_long(mav.MAV_CMD_SET_MESSAGE_INTERVAL, mav.MAVLINK_MSG_ID_ODOMETRY,
                               1e6 / self.link_config.telemetry_hz)
        self.link.command_long(mav.MAV_CMD_COMPONENT_ARM_DISARM, 1)

    def _disconnect(self) -> None:
        if self.link.healthy:
            self.link.try_send(self.link.command_message(common().MAV_CMD_COMPONENT_ARM_DISARM, 0))
        self.link.close()

    def _read_odometry(self) -> Odometry:
        message = self.link.latest("ODOMETRY")
        yaw_ned = yaw_of([message.q[0], message.q[1], message.q[2], message.q[3]])
        return Odometry(float(message.x), -float(message.y), -yaw_ned, message.time_usec / 1e6)

    def _at_rest(self, telemetry) -> bool:
        return telemetry.vx == 0.0 and telemetry.yawspeed == 0.0

    def setpoint_frames(self, v: float, omega: float) -> list:
        mav = common()
        return [mav.MAVLink_set_position_target_local_ned_message(
            int(time.monotonic() * 1000) & 0xFFFFFFFF, self.link_config.target_system,
            self.link_config.target_component, mav.MAV_FRAME_BODY_NED, VELOCITY_YAW_RATE_MASK,
            0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -omega)]
