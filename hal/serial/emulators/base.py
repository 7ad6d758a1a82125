"""Kinematic differential base behind a MAVLink 2 autopilot interface."""

from __future__ import annotations

import math

from ...geometry import rpy_to_quat
from ..config import BaseLinkConfig, EmulatorConfig
from ..dialect import common
from .device import MavlinkDeviceEmulator
from .motion import Unicycle

UNKNOWN_COVARIANCE = [math.nan] + [0.0] * 20


class BaseEmulator(MavlinkDeviceEmulator):
    """Body-frame velocity setpoints drive a `Unicycle` (in `self.body`) whose watchdog stops it
    `command_timeout` after the last accepted setpoint; ODOMETRY out; arm/disarm with COMMAND_ACK."""

    mav_type = 10  # MAV_TYPE_GROUND_ROVER

    def __init__(self, link: BaseLinkConfig, emulator: EmulatorConfig, key: bytes | None = None,
                 link_id: int = 0, name: str = "base") -> None:
        super().__init__(name, link, common(), emulator, key, link_id)
        self.body = Unicycle(link.command_timeout)
        self.armed = False

    def base_mode(self) -> int:
        return 128 if self.armed else 0  # MAV_MODE_FLAG_SAFETY_ARMED

    def handle(self, kind: str, message, now: float) -> None:
        if kind == "SET_POSITION_TARGET_LOCAL_NED":
            if self.armed and message.coordinate_frame == common().MAV_FRAME_BODY_NED:
                # Body NED: x forward, y right, yaw rate clockwise seen from above.
                self.body.command(float(message.vx), -float(message.yaw_rate), now)
        elif kind == "COMMAND_LONG":
            self._command(message, now)

    def _command(self, message, now: float) -> None:
        mav = common()
        if message.command == mav.MAV_CMD_COMPONENT_ARM_DISARM:
            self.armed = message.param1 >= 0.5
            if not self.armed:
                self.body.set_motion(0.0, 0.0, now, "disarmed")
            self.ack(message.command, mav.MAV_RESULT_ACCEPTED)
        elif message.command == mav.MAV_CMD_SET_MESSAGE_INTERVAL:
            if int(message.param1) == mav.MAVLINK_MSG_ID_ODOMETRY and message.param2 > 0:
                self.telemetry_period = message.param2 / 1e6
                self.ack(message.command, mav.MAV_RESULT_ACCEPTED)
            else:
                self.ack(message.command, mav.MAV_RESULT_DENIED)
        else:
            self.ack(message.command, mav.MAV_RESULT_UNSUPPORTED)

    def halt(self, reason: str, now: float) -> None:
        self.body.set_motion(0.0, 0.0, now, reason)

    def deadline(self) -> float:
        return self.body.deadline()

    def step(self, dt: float, now: float) -> None:
        self.body.step(dt, now)

    def telemetry(self, now: float) -> list:
        mav = common()
        b = self.body
        q = rpy_to_quat(0.0, 0.0, -b.yaw)  # NED heading
        return [mav.MAVLink_odometry_message(
            int(now * 1e6), mav.MAV_FRAME_LOCAL_NED, mav.MAV_FRAME_BODY_FRD,
            b.x, -b.y, 0.0, [float(c) for c in q], b.v, 0.0, 0.0, 0.0, 0.0, -b.omega,
            UNKNOWN_COVARIANCE, UNKNOWN_COVARIANCE)]
