"""Kinematic 6-DoF arm and gripper behind the project dialect (dialect/vigil_arm.xml)."""

from __future__ import annotations

from ..config import ArmLinkConfig, EmulatorConfig
from ..dialect import arm as arm_dialect
from .device import MavlinkDeviceEmulator
from .motion import Slew


class ArmEmulator(MavlinkDeviceEmulator):
    """ARM_JOINT_TARGET, ARM_HALT and GRIPPER_COMMAND in; ARM_JOINT_STATE and GRIPPER_STATE out.

    Kinematic fingers never hold anything; the SAPIEN-backed models report real grasps.
    """

    mav_type = 0  # MAV_TYPE_GENERIC

    def __init__(self, link: ArmLinkConfig, emulator: EmulatorConfig, home, key: bytes | None = None,
                 link_id: int = 0, name: str = "arm") -> None:
        super().__init__(name, link, arm_dialect(), emulator, key, link_id)
        self.default_speed = emulator.joint_speed
        self.joints = Slew(home, emulator.joint_speed)
        self.max_opening = emulator.max_opening
        self.fingers = Slew([emulator.max_opening], emulator.gripper_speed)
        self.closed = False

    def handle(self, kind: str, message, now: float) -> None:
        if kind == "ARM_JOINT_TARGET":
            self.joints.speed = message.max_speed if message.max_speed > 0 else self.default_speed
            self.joints.target[:] = message.position
        elif kind == "ARM_HALT":
            self.halt("halt command", now)
        elif kind == "GRIPPER_COMMAND":
            self.closed = bool(message.close)
            self.fingers.target[:] = 0.0 if self.closed else self.max_opening

    def halt(self, reason: str, now: float) -> None:
        self.joints.hold()
        self.fingers.hold()

    def step(self, dt: float, now: float) -> None:
        self.joints.step(dt)
        self.fingers.step(dt)

    def telemetry(self, now: float) -> list:
        mav = self.dialect
        stamp = int(now * 1e6)
        return [mav.MAVLink_arm_joint_state_message(stamp, list(self.joints.position),
                                                    list(self.joints.velocity)),
                mav.MAVLink_gripper_state_message(stamp, float(self.fingers.position[0]),
                                                  int(self.closed), int(self.fingers.holding),
                                                  int(self.fingers.moving))]
