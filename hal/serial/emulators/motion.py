"""Rate-limited motion towards a position target, shared by the position-controlled emulators."""

from __future__ import annotations

import numpy as np


class Slew:
    """Positions that move towards `target` at no more than `speed` per second on every axis."""

    def __init__(self, position, speed: float) -> None:
        self.position = np.array(position, dtype=np.float64)
        self.target = self.position.copy()
        self.velocity = np.zeros_like(self.position)
        self.speed = speed

    @property
    def moving(self) -> bool:
        return bool(np.any(self.position != self.target))

    def hold(self) -> None:
        self.target = self.position.copy()

    def step(self, dt: float) -> None:
        delta = np.clip(self.target - self.position, -self.speed * dt, self.speed * dt)
        self.position = self.position + delta
        self.velocity = delta / dt if dt > 0 else np.zeros_like(delta)
