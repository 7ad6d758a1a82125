"""The place skill (place, put inside, dispose): hold the object over where it is let go, lower
it straight onto or into the support and let go; in a container, look at what was let go."""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

import numpy as np

from vigil.hal import HardwareError, Pose
from vigil.hal.errors import DeviceLostError
from vigil.hal.language import kind_of
from vigil.perception.localisation import ObjectGeometry

from ..loop import SkillError
from .approach import Approach
from .arm import ArmMotion
from .container_view import ContainerView
from .geometry import above
from .memory import SkillMemory
from .scene import Scene


@dataclass(frozen=True)
class PlaceConfig:
    approach_height: float = 0.10  # m above a release point before moving onto it
    release_clearance: float = 0.02  # m between an object's bottom and its support when released
    # the release point seen anew when lowering (the held object in full view now) more than
    # this far aside (m) or turned (degrees) from the hand over it: it is held over it first
    rehover_distance: float = 0.02
    rehover_deg: float = 10.0
    release_inset: float = 0.08  # m inside a surface's edge where what is placed on it is let go
    container_rim_height: float = 0.18  # m above a container's bottom (the toolbox's walls)
    # m beyond a container's middle, away from the base, where what is put in it is let go: the near
    # part of its bottom is hidden behind the near wall from where the robot stands
    container_far_offset: float = 0.04


class PlaceSkill:
    """place, put_inside and dispose: `hover_over` starts them, `lower_and_release` ends them."""

    def __init__(self, scene: Scene, memory: SkillMemory, arm: ArmMotion, approach: Approach,
                 view: ContainerView, config: PlaceConfig) -> None:
        self.scene, self.memory, self.arm, self.approach = scene, memory, arm, approach
        self.view, self.config = view, config

    def hover_over(self, item: str, support: str) -> None:
        """Hold the object over where it is let go, first moving to another side of `support`
        when work from this one was blocked before (an open lid in the way)."""
        if self.scene.side_of(support) in self.memory.blocked(support):
            self.approach.approach(support)
        with self.approach.noting_blocked_side(support):
            self.approach.face(self._release_pose(item, support).position[:2])  # it may lie to the side
            self.arm.move_grasp_to(self._hover_pose(item, support))

    def lower_and_release(self, item: str, support: str) -> None:
        """Lower the object straight down onto or into `support` (not swinging into it) and let
        go; blocked on the way down with the hand over a container's opening, or where the arm
        would swing round (through a toolbox's open lid), it lets go there: the object drops in.
        A release point moved or turned since the hover (a fuller view of what is held) is
        hovered over first: the hand turns above the support, not in it."""
        try:
            with self.approach.noting_blocked_side(support):
                release = self._release_pose(item, support)
                if not self._held_over(release):
                    self.arm.move_grasp_to(self._hover_pose(item, support))
                    release = self._release_pose(item, support)  # the base may have moved
                self.arm.slide_to(release, self.arm.config.slide_joint_jump)
        except DeviceLostError:  # a device is gone: nothing to retry
            raise
        except HardwareError:
            if kind_of(support) != "container" or not self.view.over_opening(support):
                raise
        self.arm.release()
        self.arm.slide_to(above(self.arm.current_grasp(), self.config.approach_height))
        if kind_of(support) == "container":
            self.view.stand_back_to_look_inside(support)
            if self.view.interior_hidden(support):  # the lid stands here: work and look from another side
                self.memory.note_blocked(support, self.scene.side_of(support))
                self.memory.forget_looks(support)  # what is inside changed: every side is worth a look
                with contextlib.suppress(SkillError):  # what was let go is in; a view of it is recovery's
                    self.approach.look_from_another_side(support)

    def _release_pose(self, item: str, support: str) -> Pose:
        """Where the grasp centre lets go: on a surface, its point nearest the base, well on
        it, the object's bottom just above the top; in a container, the object's middle over
        the container's (`container_far_offset` beyond it), its long side turned along the
        container's and its bottom just above the rim (what is disposed of drops in whole, not
        onto the rim)."""
        target, carried = self.scene.located(support), self.scene.located(item)
        grasp = self.arm.current_grasp()
        drop = float(grasp.position[2] - carried.low[2])  # grasp centre above the object's bottom
        if kind_of(support) != "container":
            inset = self.config.release_inset
            point = np.clip(self.scene.base_xy(), target.low[:2] + inset, target.high[:2] - inset)
            return Pose([*point, target.high[2] + drop + self.config.release_clearance], grasp.quaternion)
        turn = Pose.from_xyz_rpy((0.0, 0.0, 0.0), (0.0, 0.0, _alignment(carried, target)))
        offset = turn.apply(grasp.position - carried.middle)  # from the object's middle, turned with it
        away = target.middle[:2] - self.scene.base_xy()
        away *= self.config.container_far_offset / max(1e-6, float(np.linalg.norm(away)))
        point = target.middle[:2] + away + offset[:2]
        top = target.low[2] + self.config.container_rim_height
        return Pose([*point, top + drop + self.config.release_clearance], (turn @ grasp).quaternion)

    def _hover_pose(self, item: str, support: str) -> Pose:
        """Above the release point, the object's bottom clear of the support's whole extent
        (a toolbox's open lid included); re-approaches the support when out of reach."""
        def plan() -> Pose:
            release = self._release_pose(item, support)
            clear = float(self.scene.located(support).high[2] - self.scene.located(item).low[2]
                          + self.arm.current_grasp().position[2] - release.position[2])
            c = self.config
            hover = above(release, max(c.approach_height, clear + c.release_clearance))
            if not self.arm.reachable_line(hover, release):
                raise SkillError(f"cannot reach over {support} with this grasp")
            return hover
        return self.approach.within_reach(plan, support)

    def _held_over(self, release: Pose) -> bool:
        """The hand is above `release`, turned as it is let go there (within `rehover_*`)."""
        grasp, c = self.arm.current_grasp(), self.config
        aside = float(np.linalg.norm(grasp.position[:2] - release.position[:2]))
        return aside <= c.rehover_distance and np.degrees(grasp.distance_to(release)[1]) <= c.rehover_deg


def _alignment(item: ObjectGeometry, container: ObjectGeometry) -> float:
    """The turn about the vertical (rad, within a quarter turn) that lays the item's long
    axis along the longer side of the container's extent (0 without an axis)."""
    if item.axis is None:
        return 0.0
    along_x = container.size[0] >= container.size[1]
    turn = (0.0 if along_x else np.pi / 2) - float(np.arctan2(item.axis[1], item.axis[0]))
    return float((turn + np.pi / 2) % np.pi - np.pi / 2)
