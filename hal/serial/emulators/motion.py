"""Rate-limited motion towards a position target, shared by the position-controlled emulators."""

from __future__ import annotations

import numpy as np


class Slew:
    """Positions that move towards `target` at no more than `speed` per second on every axis.
    `holding` says whether a gripper modelled this way holds something (never, here)."""

    holding = False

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


class Unicycle:
    """A differential base's kinematics and command watchdog, shared by the base emulators.

    `command()` takes a new (v, omega) and restarts the watchdog, which stops the base
    `command_timeout` after the last command. `stopped_at` is when it last came to rest and
    `stop_reason` why. Odometry frame: x forward, y left, yaw counter-clockwise.
    """

    def __init__(self, command_timeout: float) -> None:
        self.command_timeout = command_timeout
        self.x = self.y = self.yaw = 0.0
        self.v = self.omega = 0.0
        self.commands = 0  # motion commands accepted
        self.last_command_at = 0.0
        self.stopped_at: float | None = None
        self.stop_reason = "never moved"

    @property
    def moving(self) -> bool:
        return self.v != 0.0 or self.omega != 0.0

    def command(self, v: float, omega: float, now: float) -> None:
        self.commands += 1
        self.last_command_at = now
        self.set_motion(v, omega, now, "zero command")

    def set_motion(self, v: float, omega: float, now: float, reason: str) -> None:
        was_moving = self.moving
        self.v, self.omega = v, omega
        if was_moving and not self.moving:
            self.stopped_at, self.stop_reason = now, reason

    def deadline(self) -> float:
        return self.last_command_at + self.command_timeout if self.moving else float("inf")

    def step(self, dt: float, now: float) -> None:
        if self.moving and now >= self.deadline():
            self.set_motion(0.0, 0.0, now, f"no command for {self.command_timeout:.2f} s (watchdog)")
        self.advance(dt)

    def advance(self, dt: float) -> None:
        """Integrate the pose over `dt` at the current (v, omega)."""
        self.x += self.v * np.cos(self.yaw) * dt
        self.y += self.v * np.sin(self.yaw) * dt
        self.yaw = float((self.yaw + self.omega * dt + np.pi) % (2 * np.pi) - np.pi)
