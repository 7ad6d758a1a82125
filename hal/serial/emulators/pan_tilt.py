"""Kinematic pan-tilt unit behind the MAVLink gimbal protocol v2 (a gimbal device with a manager)."""

from __future__ import annotations

import math

from ...geometry import rpy_to_quat
from ..config import EmulatorConfig, PanTiltLinkConfig
from ..dialect import common
from .device import MavlinkDeviceEmulator
from .motion import Slew


class PanTiltEmulator(MavlinkDeviceEmulator):
    """GIMBAL_MANAGER_SET_PITCHYAW in (angles, or no angles and zero rates: stop), and
    GIMBAL_DEVICE_ATTITUDE_STATUS out; pan = -yaw, tilt = pitch."""

    mav_type = 26  # MAV_TYPE_GIMBAL

    def __init__(self, link: PanTiltLinkConfig, emulator: EmulatorConfig, key: bytes | None = None,
                 link_id: int = 0, name: str = "pan_tilt") -> None:
        super().__init__(name, link, common(), emulator, key, link_id)
        self.axes = Slew([0.0, 0.0], emulator.pan_tilt_speed)  # (pan, tilt) in rad

    def handle(self, kind: str, message, now: float) -> None:
        mav = common()
        if kind == "GIMBAL_MANAGER_SET_PITCHYAW":
            if math.isfinite(message.pitch) and math.isfinite(message.yaw):
                self.axes.target[:] = (-message.yaw, message.pitch)
            elif message.pitch_rate == 0.0 and message.yaw_rate == 0.0:
                self.halt("zero rates", now)  # rate control other than a stop is not emulated
        elif kind == "COMMAND_LONG":
            accepted = (message.command == mav.MAV_CMD_SET_MESSAGE_INTERVAL and message.param2 > 0
                        and int(message.param1) == mav.MAVLINK_MSG_ID_GIMBAL_DEVICE_ATTITUDE_STATUS)
            if accepted:
                self.telemetry_period = message.param2 / 1e6
            self.ack(message.command, mav.MAV_RESULT_ACCEPTED if accepted else mav.MAV_RESULT_DENIED)

    def halt(self, reason: str, now: float) -> None:
        self.axes.hold()

    def step(self, dt: float, now: float) -> None:
        self.axes.step(dt)

    def telemetry(self, now: float) -> list:
        mav = common()
        pan, tilt = self.axes.position
        q = rpy_to_quat(0.0, tilt, -pan)
        pan_rate, tilt_rate = self.axes.velocity
        return [mav.MAVLink_gimbal_device_attitude_status_message(
            self.link.system_id, self.link.component_id, int(now * 1000) & 0xFFFFFFFF,
            mav.GIMBAL_DEVICE_FLAGS_YAW_IN_VEHICLE_FRAME, [float(c) for c in q],
            0.0, tilt_rate, -pan_rate, 0)]
