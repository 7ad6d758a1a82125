"""Grasping by constraint: a closing gripper attaches the object between its finger pads.

The fingers have no collision shapes; while held, the object is kinematic, follows the grasp
frame and does not collide with the robot (a kinematic body pressed against the palm would
hold the arm off its joint targets). Opening the gripper (or `release()`, used to inject
drops) makes it dynamic and solid to the robot again.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from ..geometry import Pose
from .objects import SimObject
from .robot_model import ROBOT_COLLISION_BIT

FINGER_PAD_HALF_WIDTH = 0.015  # m, pad extent across the closing axis (grasp frame x)
FINGER_HALF_LENGTH = 0.05  # m, pad extent along the approach axis (grasp frame z)


def bounds_in(frame: Pose, pose: Pose, low: np.ndarray, high: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The box (low, high) at `pose`, bounded in `frame`."""
    corners = np.array(
        [[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])]
    )
    local = frame.inverse().apply(pose.apply(corners))
    return local.min(axis=0), local.max(axis=0)


def width_between_pads(low: np.ndarray, high: np.ndarray, max_opening: float,
                       tolerance: float) -> float | None:
    """The width across the pads of a box bounded by (low, high) in the grasp frame when it lies
    between the open pads, else None."""
    width = float(high[1] - low[1])
    between = low[1] < 0 < high[1] and width <= max_opening
    pad = FINGER_PAD_HALF_WIDTH + tolerance
    across = low[0] < pad and high[0] > -pad
    along = low[2] < FINGER_HALF_LENGTH and high[2] > -FINGER_HALF_LENGTH - tolerance
    return width if between and across and along else None


def _ignore_robot(obj: SimObject, ignore: bool) -> None:
    """Put the object's shapes in (or out of) the robot's ignore group."""
    for shape in obj.body.collision_shapes:
        g0, g1, g2, g3 = shape.get_collision_groups()
        g2 = g2 | ROBOT_COLLISION_BIT if ignore else g2 & ~ROBOT_COLLISION_BIT
        shape.set_collision_groups([g0, g1, g2, g3])


class GraspConstraint:
    def __init__(self, tolerance: float) -> None:
        self.tolerance = tolerance
        self.held: SimObject | None = None
        self._offset: Pose | None = None

    def candidate(
        self, grasp_frame: Pose, objects: Iterable[SimObject], max_opening: float
    ) -> tuple[SimObject, float] | None:
        """The object between the open pads nearest the grasp centre, and its width there."""
        best = None
        for obj in objects:
            low, high = bounds_in(grasp_frame, obj.pose, *obj.spec.bounds())
            width = width_between_pads(low, high, max_opening, self.tolerance)
            if width is not None:
                distance = float(np.linalg.norm((low + high) / 2))
                if best is None or distance < best[0]:
                    best = (distance, obj, width)
        return None if best is None else (best[1], best[2])

    def attach(self, obj: SimObject, grasp_frame: Pose) -> None:
        obj.body.kinematic = True
        _ignore_robot(obj, True)
        self.held = obj
        self._offset = grasp_frame.inverse() @ obj.pose

    def follow(self, grasp_frame: Pose) -> None:
        if self.held is not None and self._offset is not None:
            self.held.set_pose(grasp_frame @ self._offset)

    def release(self) -> SimObject | None:
        obj, self.held, self._offset = self.held, None, None
        if obj is not None:
            obj.body.kinematic = False
            _ignore_robot(obj, False)
            obj.body.set_linear_velocity([0, 0, 0])
            obj.body.set_angular_velocity([0, 0, 0])
        return obj
