"""The toolbox lid's handle in the gripper. A hand closed on the handle turns the lid about
its hinge as the hand moves round the hinge's axis (the arm is far stronger than the lid);
the hinge's drive holds a lid let go near or past upright where it is, like a stiff hinge,
while one let go lower (below about 70 degrees) falls shut under its weight."""

from __future__ import annotations

import numpy as np

from ..geometry import Pose, wrap_angle
from .grasp import bounds_in, width_between_pads
from .objects import TOOLBOX_HANDLE, TOOLBOX_HINGE, TOOLBOX_LID_OPEN, SimObject
from .robot_model import from_sapien


class LidHandle:
    def __init__(self, toolbox: SimObject, tolerance: float) -> None:
        self.toolbox, self.tolerance = toolbox, tolerance
        self._grip: tuple[float, float] | None = None  # (joint angle, hand angle about the hinge) at the grip

    @property
    def held(self) -> bool:
        return self._grip is not None

    def angle(self) -> float:
        """How far the lid is open (rad, 0 shut)."""
        return float(-self.toolbox.body.get_qpos()[0])

    def set_angle(self, angle: float) -> None:
        """Turn the lid to `angle` (rad, 0 shut, clipped to the hinge's range); the hinge's drive
        holds it there, if it stands high enough (see the module's note)."""
        q = -float(np.clip(angle, 0.0, TOOLBOX_LID_OPEN))
        qpos = self.toolbox.body.get_qpos()
        qpos[0] = q
        self.toolbox.body.set_qpos(qpos)
        self.toolbox.body.set_qvel(np.zeros_like(qpos))
        self.toolbox.lid.set_drive_target(q)

    def handle_pose(self) -> Pose:
        """World pose of the handle's centre."""
        lid_link = self.toolbox.body.get_links()[1]
        return from_sapien(lid_link.entity_pose) @ Pose(TOOLBOX_HANDLE.xyz)

    def width_between(self, grasp_frame: Pose, max_opening: float) -> float | None:
        """The handle's width across the pads when it lies between the open pads, else None."""
        half = np.asarray(TOOLBOX_HANDLE.size, dtype=np.float64)
        low, high = bounds_in(grasp_frame, self.handle_pose(), -half, half)
        return width_between_pads(low, high, max_opening, self.tolerance)

    def grip(self, grasp_frame: Pose) -> None:
        self._grip = (-self.angle(), self._hand_angle(grasp_frame))

    def follow(self, grasp_frame: Pose) -> None:
        """Turn the lid with the hand: by the angle the hand has turned about the hinge since the grip."""
        if self._grip is not None:
            joint, hand = self._grip
            self.set_angle(-(joint + wrap_angle(self._hand_angle(grasp_frame) - hand)))

    def release(self) -> None:
        self._grip = None

    def _hand_angle(self, grasp_frame: Pose) -> float:
        """The grasp centre's angle about the hinge's axis (x of the hinge frame)."""
        local = (self.toolbox.pose @ Pose(TOOLBOX_HINGE)).inverse().apply(grasp_frame.position)
        return float(np.arctan2(local[2], local[1]))
