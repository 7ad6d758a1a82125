"""Wheel odometry that drifts from the true pose as a real base's does: a scale error of the
distance driven (wheel radius, slip), a heading error per metre driven (wheelbase, uneven floor)
and a scale error of turns, each drawn once per world from a seeded generator, plus a small random
walk. The simulator keeps the true pose; the base reports the estimate."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vigil.config import check


@dataclass(frozen=True)
class OdometryDriftConfig:
    enabled: bool = False
    slip: float = 0.02  # standard deviation of the distance scale error (2%: a slipping wheel)
    heading_deg_per_m: float = 1.0  # standard deviation of the heading error per metre driven
    turn_slip: float = 0.02  # standard deviation of the turn scale error
    walk_deg_per_sqrt_m: float = 0.3  # random walk of the heading, per square root of a metre

    def __post_init__(self) -> None:
        for name in ("slip", "heading_deg_per_m", "turn_slip", "walk_deg_per_sqrt_m"):
            check(getattr(self, name) >= 0.0, f"odometry_drift.{name} must be >= 0")
        check(self.slip < 0.5 and self.turn_slip < 0.5, "odometry_drift: slip and turn_slip must be < 0.5")


def _wrap(angle: float) -> float:
    return float((angle + np.pi) % (2 * np.pi) - np.pi)


class DriftingOdometry:
    """Integrates the true planar motion, step by step, into a drifting estimate."""

    def __init__(self, config: OdometryDriftConfig, seed: int) -> None:
        self.config = config
        self.rng = np.random.default_rng([seed, 5501])
        self.scale = 1.0 + self.rng.normal(0.0, config.slip)
        self.heading_per_m = np.deg2rad(self.rng.normal(0.0, config.heading_deg_per_m))
        self.turn_scale = 1.0 + self.rng.normal(0.0, config.turn_slip)
        self._true: np.ndarray | None = None
        self.estimate = np.zeros(3)

    def reset(self, true_pose: tuple[float, float, float]) -> None:
        """Start from the true pose (the robot placed by hand)."""
        self._true = np.asarray(true_pose, dtype=np.float64)
        self.estimate = self._true.copy()

    def update(self, true_pose: tuple[float, float, float]) -> np.ndarray:
        """Advance the estimate by the motion since the last update; returns (x, y, yaw)."""
        now = np.asarray(true_pose, dtype=np.float64)
        if self._true is None:
            self.reset(now)
            return self.estimate
        before, self._true = self._true, now
        c, s = np.cos(before[2]), np.sin(before[2])
        dx, dy = now[0] - before[0], now[1] - before[1]
        forward, sideways = c * dx + s * dy, -s * dx + c * dy  # in the robot's frame
        turn = _wrap(now[2] - before[2])
        distance = float(np.hypot(forward, sideways))
        walk = np.deg2rad(self.config.walk_deg_per_sqrt_m) * np.sqrt(distance) * self.rng.normal()
        x, y, yaw = self.estimate
        ce, se = np.cos(yaw), np.sin(yaw)
        step = self.scale * np.array([ce * forward - se * sideways, se * forward + ce * sideways])
        heading = yaw + self.turn_scale * turn + self.heading_per_m * distance + walk
        self.estimate = np.array([x + step[0], y + step[1], _wrap(heading)])
        return self.estimate
