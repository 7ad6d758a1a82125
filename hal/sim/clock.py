"""Simulated time: sleeping steps the physics."""

from __future__ import annotations

from ..interfaces import Clock
from .world import SimWorld


class SimClock(Clock):
    def __init__(self, world: SimWorld) -> None:
        self.world = world
        self._debt = 0.0  # seconds asked for but not yet stepped (less than one step)

    def now(self) -> float:
        return self.world.time

    def sleep(self, seconds: float) -> None:
        self._debt += max(0.0, seconds)
        steps = int(self._debt / self.world.dt + 1e-9)
        self._debt -= steps * self.world.dt
        self.world.step(steps)
