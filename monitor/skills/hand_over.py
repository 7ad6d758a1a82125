"""The hand-over skill: hold the object out towards the person, then let go, draw the hand
back and back the base off to see the person whole."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vigil.hal import Pose

from ..loop import SkillError
from .approach import Approach
from .arm import ArmMotion
from .memory import SkillMemory
from .scene import Scene


@dataclass(frozen=True)
class HandOverConfig:
    height: float = 1.05  # m, the person's hand
    reach: float = 0.55  # m from the base's centre towards the person, at most
    clearance: float = 0.05  # m kept between the offered object and the person's extent
    retract: float = 0.15  # m the hand draws back along its approach after letting go
    step_back: float = 0.4  # m the base backs off after a hand-over


class HandOverSkill:
    """hand_over: `offer` starts it, `release_and_retract` ends it."""

    def __init__(self, scene: Scene, memory: SkillMemory, arm: ArmMotion, approach: Approach,
                 config: HandOverConfig) -> None:
        self.scene, self.memory, self.arm, self.approach, self.config = scene, memory, arm, approach, config

    def offer(self, item: str, person: str) -> None:
        """Hold the object out towards the person, at arm's length or short of their extent.
        The side of the person it is held out from is remembered: approached again (the person
        did not take it), the robot goes to another side."""
        offer = self.approach.within_reach(lambda: self._offer_pose(person), person)
        self.memory.note_offered(person, self.scene.side_of(person))
        self.arm.move_grasp_to(offer)

    def release_and_retract(self, *args: str) -> None:
        """Let go, then draw the hand back and down so the camera sees what it left behind."""
        self.arm.release()
        grasp = self.arm.current_grasp()
        back = Pose(grasp.position - self.config.retract * grasp.rotation[:, 2], grasp.quaternion)
        if self.arm.reachable(back):
            self.arm.slide_to(back)
        self.arm.lower()  # out of the camera's view (the carry pose holds the hand in front of it)
        self.scene.navigator.back_off(self.config.step_back)  # room to see the person whole

    def _offer_pose(self, person: str) -> Pose:
        g = self.scene.located(person)
        self.approach.face(g.middle[:2])
        base = self.scene.base_xy()
        toward = g.middle[:2] - base
        toward /= max(1e-6, float(np.linalg.norm(toward)))
        inside = np.clip(base + 5.0 * toward, g.low[:2], g.high[:2])  # where the ray meets the extent
        to_extent = float(np.linalg.norm(np.clip(base, g.low[:2], g.high[:2]) - base))
        to_extent = min(to_extent, float(np.linalg.norm(inside - base)))
        longest = min(self.config.reach, max(0.0, to_extent - self.config.clearance))
        grasp = self.arm.current_grasp()
        for reach in np.arange(longest, 0.25, -0.05):  # as far out as the arm gets with this grasp
            point = base + toward * reach
            offer = Pose([point[0], point[1], self.config.height], grasp.quaternion)
            if self.arm.reachable(offer):
                return offer
        raise SkillError(f"cannot hold the object out towards {person} with this grasp")
