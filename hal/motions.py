"""Arm motions composed from the `Arm` interface alone, so they run on every backend."""

from __future__ import annotations

import numpy as np

from .geometry import Pose, matrix_to_quat
from .interfaces import Robot
from .types import GripperState


def top_down_grasp_pose(centre: np.ndarray, bottom: float, top: float, closing: np.ndarray) -> Pose:
    """World pose of the grasp centre for a vertical grasp of an object standing between
    `bottom` and `top` (m), the fingers closing along the horizontal direction `closing`."""
    closing = np.array([closing[0], closing[1], 0.0], dtype=np.float64)
    closing /= np.linalg.norm(closing)
    down = np.array([0.0, 0.0, -1.0])
    height = top - bottom
    position = np.array([centre[0], centre[1], bottom + max(height - 0.04, height / 2)])
    rotation = np.column_stack([np.cross(closing, down), closing, down])
    return _grasp_frame(rotation, position)


def side_grasp_pose(centre: np.ndarray, height: float, toward: np.ndarray) -> Pose:
    """World pose of the grasp centre for a horizontal grasp at `height` (m) of an object
    standing at `centre`, the hand approaching along the horizontal direction `toward`."""
    approach = np.array([toward[0], toward[1], 0.0], dtype=np.float64)
    approach /= np.linalg.norm(approach)
    closing = np.cross([0.0, 0.0, 1.0], approach)
    rotation = np.column_stack([np.cross(closing, approach), closing, approach])
    position = np.array([centre[0], centre[1], height])
    return _grasp_frame(rotation, position)


def pitched_grasp_pose(centre: np.ndarray, toward: np.ndarray, along: np.ndarray, pitch: float) -> Pose:
    """World pose of the grasp centre at `centre` for a hand coming along the horizontal
    direction `toward`, pitched down by `pitch` (rad), closing across the horizontal axis
    `along` of a lying object."""
    approach = np.r_[np.asarray(toward[:2], dtype=np.float64) * np.cos(pitch), -np.sin(pitch)]
    closing = np.cross(np.r_[along[:2], 0.0], approach)
    closing /= np.linalg.norm(closing)
    return _grasp_frame(np.column_stack([np.cross(closing, approach), closing, approach]), np.asarray(centre))


def _grasp_frame(rotation: np.ndarray, position: np.ndarray) -> Pose:
    """The grasp frame with axes (columns of `rotation`) x, the closing axis y and the
    approach axis z, at `position`."""
    return Pose(position, matrix_to_quat(rotation))


def offset_along_world_z(pose: Pose, dz: float, base_pose: Pose) -> Pose:
    """`pose` (base frame) shifted `dz` metres along the world's vertical."""
    up_in_base = base_pose.rotation.T @ np.array([0.0, 0.0, 1.0])
    return Pose(pose.position + dz * up_in_base, pose.quaternion)


def pick_from_above(robot: Robot, grasp: Pose, base_pose: Pose, approach: float = 0.10,
                    lift: float = 0.10) -> GripperState:
    """Open, come down on `grasp` (base frame) from `approach` above, close, lift by `lift`."""
    robot.arm.open_gripper()
    robot.arm.move_to_pose(offset_along_world_z(grasp, approach, base_pose))
    robot.arm.move_to_pose(grasp)
    state = robot.arm.close_gripper()
    robot.arm.move_to_pose(offset_along_world_z(grasp, lift, base_pose))
    return state


def look_at(robot: Robot, point: np.ndarray, iterations: int = 3, tolerance: float = 0.01) -> None:
    """Point the camera's optical axis at `point` (world frame), from the camera's own pose
    in each frame: a few corrections converge, whatever the head's geometry. Angles are
    clipped to the pan-tilt's limits."""
    (pan_low, pan_high), (tilt_low, tilt_high) = robot.pan_tilt.pan_limits, robot.pan_tilt.tilt_limits
    for _ in range(iterations):
        x, y, z = robot.camera.read().pose.inverse().apply(np.asarray(point, dtype=np.float64))
        d_pan = -float(np.arctan2(x, z))  # optical x points right; positive pan turns left
        d_tilt = -float(np.arctan2(y, np.hypot(x, z)))  # optical y points down; positive tilt looks up
        if abs(d_pan) < tolerance and abs(d_tilt) < tolerance:
            return
        pan, tilt = robot.pan_tilt.angles()
        robot.pan_tilt.set_angles(
            float(np.clip(pan + d_pan, pan_low, pan_high)), float(np.clip(tilt + d_tilt, tilt_low, tilt_high))
        )
