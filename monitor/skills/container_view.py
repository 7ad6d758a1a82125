"""Looking into a container: standing back with the empty arm folded out of the view, and
checking how much of the container's bottom the camera sees."""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

import numpy as np

from vigil.config import check
from vigil.hal.errors import DeviceTimeoutError
from vigil.hal.motions import look_at
from vigil.perception.localisation import in_sight

from .arm import ArmMotion
from .scene import Scene


@dataclass(frozen=True)
class ContainerViewConfig:
    clear_view_joints: tuple[float, ...] = (0.35, -2.1, 2.0, 0.0, 0.8, 0.0)  # empty arm folded back out of
    # the view of a camera tilted right down (the home pose shows below it)
    # m from the base's centre to a container's middle, at least, when checking what was let go in
    # it: nearer, its bottom lies below the camera's view; much further, the near wall hides it
    view_distance: float = 0.45
    # looking into a container: points over its bottom, `interior_inset` m inside its extent on an
    # `interior_grid` square grid; seeing fewer than `interior_seen_fraction` of those in view (not
    # within `interior_border` pixels of the frame's edge, nor hidden by anything more than
    # `interior_occlusion` m nearer) means something stands between, e.g. a lid opened towards the robot
    interior_inset: float = 0.05
    interior_grid: int = 4
    interior_seen_fraction: float = 0.5
    interior_border: int = 5
    interior_occlusion: float = 0.05

    def __post_init__(self) -> None:
        check(len(self.clear_view_joints) == 6, "clear_view_joints: need 6 values")


class ContainerView:
    """What place, the lid skills and a look from another side do to see into a container."""

    def __init__(self, scene: Scene, arm: ArmMotion, config: ContainerViewConfig) -> None:
        self.scene, self.arm, self.config = scene, arm, config
        self.robot = scene.robot

    def bottom(self, container: str) -> tuple[np.ndarray, np.ndarray]:
        """The (x, y) bounds of the container's bottom: `interior_inset` inside its extent."""
        g, inset = self.scene.located(container), self.config.interior_inset
        return g.low[:2] + inset, g.high[:2] - inset

    def over_opening(self, container: str) -> bool:
        """The grasp centre is over the container's bottom."""
        low, high = self.bottom(container)
        point = self.arm.current_grasp().position[:2]
        return bool(np.all(point >= low) and np.all(point <= high))

    def stand_back_to_look_inside(self, container: str) -> None:
        """Back off to `view_distance` and fold the empty arm out of the view, so that the
        camera sees the container's bottom (the hand above it hides it). The fold passes
        through the home pose; a fold that something blocks leaves the arm where it stopped (what
        was let go is already in)."""
        middle = self.scene.located(container).middle[:2]
        here = self.scene.base_xy()
        back = self.config.view_distance - float(np.linalg.norm(middle - here))
        if back > 0:
            self.scene.navigator.back_off(back)
        with contextlib.suppress(DeviceTimeoutError):
            self.arm.lower()
            self.robot.arm.move_joints(self.config.clear_view_joints)

    def interior_hidden(self, container: str) -> bool:
        """From where the robot stands, too little of the container's bottom in view is seen."""
        g, c = self.scene.located(container), self.config
        low, high = self.bottom(container)
        xs, ys = (np.linspace(low[i], high[i], c.interior_grid) for i in (0, 1))
        points = np.array([(x, y, g.low[2]) for x in xs for y in ys])
        with contextlib.suppress(DeviceTimeoutError):
            look_at(self.robot, points.mean(axis=0))
        frame = self.robot.camera.read()
        sight = [in_sight(frame, p, c.interior_border, c.interior_occlusion) for p in points]
        in_view = [seen for seen in sight if seen is not None]
        return bool(in_view) and sum(in_view) < c.interior_seen_fraction * len(in_view)
