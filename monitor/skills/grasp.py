"""The grasp skill: reach the best grasp within reach and close the hand (trying another kind
or side after one failed), then lift the object clear and carry it up in front of the camera."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vigil.hal import HardwareError, Pose
from vigil.hal.errors import DeviceLostError
from vigil.hal.language import type_of
from vigil.perception.localisation import ObjectGeometry

from ..loop import SkillError
from .approach import Approach
from .arm import ArmMotion
from .errors import OutOfReachError
from .geometry import above, way_out
from .grasp_planning import GraspPlanner
from .memory import SkillMemory
from .scene import Scene


@dataclass(frozen=True)
class GraspConfig:
    lift: float = 0.10  # m (the lift action)
    lift_clearance: float = 0.04  # m lifted off the support at the end of a grasp
    withdraw: float = 0.2  # m the object is drawn back towards the base after a grasp


class GraspSkill:
    """grasp_start (reach and close) and grasp_end (lift and carry), and the lift action."""

    def __init__(self, scene: Scene, memory: SkillMemory, arm: ArmMotion, approach: Approach,
                 planner: GraspPlanner, config: GraspConfig) -> None:
        self.scene, self.memory, self.arm, self.approach = scene, memory, arm, approach
        self.planner, self.config = planner, config

    def reach_and_close(self, item: str, support: str) -> None:
        """Reach the first grasp of `item` in `_grasp_order` that has a pose within reach and
        close the hand on it; a grasp with none counts as tried in vain."""
        order = self._grasp_order(item, support)
        for kind in order:
            try:
                self._grasp_with(item, support, kind)
                return
            except OutOfReachError as exc:
                self.memory.note_failed_grasp(item, kind)
                unreachable = exc
        raise unreachable

    def lift(self, item: str, *rest: str) -> None:
        self.arm.slide_to(above(self.arm.current_grasp(), self.config.lift))

    def lift_and_carry(self, item: str, support: str | None = None, *rest: str) -> None:
        """Lift the object clear of its support, draw it out (the base backs out from under a
        covering support: drawn in by the arm, the forearm would rise into the board above)
        and bring it up in front of the camera."""
        self.arm.backing_off_if_blocked(
            lambda: self.arm.slide_to(above(self.arm.current_grasp(), self.config.lift_clearance)))
        g = self.scene.located(item)
        cover = self.planner.cover(g, support) if support is not None else None
        if cover is not None:
            heading = self.scene.robot.base.odometry().yaw
            back = -np.array([np.cos(heading), np.sin(heading)])
            reach = float(np.max(np.abs(g.size[:2] / 2 * back)) * 2)  # the object's depth: far side clears
            margin = self.planner.config.entry_margin + reach
            self.scene.navigator.back_off(way_out(cover, g.middle[:2], back, margin))
            self.arm.rise()
            return
        self.arm.backing_off_if_blocked(self._withdraw)
        self.arm.rise()

    def _grasp_order(self, item: str, support: str) -> list[str]:
        """The grasps of `item`, best first, those not yet tried in vain before the others
        (all again, best first, once all were)."""
        return self.memory.untried_first(item, self.planner.kinds(self.scene.located(item), support))

    def _grasp_and_approach(self, g: ObjectGeometry, kind: str) -> tuple[Pose, Pose]:
        """A grasp of `kind` of the extent `g` and a pose to come onto it from, both within reach."""
        candidates = self.planner.candidates(g, kind)
        for grasp, starts in candidates.options:
            if not self.arm.reachable(grasp):
                continue
            for start in starts:
                if self.arm.reachable(start):
                    return grasp, start
        where = np.round(candidates.at, 2).tolist()
        raise OutOfReachError(f"no {candidates.name} of the object at {where} is within reach")

    def _grasp_with(self, item: str, support: str, kind: str) -> None:
        """Reach the grasp of `kind` and close the hand. A hand blocked on the way in draws
        back and tries the same grasp once more after standing off the support again, level
        with the object (which may have been pushed). A grasp blocked twice or closed on
        nothing is not the first tried next time: the next best one is, from another side of
        the support (of the item, on the floor) where there is one; closed on nothing, the
        item is forgotten where it was believed to lie."""
        try:
            start = self._reach(item, support, kind)
        except DeviceLostError:  # a device is gone: nothing to retry
            raise
        except HardwareError:
            self.approach.approach(support)
            try:
                with self.approach.noting_blocked_side(item if type_of(support) == "floor" else support):
                    start = self._reach(item, support, kind)
            except DeviceLostError:  # a device is gone: nothing to retry
                raise
            except HardwareError as exc:
                self.memory.note_failed_grasp(item, kind)
                raise SkillError(f"the hand was blocked reaching {item}: {exc}") from exc
        if not self.scene.robot.arm.close_gripper().holding:
            self.memory.note_failed_grasp(item, kind)
            self.arm.retreat(start)
            self.scene.world.forget(item)  # to be looked for again, not grasped at the same spot
            raise SkillError(f"the gripper closed on nothing at {item}")
        self.scene.world.took(item)

    def _reach(self, item: str, support: str, kind: str) -> Pose:
        """Bring the open hand onto the grasp of `kind` of `item`; returns the pose it came in
        from. Blocked on the way, it draws back there before raising the hardware error."""
        grasp, start = self.approach.within_reach(
            lambda: self._grasp_and_approach(self.scene.located(item), kind), support)
        g = self.scene.located(item)
        self.scene.robot.arm.open_gripper()
        try:
            entry = self.planner.entry(g, support, start, kind)
            # on the floor under furniture, a joint move to the entry swings the arm into the cover
            under = entry is not None and type_of(support) == "floor" and self.planner.covered(g, support)
            if under and self.arm.reachable_line(self.arm.raised_grasp(), entry, turn=True):
                self.arm.rise()  # then down in front of the cover, turning the hand on the way
                self.arm.slide_to(entry, turn=True)
                self.arm.slide_to(start)
            elif entry is not None and self.arm.reachable(entry):  # line up further out, then come in
                self.arm.move_grasp_to(entry)
                self.arm.slide_to(start)
            else:
                if entry is None:
                    self.arm.rise()  # reach from above the workspace, elbow up, not sweeping through it
                self.arm.move_grasp_to(start)
            self.arm.slide_to(grasp)
        except DeviceLostError:  # a device is gone: nothing to retry
            raise
        except HardwareError:
            self.arm.retreat(start)
            raise
        return start

    def _withdraw(self) -> None:
        """Draw the lifted hand back towards the base, up to `withdraw`."""
        grasp = self.arm.current_grasp()
        back = self.scene.base_pose().position - grasp.position
        back[2] = 0.0
        distance = min(self.config.withdraw, max(0.0, float(np.linalg.norm(back)) - 0.3))
        if distance > 0:
            withdrawn = Pose(grasp.position + distance * back / np.linalg.norm(back), grasp.quaternion)
            if self.arm.reachable(withdrawn):
                self.arm.slide_to(withdrawn)
