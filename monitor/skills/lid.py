"""The lid skills: take a toolbox lid's handle from above and swing the lid open round its
hinge or shut again (where the handle and hinge are: `monitor/lid.py`)."""

from __future__ import annotations

import numpy as np

from vigil.hal import HardwareError, Pose
from vigil.hal.errors import DeviceLostError
from vigil.hal.motions import top_down_grasp_pose

from ..lid import LidConfig, LidGeometry, OpenedLid, shut_lid
from ..loop import SkillError
from .arm import ArmMotion
from .container_view import ContainerView
from .geometry import above
from .memory import Side, SkillMemory
from .scene import Scene


class LidSkill:
    """open (`open_lid`, then `let_go_of_lid`) and close (`close_lid`, then `let_go_of_lid`)."""

    def __init__(self, scene: Scene, memory: SkillMemory, arm: ArmMotion, view: ContainerView,
                 config: LidConfig) -> None:
        self.scene, self.memory, self.arm, self.view, self.config = scene, memory, arm, view, config

    def open_lid(self, container: str) -> None:
        """Take the handle of the shut lid and swing the lid open round its hinge, as far as the
        arm reaches up to `open_deg` (at least `min_open_deg`). The handle is on one long
        side, the hinge along the other: standing at a long side, the hand feels for it about
        where the extent puts it at the near edge, then at the far one; failing both, it tries
        from the other long side."""
        c = self.config
        for side in self._long_sides(container):
            self._stand_for_lid(container, side)
            self.scene.world.perceive((container,))  # from near, the whole lid in view
            g, here, at = self.scene.located(container), self.scene.base_xy(), self.scene.side_of(container)
            for far in (False, True):
                for lid in (shut_lid(g, here, c, far).shifted(offset) for offset in c.feel_offsets):
                    if self._take_handle(lid, 0.0):
                        self._swing_open(container, lid, at)
                        return
        raise SkillError(f"the hand found no lid handle on either long side of {container}")

    def close_lid(self, container: str) -> None:
        """Take the handle of the lid this robot opened, from where it opened it (feeling for it
        about where it was let go), and swing the lid shut."""
        opened = self.memory.opened(container)
        if opened is None:
            raise SkillError(f"where the lid of {container} hinges is not known: it was not opened here")
        self._stand_for_lid(container, opened.side)
        for angle in (opened.angle_deg + feel for feel in self.config.feel_deg):
            if self._take_handle(opened.lid, angle):
                for point in opened.lid.arc(angle, 0.0, self.config.step_deg)[1:]:
                    self.arm.move_grasp_to(self._lid_grasp(opened.lid, point))
                return
        raise SkillError(f"the hand closed on nothing where the handle of {container}'s lid should be")

    def let_go_of_lid(self, container: str) -> None:
        """Let go of the handle, draw the hand up and stand back to see the container whole."""
        self.scene.robot.arm.open_gripper()
        up = above(self.arm.current_grasp(), self.config.approach_height)
        if self.arm.reachable(up):
            self.arm.slide_to(up)
        self.view.stand_back_to_look_inside(container)

    def _swing_open(self, container: str, lid: LidGeometry, side: Side) -> None:
        """Carry the held handle round the hinge as far as the arm reaches, up to `open_deg`.
        Short of `min_open_deg`, the hand lets go and the side is tried last next time."""
        c = self.config
        reached = 0.0
        for angle in [*np.arange(c.step_deg, c.open_deg, c.step_deg), c.open_deg]:
            try:
                self.arm.move_grasp_to(self._lid_grasp(lid, lid.handle_at(np.radians(angle))))
            except DeviceLostError:  # a device is gone: nothing to retry
                raise
            except HardwareError:
                break
            reached = float(angle)
        if reached < c.min_open_deg:
            self.let_go_of_lid(container)
            self.memory.note_blocked(container, side)
            raise SkillError(f"the lid of {container} opened only {reached:.0f} degrees: the arm reaches "
                             f"no further from here")
        self.memory.note_opened(container, OpenedLid(lid, reached, side))

    def _long_sides(self, container: str) -> list[Side]:
        """The container's long sides (axis, sign): the one a lid was opened from before first,
        those where the arm got stuck last."""
        g = self.scene.located(container)
        axis = int(np.argmin(g.size[:2]))
        lid = self.memory.opened(container)
        opened = lid.side if lid is not None else None
        stuck = self.memory.blocked(container)
        return sorted([(axis, -1.0), (axis, 1.0)], key=lambda side: (side in stuck, side != opened))

    def _stand_for_lid(self, container: str, side: Side) -> None:
        """Stand off `side` of the container, level with its middle, with room to swing the lid."""
        g = self.scene.located(container)
        other = frozenset({(side[0], -side[1])})
        self.scene.navigator.stand_off(g.low, g.high, None, self.config.standoff, long_sides_only=True,
                                       avoid=other, obstacles=self.scene.obstacles(container))

    def _take_handle(self, lid: LidGeometry, angle_deg: float) -> bool:
        """Close the open hand on the handle, coming down onto it from above; True when it
        holds. Closed on nothing, the hand opens and draws back up."""
        grasp = self._lid_grasp(lid, lid.handle_at(np.radians(angle_deg)))
        start = above(grasp, self.config.approach_height)
        self.scene.robot.arm.open_gripper()
        self.arm.move_grasp_to(start)
        self.arm.slide_to(grasp)
        if self.scene.robot.arm.close_gripper().holding:
            return True
        self.arm.retreat(start)
        return False

    def _lid_grasp(self, lid: LidGeometry, point: np.ndarray) -> Pose:
        """A vertical hand on the handle at `point`, closing across it."""
        half = self.config.handle_height / 2
        return top_down_grasp_pose(point, float(point[2]) - half, float(point[2]) + half, lid.toward[:2])
