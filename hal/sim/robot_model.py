"""The simulated robot articulation: joint groups, drives and the arm's kinematics."""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources

import numpy as np
import sapien

from ..config import RobotConfig
from ..errors import UnreachablePoseError
from ..geometry import Pose
from ..kinematics import ARM_JOINTS, FINGER_JOINTS

BASE_JOINTS = ("base_x", "base_y", "base_yaw")
HEAD_JOINTS = ("pan_joint", "tilt_joint")
ROBOT_COLLISION_BIT = 1 << 0  # shapes sharing this bit in group 2 never collide with each other


@dataclass(frozen=True)
class DriveGains:
    stiffness: float
    damping: float
    force_limit: float


BASE_GAINS = DriveGains(0.0, 4000.0, 1e6)  # damping high enough that arm motions barely turn the base
ARM_GAINS = DriveGains(2000.0, 120.0, 1e4)
FINGER_GAINS = DriveGains(500.0, 40.0, 200.0)
HEAD_GAINS = DriveGains(800.0, 60.0, 1e3)


def to_sapien(pose: Pose) -> sapien.Pose:
    return sapien.Pose(pose.position.astype(np.float32), pose.quaternion.astype(np.float32))


def from_sapien(pose: sapien.Pose) -> Pose:
    return Pose(np.asarray(pose.p, dtype=np.float64), np.asarray(pose.q, dtype=np.float64))


class RobotModel:
    """Loads the URDF and maps joint groups to indices of the articulation's qpos."""

    def __init__(self, scene: sapien.Scene, config: RobotConfig) -> None:
        loader = scene.create_urdf_loader()
        loader.fix_root_link = True
        urdf = resources.files("vigil.hal.sim").joinpath("assets/vigil_robot.urdf")
        self.articulation = loader.load(str(urdf))
        self.articulation.set_name("robot")
        joints = {j.name: j for j in self.articulation.get_active_joints()}
        self._index = {name: i for i, name in enumerate(joints)}
        self.joints = joints
        self.links = {link.name: link for link in self.articulation.get_links()}
        self._grasp_link_index = self.articulation.get_links().index(self.links["grasp_link"])
        self._pinocchio = self.articulation.create_pinocchio_model()
        self._arm_mask = np.array([name in ARM_JOINTS for name in joints], dtype=np.int32)
        self._configure(config)

    def _configure(self, config: RobotConfig) -> None:
        for link in self.articulation.get_links():
            link.disable_gravity = True  # position-driven joints hold their targets exactly
            for shape in link.collision_shapes:
                groups = shape.get_collision_groups()
                shape.set_collision_groups([groups[0], groups[1], ROBOT_COLLISION_BIT, groups[3]])
        for name, (low, high) in zip(ARM_JOINTS, config.arm.joint_limits, strict=True):
            self.joints[name].set_limits([[low, high]])
        pan, tilt = np.deg2rad(config.pan_tilt.pan_limits_deg), np.deg2rad(config.pan_tilt.tilt_limits_deg)
        self.joints["pan_joint"].set_limits([list(pan)])
        self.joints["tilt_joint"].set_limits([list(tilt)])
        opening = config.gripper.max_opening / 2
        for name in FINGER_JOINTS:
            self.joints[name].set_limits([[0.0, opening]])
        for names, gains in (
            (BASE_JOINTS, BASE_GAINS),
            (ARM_JOINTS, ARM_GAINS),
            (FINGER_JOINTS, FINGER_GAINS),
            (HEAD_JOINTS, HEAD_GAINS),
        ):
            for name in names:
                self.joints[name].set_drive_properties(
                    gains.stiffness, gains.damping, gains.force_limit, "acceleration"
                )

    def indices(self, names: tuple[str, ...]) -> np.ndarray:
        return np.array([self._index[n] for n in names])

    def qpos(self, names: tuple[str, ...]) -> np.ndarray:
        return np.asarray(self.articulation.get_qpos(), dtype=np.float64)[self.indices(names)]

    def qvel(self, names: tuple[str, ...]) -> np.ndarray:
        return np.asarray(self.articulation.get_qvel(), dtype=np.float64)[self.indices(names)]

    def set_targets(self, names: tuple[str, ...], values) -> None:
        for name, value in zip(names, values, strict=True):
            self.joints[name].set_drive_target(float(value))

    def set_velocity_targets(self, names: tuple[str, ...], values) -> None:
        for name, value in zip(names, values, strict=True):
            self.joints[name].set_drive_velocity_target(float(value))

    def teleport(self, names: tuple[str, ...], values) -> None:
        """Set joint positions directly (resets only), zeroing velocities, and hold them."""
        qpos = np.asarray(self.articulation.get_qpos(), dtype=np.float32)
        qpos[self.indices(names)] = values
        self.articulation.set_qpos(qpos)
        self.articulation.set_qvel(np.zeros_like(qpos))
        if names != BASE_JOINTS:
            self.set_targets(names, values)

    def _arm_qpos(self, q_arm: np.ndarray) -> np.ndarray:
        """Full model qpos with the base at the origin, so link poses are in the base frame."""
        full = np.zeros(len(self._index))
        full[self.indices(ARM_JOINTS)] = q_arm
        return full

    def forward_kinematics(self, q_arm: np.ndarray) -> Pose:
        self._pinocchio.compute_forward_kinematics(self._arm_qpos(q_arm))
        return from_sapien(self._pinocchio.get_link_pose(self._grasp_link_index))

    def inverse_kinematics(
        self, target: Pose, seed: np.ndarray, limits: np.ndarray, tolerance: float
    ) -> np.ndarray:
        """Damped least squares from `seed`, then from a few restarts; base frame targets."""
        rng = np.random.default_rng(0)
        seeds = [seed] + [rng.uniform(limits[:, 0], limits[:, 1]) for _ in range(6)]
        best_error = np.inf
        for start in seeds:
            qpos, _, _ = self._pinocchio.compute_inverse_kinematics(
                self._grasp_link_index,
                to_sapien(target),
                initial_qpos=self._arm_qpos(start),
                active_qmask=self._arm_mask,
                eps=1e-5,
                max_iterations=300,
            )
            q_arm = np.asarray(qpos, dtype=np.float64)[self.indices(ARM_JOINTS)]
            q_arm = (q_arm + np.pi) % (2 * np.pi) - np.pi
            if np.any(q_arm < limits[:, 0]) or np.any(q_arm > limits[:, 1]):
                continue
            reached = self.forward_kinematics(q_arm)
            position_error, angle_error = reached.distance_to(target)
            error = position_error + 0.1 * angle_error
            if position_error < tolerance and angle_error < 0.02:
                return q_arm
            best_error = min(best_error, error)
        raise UnreachablePoseError(
            "arm",
            f"no joint solution within limits reaches position {np.round(target.position, 3)} "
            f"(best residual {best_error:.3f})",
        )
