"""Arm motion in the world frame: the grasp centre moved, slid along straight lines and checked
for reach, with the base's odometry under it; raising, lowering, opening and closing the hand."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from vigil.config import check
from vigil.hal import HardwareError, Pose
from vigil.hal.errors import BlockedError, DeviceLostError, DeviceTimeoutError, UnreachablePoseError
from vigil.hal.geometry import slerp

from .scene import Scene

HALF_TURN = Pose.from_xyz_rpy((0.0, 0.0, 0.0), (0.0, 0.0, np.pi))  # about the hand's approach axis


@dataclass(frozen=True)
class ArmMotionConfig:
    carry_position: tuple[float, float, float] = (0.35, 0.0, 1.0)  # m, base frame: a raised holding hand
    carry_tolerance: float = 0.05  # m from carry_position within which a holding arm counts as raised
    carry_joint_tolerance: float = 0.05  # rad from carry_joints within which an empty arm counts as raised
    carry_joints: tuple[float, ...] = (0.0, -0.2, 1.6, 0.0, 1.2, 0.0)  # raised empty arm; reach checks' seed
    reach_tolerance: float = 0.01  # m between the grasp centre and its world target
    reach_corrections: int = 4  # re-commands when the base moved under the arm
    slide_step: float = 0.03  # m between the waypoints of a straight-line hand motion
    # rad; a shoulder or elbow joint turning further than this between two waypoints of a
    # straight-line motion means the arm would swing round into another posture (sweeping
    # whatever is near, a toolbox's open lid): lowering into a container stops there, planning
    # counts the line out of reach (the wrist's joints may turn far near its singularity,
    # moving the hand little)
    slide_joint_jump: float = 1.0
    blocked_back_off: float = 0.3  # m the base backs off when something blocks the arm, before trying again
    open_fraction: float = 0.8  # of the gripper's opening above which the hand counts as open

    def __post_init__(self) -> None:
        check(len(self.carry_joints) == 6, "carry_joints: need 6 values")


class ArmMotion:
    """The arm's motions for every skill, in the world frame over the base's odometry."""

    def __init__(self, scene: Scene, config: ArmMotionConfig) -> None:
        self.scene, self.config = scene, config
        self.robot = scene.robot

    def current_grasp(self) -> Pose:
        return self.scene.base_pose() @ self.robot.arm.end_effector_pose()

    def raised_grasp(self) -> Pose:
        """The grasp centre's world pose with the arm raised (`carry_joints`)."""
        base = self.scene.base_pose()
        return base @ self.robot.arm.forward_kinematics(np.asarray(self.config.carry_joints))

    def is_raised(self, holding: bool) -> bool:
        """An empty arm in the raised joint pose, or a holding hand up at the carry position."""
        c = self.config
        if holding:
            hand = self.robot.arm.end_effector_pose().position
            return bool(np.linalg.norm(hand - np.asarray(c.carry_position)) < c.carry_tolerance)
        joints = self.robot.arm.joint_positions()
        return bool(np.max(np.abs(joints - np.asarray(c.carry_joints))) < c.carry_joint_tolerance)

    def move_grasp_to(self, world_pose: Pose, max_jump: float | None = None) -> None:
        """Move the grasp centre to `world_pose`, correcting for the base turning under the
        arm's motion (closed on odometry); refused when the shoulder or elbow would turn more
        than `max_jump`."""
        for _ in range(self.config.reach_corrections + 1):
            q = self._nearest_solution(self.scene.base_pose().inverse() @ world_pose)
            if max_jump is not None:
                jump = _posture_change(q, self.robot.arm.joint_positions())
                if jump > max_jump:
                    raise UnreachablePoseError("arm", f"following the line would swing the arm by "
                                                      f"{jump:.1f} rad")
            try:
                self.robot.arm.move_joints(q)
            except DeviceTimeoutError:
                # within reach_tolerance it has arrived, held back only by what it touches (the
                # palm pressing on what it comes to grasp); further off it is blocked
                if self._grasp_error(world_pose) >= self.config.reach_tolerance:
                    raise
                return
            if self._grasp_error(world_pose) < self.config.reach_tolerance:
                return

    def slide_to(self, world_pose: Pose, max_jump: float | None = None, turn: bool = False) -> None:
        """Move the grasp centre to `world_pose` along a straight line (short joint moves), so
        the hand does not swing through what it is about to grasp or release; with `max_jump`,
        refused where the shoulder or elbow would turn further than that for one waypoint; with
        `turn`, the hand turns on the way from how it is held now."""
        for pose in self._waypoints(self.current_grasp(), world_pose, turn):
            self.move_grasp_to(pose, max_jump)

    def reachable(self, world_pose: Pose) -> bool:
        return self.reachable_line(world_pose, world_pose)

    def reachable_line(self, start: Pose, end: Pose, turn: bool = False) -> bool:
        """The arm can slide the grasp centre from `start` to `end` (world poses, `end`'s
        orientation or, with `turn`, turning from `start`'s), each waypoint solved from the
        last, the first from the raised pose, without swinging round into another posture."""
        base = self.scene.base_pose().inverse()
        seed, first = np.asarray(self.config.carry_joints), True
        for pose in self._waypoints(start, end, turn):
            try:
                q = self.robot.arm.inverse_kinematics(base @ pose, seed)
            except UnreachablePoseError:
                return False
            if not first and _posture_change(q, seed) > self.config.slide_joint_jump:
                return False
            seed, first = q, False
        return True

    def rise(self) -> None:
        """Raise the arm: an empty hand to the raised joint pose (elbow up, clear of the
        workspace); a holding hand up in front of the camera."""
        self.backing_off_if_blocked(self._raise)

    def backing_off_if_blocked(self, motion: Callable[[], None]) -> None:
        """Run an arm motion; when something (a person beside the robot) blocks the arm, back
        the base off `blocked_back_off` and run it once more. Any other failure (a lost device
        above all) is raised as it is: the base does not move."""
        try:
            motion()
        except BlockedError:
            self.scene.navigator.back_off(self.config.blocked_back_off)
            motion()

    def lower(self) -> None:
        self.robot.arm.move_joints(self.robot.arm.config.home)

    def open_hand(self) -> None:
        self.robot.arm.open_gripper()

    def close_hand(self) -> None:
        self.robot.arm.close_gripper()

    def release(self) -> None:
        """Open the hand; fingers that something stops short of fully open have still let go."""
        try:
            self.robot.arm.open_gripper()
        except DeviceTimeoutError:
            if self.robot.arm.gripper_state().holding:
                raise

    def retreat(self, pose: Pose) -> None:
        """Open the hand and draw it back to `pose`, as far as the arm gets."""
        self.robot.arm.open_gripper()
        try:
            self.slide_to(pose)
        except DeviceLostError:  # a device is gone: nothing to retry
            raise
        except HardwareError:
            self.lower()

    def _raise(self) -> None:
        if not self.robot.arm.gripper_state().holding:
            self.robot.arm.move_joints(self.config.carry_joints)
            return
        self.move_grasp_to(self.scene.base_pose() @ self._carry_pose())

    def _carry_pose(self) -> Pose:
        """The carry position (base frame), the hand turned about the vertical to point
        forward: what it holds stays as upright as it was."""
        hand = self.robot.arm.end_effector_pose()
        ahead = hand.rotation[:2, 2]
        turn = -float(np.arctan2(ahead[1], ahead[0])) if np.linalg.norm(ahead) > 0.3 else 0.0
        about_vertical = Pose.from_xyz_rpy(self.config.carry_position, (0.0, 0.0, turn))
        return about_vertical @ Pose(np.zeros(3), hand.quaternion)

    def _grasp_error(self, world_pose: Pose) -> float:
        """How far (m) the grasp centre is from `world_pose`'s position."""
        return float(np.linalg.norm(self.current_grasp().position - world_pose.position))

    def _nearest_solution(self, pose: Pose) -> np.ndarray:
        """Joints for `pose` (base frame) or, for an empty hand, for its twin turned half a turn
        about the approach axis (the two-finger hand is symmetric, what it holds is not),
        whichever is nearer the arm's joints now: a flipped wrist would sweep the hand through
        the workspace."""
        now = self.robot.arm.joint_positions()
        twins = (pose,) if self.robot.arm.gripper_state().holding else (pose, pose @ HALF_TURN)
        solutions = []
        for twin in twins:
            try:
                solutions.append(self.robot.arm.inverse_kinematics(twin, now))
            except UnreachablePoseError as exc:
                error = exc
        if not solutions:
            raise error
        return min(solutions, key=lambda q: float(np.max(np.abs(q - now))))

    def _waypoints(self, start: Pose, end: Pose, turn: bool = False) -> list[Pose]:
        """Poses `slide_step` apart on the straight line from `start` (excluded unless it is
        `end`) to `end`, in `end`'s orientation or, with `turn`, turning from `start`'s to it."""
        steps = max(1, int(np.ceil(np.linalg.norm(end.position - start.position) / self.config.slide_step)))
        fractions = np.linspace(0.0, 1.0, steps + 1)[1:]
        return [Pose(start.position + f * (end.position - start.position),
                     slerp(start.quaternion, end.quaternion, f) if turn else end.quaternion)
                for f in fractions]


def _posture_change(q: np.ndarray, now: np.ndarray) -> float:
    """How far (rad) the shoulder's and elbow's joints, which place the wrist, turn from `now` to `q`."""
    return float(np.max(np.abs(np.asarray(q)[:3] - np.asarray(now)[:3])))
