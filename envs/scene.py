"""How an environment lays out its scene on reset, and what it may know of it.

On hardware there is nothing to lay out: `StaticScene` keeps the world as it is. In
simulation `SimScene` re-lays the lab from a seed and knows where every object is, which only
privileged baselines (the oracle) and evaluation may use.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from vigil.hal import Robot


class Scene(Protocol):
    def reset(self, seed: int) -> tuple[str, ...]:
        """Lay the scene out for `seed`; returns the classes present in it."""

    def position_of(self, label: str) -> np.ndarray | None:
        """World position of the nearest object of class `label` (privileged; None if unknown)."""


class StaticScene:
    """A real room: the classes it holds are given; nothing is moved or known."""

    def __init__(self, classes: tuple[str, ...]) -> None:
        self.classes = classes

    def reset(self, seed: int) -> tuple[str, ...]:
        return self.classes

    def position_of(self, label: str) -> np.ndarray | None:
        return None


class SimScene:
    """The SAPIEN lab of a simulated robot (`robot.world`)."""

    LID_OPEN = 0.5  # rad; objects in a toolbox whose lid is open less than this cannot be seen

    def __init__(self, robot: Robot) -> None:
        if robot.world is None:
            raise ValueError("SimScene needs a simulated robot (backend: sim)")
        self.world = robot.world

    def _findable(self) -> list[str]:
        """Active objects, less those inside the closed toolbox."""
        closed = self.world.lid_angle() < self.LID_OPEN
        hidden = {p.name for p in self.world.layout.movables if p.region < 0 and closed}
        return [n for n in self.world.layout.active_names if n not in hidden]

    def reset(self, seed: int) -> tuple[str, ...]:
        """Lay out the lab; returns the classes that can be found by looking."""
        self.world.reset(seed)
        return tuple(sorted({n.rsplit("_", 1)[0] for n in self._findable()}))

    def position_of(self, label: str) -> np.ndarray | None:
        base = self.world.base_pose().position
        matches = [self.world.objects[n].pose for n in self._findable() if n.rsplit("_", 1)[0] == label]
        if not matches:
            return None
        nearest = min(matches, key=lambda p: float(np.linalg.norm(p.position[:2] - base[:2])))
        low, high = self.world.objects[f"{label}_0"].spec.bounds()
        return nearest.apply((low + high) / 2)
