"""Serial kinematic chains read from the robot URDF, in numpy: forward kinematics, Jacobians and
damped-least-squares inverse kinematics. For backends that have no physics engine to ask."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from .errors import UnreachablePoseError
from .geometry import Pose

MOVING = ("revolute", "continuous", "prismatic")
ARM_JOINTS = tuple(f"arm_joint_{i}" for i in range(1, 7))
FINGER_JOINTS = ("finger_left_joint", "finger_right_joint")  # each at half the gripper's opening
# Optical frame (x right, y down, z forward) from a camera link (x forward, y left, z up).
OPTICAL_FROM_CAMERA = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def robot_urdf() -> Path:
    """The robot description every backend shares (kept with the simulation assets)."""
    return Path(str(resources.files("vigil.hal.sim").joinpath("assets/vigil_robot.urdf")))


def urdf_origin(node: ET.Element) -> Pose:
    """The pose a URDF joint or visual's `<origin>` gives (identity without one)."""
    origin = node.find("origin")
    if origin is None:
        return Pose()
    return Pose.from_xyz_rpy([float(v) for v in origin.get("xyz", "0 0 0").split()],
                             [float(v) for v in origin.get("rpy", "0 0 0").split()])


@dataclass(frozen=True)
class ChainJoint:
    name: str
    kind: str  # revolute, continuous, prismatic or fixed
    origin: np.ndarray  # 4x4 parent -> joint frame at q = 0
    axis: np.ndarray  # unit axis in the joint frame


def _axis_transform(axis: np.ndarray, kind: str, q: float) -> np.ndarray:
    out = np.eye(4)
    if kind == "prismatic":
        out[:3, 3] = axis * q
    elif kind != "fixed":
        x, y, z = axis
        k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
        out[:3, :3] = np.eye(3) + np.sin(q) * k + (1 - np.cos(q)) * (k @ k)
    return out


def rotation_error(current: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Rotation vector (axis * angle) that turns `current` into `target` (3x3 matrices)."""
    r = target @ current.T
    angle = np.arccos(np.clip((np.trace(r) - 1) / 2, -1.0, 1.0))
    vee = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    if angle < 1e-9:
        return 0.5 * vee
    return angle / (2 * np.sin(angle)) * vee if np.sin(angle) > 1e-6 else angle * _pi_axis(r)


def _pi_axis(r: np.ndarray) -> np.ndarray:
    axis = np.sqrt(np.maximum((np.diag(r) + 1) / 2, 0.0))
    i = int(np.argmax(axis))
    axis = r[:, i] / (2 * axis[i]) if axis[i] > 0 else axis
    axis[i] = np.sqrt(max((r[i, i] + 1) / 2, 0.0))
    return axis / np.linalg.norm(axis)


class KinematicChain:
    """The joints from a root link to a tip link; `q` holds the moving joints' values in order."""

    def __init__(self, joints: list[ChainJoint]) -> None:
        self.joints = joints
        self.names = tuple(j.name for j in joints if j.kind in MOVING)

    @classmethod
    def from_urdf(cls, urdf: str | Path, root: str, tip: str) -> KinematicChain:
        by_child = {}
        for joint in ET.parse(urdf).getroot().iter("joint"):
            axis_node = joint.find("axis")
            axis = np.array([float(v) for v in (axis_node.get("xyz") if axis_node is not None
                                                else "1 0 0").split()])
            by_child[joint.find("child").get("link")] = (
                joint.find("parent").get("link"),
                ChainJoint(joint.get("name"), joint.get("type"), urdf_origin(joint).matrix(),
                           axis / np.linalg.norm(axis)))
        chain, link = [], tip
        while link != root:
            if link not in by_child:
                raise ValueError(f"{urdf}: no joint chain from link {root!r} to link {tip!r}")
            link, joint = by_child[link]
            chain.append(joint)
        return cls(chain[::-1])

    def frames(self, q) -> tuple[list[np.ndarray], np.ndarray]:
        """World-of-root transforms of every moving joint's frame, and of the tip."""
        values = iter(np.asarray(q, dtype=np.float64).reshape(-1))
        transform, moving = np.eye(4), []
        for joint in self.joints:
            transform = transform @ joint.origin
            if joint.kind in MOVING:
                moving.append(transform)
                transform = transform @ _axis_transform(joint.axis, joint.kind, next(values))
        return moving, transform

    def forward(self, q) -> Pose:
        return Pose.from_matrix(self.frames(q)[1])

    def jacobian(self, q) -> np.ndarray:
        """(6, n) geometric Jacobian of the tip: linear rows first, then angular, in the root frame."""
        moving, tip = self.frames(q)
        columns = []
        for joint_frame, joint in zip(moving, (j for j in self.joints if j.kind in MOVING), strict=True):
            axis = joint_frame[:3, :3] @ joint.axis
            if joint.kind == "prismatic":
                columns.append(np.concatenate([axis, np.zeros(3)]))
            else:
                columns.append(np.concatenate([np.cross(axis, tip[:3, 3] - joint_frame[:3, 3]), axis]))
        return np.stack(columns, axis=1)

    def inverse(self, target: Pose, seed, limits: np.ndarray, tolerance: float,
                angle_tolerance: float = 0.02, restarts: int = 6, iterations: int = 200,
                damping: float = 0.05) -> np.ndarray:
        """Joint values within `limits` ((n, 2)) that reach `target`, from `seed` then random restarts."""
        rng = np.random.default_rng(0)
        goal = target.matrix()
        best = np.inf
        for start in [np.asarray(seed, dtype=np.float64)] + [
                rng.uniform(limits[:, 0], limits[:, 1]) for _ in range(restarts)]:
            q = np.clip(start, limits[:, 0], limits[:, 1])
            for _ in range(iterations):
                tip = self.frames(q)[1]
                error = np.concatenate([goal[:3, 3] - tip[:3, 3], rotation_error(tip[:3, :3], goal[:3, :3])])
                position_error, angle_error = np.linalg.norm(error[:3]), np.linalg.norm(error[3:])
                if position_error < tolerance and angle_error < angle_tolerance:
                    return q
                j = self.jacobian(q)
                step = j.T @ np.linalg.solve(j @ j.T + damping ** 2 * np.eye(6), error)
                q = np.clip(q + step, limits[:, 0], limits[:, 1])
            best = min(best, position_error + 0.1 * angle_error)
        raise UnreachablePoseError(
            "arm", f"no joint solution within limits reaches position {np.round(target.position, 3)} "
            f"(best residual {best:.3f})")
