"""Differential base driver over MAVLink 2: body-frame velocity setpoints, ODOMETRY feedback."""

from __future__ import annotations

import contextlib
import threading
import time

from ..config import BaseConfig
from ..errors import DeviceTimeoutError
from ..geometry import yaw_of
from ..interfaces import Clock, DifferentialBase
from ..types import Odometry
from .config import BaseLinkConfig
from .dialect import common
from .link import MavlinkLink

# SET_POSITION_TARGET_LOCAL_NED type mask: use vx, vy, vz and yaw rate only.
VELOCITY_YAW_RATE_MASK = 0x05E7


class MavlinkBase(DifferentialBase):
    """Streams the current (v, omega) setpoint at `setpoint_hz` while the link is healthy.

    The device stops by itself `command_timeout` after the last setpoint it accepted, so a
    crashed host, a cut cable or rejected frames all stop the base. When the link is lost the
    driver zeroes its setpoint; motion resumes only on a new command once the link is back.
    """

    def __init__(self, name: str, clock: Clock, config: BaseConfig, link: BaseLinkConfig,
                 key: bytes | None = None, link_id: int = 0, poll_period: float = 0.01) -> None:
        super().__init__(name, clock, config, poll_period)
        self.link_config = link
        self.link = MavlinkLink(name, link, common(), "ODOMETRY", key, link_id,
                                on_tick=self._stream, on_lost=self._on_lost)
        self._setpoint = (0.0, 0.0)
        self._setpoint_lock = threading.Lock()
        self._next_stream = 0.0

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

    def _command_velocity(self, v: float, omega: float) -> None:
        stopping = v == 0.0 and omega == 0.0
        with self._setpoint_lock:
            self._setpoint = (v, omega)
        if stopping:
            self._stop_and_settle()
            return
        self.link.require_healthy()
        self.link.send(self.setpoint_message(v, omega))
        self._next_stream = time.monotonic() + 1.0 / self.link_config.setpoint_hz

    def _stop_and_settle(self) -> None:
        """Send a zero setpoint even on a bad link; on a good one, wait (briefly, without raising)
        for odometry taken at rest, so that odometry() right after stop() is final."""
        sent = time.monotonic()
        if not self.link.try_send(self.setpoint_message(0.0, 0.0)) or not self.link.healthy:
            return

        def at_rest() -> bool:
            message = self.link.received_after("ODOMETRY", sent)
            return message is not None and message.vx == 0.0 and message.yawspeed == 0.0

        with contextlib.suppress(DeviceTimeoutError):
            self.link.wait_for(at_rest, 3.0 / self.link_config.telemetry_hz, "ODOMETRY at rest")

    def _read_odometry(self) -> Odometry:
        message = self.link.latest("ODOMETRY")
        yaw_ned = yaw_of([message.q[0], message.q[1], message.q[2], message.q[3]])
        return Odometry(float(message.x), -float(message.y), -yaw_ned, message.time_usec / 1e6)

    def _stream(self) -> None:
        """Link worker tick: re-send the current setpoint at setpoint_hz."""
        now = time.monotonic()
        if now < self._next_stream:
            return
        self._next_stream = now + 1.0 / self.link_config.setpoint_hz
        with self._setpoint_lock:
            v, omega = self._setpoint
        self.link.try_send(self.setpoint_message(v, omega))

    def _on_lost(self, reason: str) -> None:
        with self._setpoint_lock:
            self._setpoint = (0.0, 0.0)
        self.link.try_send(self.setpoint_message(0.0, 0.0))

    def setpoint_message(self, v: float, omega: float):
        """SET_POSITION_TARGET_LOCAL_NED for forward speed `v` and yaw rate `omega` (z up)."""
        mav = common()
        return mav.MAVLink_set_position_target_local_ned_message(
            int(time.monotonic() * 1000) & 0xFFFFFFFF, self.link_config.target_system,
            self.link_config.target_component, mav.MAV_FRAME_BODY_NED, VELOCITY_YAW_RATE_MASK,
            0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -omega)
