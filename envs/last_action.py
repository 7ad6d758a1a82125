"""The last action and whether it changed the camera's view (ours, not the paper's).

A greedy policy that reads only what it sees cannot tell a move that did nothing (the base
against furniture, the head at a limit) from one that showed the same view again, nor which
of two opposite moves it has just made; both make loops (pan left, pan right, ...). This
observation tells it: the last action one-hot, then 1 when the camera's pose changed by more
than the still tolerances. After a reset there is no last action: all zeros.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vigil.hal import Robot
from vigil.hal.geometry import wrap_angle


@dataclass(frozen=True)
class LastActionConfig:
    enabled: bool = False
    still_m: float = 0.02  # base displacement below this counts as standing still
    still_deg: float = 2.0  # so does a turn of the base, pan or tilt below this


def camera_pose(robot: Robot) -> np.ndarray:
    """(x, y, yaw, pan, tilt) of the base in the odometry frame and of the head."""
    odometry = robot.base.odometry()
    pan, tilt = robot.pan_tilt.angles()
    return np.array([odometry.x, odometry.y, odometry.yaw, pan, tilt])


def view_changed(before: np.ndarray, after: np.ndarray, config: LastActionConfig) -> bool:
    """Whether the camera moved between two `camera_pose`s by more than the still tolerances."""
    turned = max(abs(wrap_angle(float(a - b))) for a, b in zip(after[2:], before[2:], strict=True))
    return bool(np.hypot(*(after[:2] - before[:2])) > config.still_m or turned > np.deg2rad(config.still_deg))


def last_action_vector(action: int | None, changed: bool, n_actions: int) -> np.ndarray:
    """(n_actions + 1,) float32: `action` one-hot and the changed flag; zeros for no action."""
    vector = np.zeros(n_actions + 1, dtype=np.float32)
    if action is not None:
        vector[action] = 1.0
        vector[-1] = float(changed)
    return vector
