"""Simulated arm: position-driven joints, Pinocchio kinematics, grasp-constraint gripper (which
also holds the toolbox lid's handle)."""

from __future__ import annotations

import numpy as np

from ..config import ArmConfig, GripperConfig
from ..geometry import Pose
from ..interfaces import Arm, Clock
from ..kinematics import ARM_JOINTS, FINGER_JOINTS
from ..types import GripperState
from .world import SimWorld

FINGER_SETTLED = 0.002  # m/s; finger speed below which the gripper counts as settled


class SimArm(Arm):
    def __init__(
        self, world: SimWorld, clock: Clock, config: ArmConfig, gripper: GripperConfig, poll_period: float
    ) -> None:
        super().__init__("arm", clock, config, gripper, poll_period)
        self.world = world
        self._closed = False

    def _connect(self) -> None:
        self._command_joints(self._read_joints())

    def _disconnect(self) -> None:
        """The simulated arm keeps holding its last target."""

    def forward_kinematics(self, q: np.ndarray) -> Pose:
        return self.world.robot.forward_kinematics(np.asarray(q, dtype=np.float64))

    def inverse_kinematics(self, pose: Pose, seed: np.ndarray) -> np.ndarray:
        return self.world.robot.inverse_kinematics(pose, seed, self.joint_limits, self.config.ik_tolerance)

    def _read_joints(self) -> np.ndarray:
        return self.world.robot.qpos(ARM_JOINTS)

    def _command_joints(self, q: np.ndarray) -> None:
        self.world.robot.set_targets(ARM_JOINTS, q)

    def _command_gripper(self, close: bool) -> None:
        self._closed = close
        half_opening = self.gripper_config.max_opening / 2
        if not close:
            self.world.release_grasp()
            self.world.robot.set_targets(FINGER_JOINTS, (half_opening, half_opening))
            return
        if self.world.grasp.held is not None or self.world.lid.held:
            return
        frame = self.world.grasp_frame()
        found = self.world.grasp.candidate(frame, self.world.active_movables(), self._opening())
        handle = self.world.lid.width_between(frame, self._opening()) if found is None else None
        width = 0.0
        if found is not None:
            obj, width = found
            self.world.grasp.attach(obj, frame)
        elif handle is not None:
            width = handle
            self.world.lid.grip(frame)
        self.world.robot.set_targets(FINGER_JOINTS, (width / 2, width / 2))

    def _opening(self) -> float:
        return float(np.sum(self.world.robot.qpos(FINGER_JOINTS)))

    def _gripper_settled(self) -> bool:
        targets = np.array([self.world.robot.joints[n].get_drive_target()[0] for n in FINGER_JOINTS])
        error = np.abs(self.world.robot.qpos(FINGER_JOINTS) - targets)
        still = np.abs(self.world.robot.qvel(FINGER_JOINTS)) < FINGER_SETTLED
        return bool(np.all(error < 0.002) and np.all(still))

    def _read_gripper(self) -> GripperState:
        holding = self.world.grasp.held is not None or self.world.lid.held
        return GripperState(self._opening(), self._closed, holding)
