"""Arm and gripper driver over the project MAVLink dialect (dialect/vigil_arm.xml)."""

from __future__ import annotations

import numpy as np

from ..config import ArmConfig, GripperConfig
from ..geometry import Pose
from ..interfaces import Arm, Clock
from ..kinematics import KinematicChain, robot_urdf
from ..types import GripperState
from .config import ArmLinkConfig
from .dialect import arm as arm_dialect
from .link import MavlinkLink


class MavlinkArm(Arm):
    """ARM_JOINT_TARGET / ARM_HALT / GRIPPER_COMMAND out, ARM_JOINT_STATE / GRIPPER_STATE in; kinematics from
    the robot URDF. On a lost link the driver sends a hold, the device holds by itself and the
    driver goes to FAULT until reconnect()."""

    def __init__(self, name: str, clock: Clock, config: ArmConfig, gripper: GripperConfig,
                 link: ArmLinkConfig, key: bytes | None = None, link_id: int = 0,
                 poll_period: float = 0.01) -> None:
        super().__init__(name, clock, config, gripper, poll_period)
        self.link_config = link
        self.link = MavlinkLink(name, link, arm_dialect(), "ARM_JOINT_STATE", key, link_id,
                                on_lost=self._on_lost)
        self.chain = KinematicChain.from_urdf(robot_urdf(), "base_link", "grasp_link")
        self._close_commanded = False

    def forward_kinematics(self, q: np.ndarray) -> Pose:
        return self.chain.forward(q)

    def inverse_kinematics(self, pose: Pose, seed: np.ndarray) -> np.ndarray:
        return self.chain.inverse(pose, seed, self.joint_limits, self.config.ik_tolerance)

    def _connect(self) -> None:
        self.link.open()
        self.link.latest("ARM_JOINT_STATE")
        self._close_commanded = bool(self.link.latest("GRIPPER_STATE").closed)

    def _disconnect(self) -> None:
        self.link.close()

    def _on_lost(self, reason: str) -> None:
        self._halt()
        self._link_lost(self.link.down_error())

    def _read_joints(self) -> np.ndarray:
        return np.asarray(self.link.latest("ARM_JOINT_STATE").position, dtype=np.float64)

    def _command_joints(self, q: np.ndarray) -> None:
        self.link.require_healthy()
        self.link.send(self._target(q))

    def _halt(self) -> None:
        """ARM_HALT: the device stops where it is; best effort, it also holds on link loss."""
        self.link.try_send(self.link.dialect.MAVLink_arm_halt_message(
            self.link_config.target_system, self.link_config.target_component))

    def _command_gripper(self, close: bool) -> None:
        self.link.require_healthy()
        self._close_commanded = close
        self.link.send(self.link.dialect.MAVLink_gripper_command_message(
            self.link_config.target_system, self.link_config.target_component, int(close)))

    def _gripper_settled(self) -> bool:
        state = self.link.latest("GRIPPER_STATE")
        return bool(state.closed) == self._close_commanded and not state.moving

    def _read_gripper(self) -> GripperState:
        state = self.link.latest("GRIPPER_STATE")
        return GripperState(float(state.opening), bool(state.closed), bool(state.holding))

    def _target(self, q: np.ndarray):
        return self.link.dialect.MAVLink_arm_joint_target_message(
            self.link_config.target_system, self.link_config.target_component,
            [float(v) for v in q], self.link_config.max_speed)
