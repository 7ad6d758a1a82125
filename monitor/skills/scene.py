"""What the skills read of the world: the extents the world model located, where the base
stands, and what it goes round."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from vigil.hal import Pose, Robot
from vigil.hal.language import kind_of, type_of
from vigil.perception.localisation import ObjectGeometry

from ..loop import SkillError
from ..navigation import Box, Navigator
from ..planner import Atom
from .memory import Side


class WorldModel(Protocol):
    def geometry(self, name: str) -> ObjectGeometry | None:
        """Where `name` was last perceived (world frame), or None."""

    def forget(self, name: str) -> None:
        """Drop where `name` was perceived: the hand found it is not there."""

    def known(self) -> dict[str, ObjectGeometry]:
        """Everything perceived so far, by name (world frame)."""

    def took(self, name: str) -> None:
        """The hand closed on `name`: what it holds until it opens."""

    def slipped_from_hand(self, name: str) -> np.ndarray | None:
        """Where the hand was when `name` was found slipped from it, until it is seen again."""

    def perceive(self, attend: tuple[str, ...] = ()) -> frozenset[Atom]:
        """Look at `attend` and update what is perceived (a skill that needs a nearer view)."""


class Scene:
    """The world model and the base's odometry, as the skills read them."""

    def __init__(self, robot: Robot, world: WorldModel, navigator: Navigator) -> None:
        self.robot, self.world, self.navigator = robot, world, navigator

    def geometry(self, name: str) -> ObjectGeometry | None:
        """Where `name` was last perceived (world frame), or None."""
        return self.world.geometry(name)

    def located(self, name: str) -> ObjectGeometry:
        """Where `name` was last perceived; a SkillError when it has not been."""
        geometry = self.world.geometry(name)
        if geometry is None:
            raise SkillError(f"{name} has not been located: search for it first")
        return geometry

    def known(self) -> dict[str, ObjectGeometry]:
        return self.world.known()

    def base_pose(self) -> Pose:
        return self.robot.base.odometry().pose()

    def base_xy(self) -> np.ndarray:
        """Where the base stands (world frame, x and y)."""
        return self.base_pose().position[:2]

    def side_of(self, name: str) -> Side:
        """The side (axis, sign) of located `name`'s extent the base stands at."""
        g = self.located(name)
        return self.navigator.side_of(g.low, g.high)

    def obstacles(self, target: str = "") -> list[Box]:
        """Extents (low, high) of what the base goes round on its way to `target`: the furniture,
        fixtures and people perceived so far (items are on them or small)."""
        return [(g.low, g.high) for name, g in self.world.known().items()
                if name != target and kind_of(name) != "item" and type_of(name) != "floor"]
