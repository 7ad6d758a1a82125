"""Kinematic differential base behind a MAVLink 2 autopilot interface."""

from __future__ import annotations

import math

from ...geometry import rpy_to_quat, wrap_angle
from ..config import BaseLinkConfig, EmulatorConfig
from ..dialect import common
from .device import MavlinkDeviceEmulator

UNKNOWN_COVARIANCE = [math.nan] + [0.0] * 20


class BaseEmulator(MavlinkDeviceEmulator):
    """Unicycle kinematics; a setpoint watchdog stops the base `command_timeout` after the last
    accepted setpoint. `stopped_at` is when it last came to rest, `stop_reason` why."""

    mav_type = 10  # MAV_TYPE_GROUND_ROVER

    def __init__(self, link: BaseLinkConfig, emulator: EmulatorConfig, key: bytes | None = None,
                 link_id: int = 0, name: str = "base") -> None:
        super().__init__(name, link, common(), emulator, key, link_id)
        self.command_timeout = link.command_timeout
        self.x = self.y = self.yaw = 0.0  # odometry frame: x forward, y left, yaw counter-clockwise
        self.v = self.omega = 0.0
        self.armed = False
        self.setpoints = 0  # setpoints accepted
        self.last_setpoint_at = 0.0
        self.stopped_at: float | None = None
        self.stop_reason = "never moved"

    @property
    def moving(self) -> bool:
        return self.v != 0.0 or self.omega != 0.0

    def base_mode(self) -> int:
        return 128 if self.armed else 0  # MAV_MODE_FLAG_SAFETY_ARMED

    def handle(self, kind: str, message, now: float) -> None:
        if kind == "SET_POSITION_TARGET_LOCAL_NED":
            self._setpoint(message, now)
        elif kind == "COMMAND_LONG":
            self._command(message, now)

    def _setpoint(self, message, now: float) -> None:
        if not self.armed or message.coordinate_frame != common().MAV_FRAME_BODY_NED:
            return
        self.setpoints += 1
        self.last_setpoint_at = now
        # Body NED: x forward, y right, yaw rate clockwise seen from above.
        self._set_motion(float(message.vx), -float(message.yaw_rate), now, "zero setpoint")

    def _set_motion(self, v: float, omega: float, now: float, reason: str) -> None:
        was_moving = self.moving
        self.v, self.omega = v, omega
        if was_moving and not self.moving:
            self.stopped_at, self.stop_reason = now, reason

    def _command(self, message, now: float) -> None:
        mav = common()
        if message.command == mav.MAV_CMD_COMPONENT_ARM_DISARM:
            self.armed = message.param1 >= 0.5
            if not self.armed:
                self._set_motion(0.0, 0.0, now, "disarmed")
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
        self._set_motion(0.0, 0.0, now, reason)

    def deadline(self) -> float:
        return self.last_setpoint_at + self.command_timeout if self.moving else float("inf")

    def step(self, dt: float, now: float) -> None:
        if self.moving and now >= self.deadline():
            self.halt(f"no setpoint for {self.command_timeout:.2f} s (watchdog)", now)
        self.x += self.v * math.cos(self.yaw) * dt
        self.y += self.v * math.sin(self.yaw) * dt
        self.yaw = wrap_angle(self.yaw + self.omega * dt)

    def telemetry(self, now: float) -> list:
        mav = common()
        q = rpy_to_quat(0.0, 0.0, -self.yaw)  # NED heading
        return [mav.MAVLink_odometry_message(
            int(now * 1e6), mav.MAV_FRAME_LOCAL_NED, mav.MAV_FRAME_BODY_FRD,
            self.x, -self.y, 0.0, [float(c) for c in q], self.v, 0.0, 0.0, 0.0, 0.0, -self.omega,
            UNKNOWN_COVARIANCE, UNKNOWN_COVARIANCE)]
