"""Simulation set-up helpers that use ground truth: where to park the base to grasp an
object, and a top-down grasp pose for it. For checks and tests, not for the monitor."""

from __future__ import annotations

import numpy as np

from ..geometry import Pose
from ..motions import top_down_grasp_pose
from .config import LayoutConfig
from .layout import sample_layout
from .world import SimWorld

STANDOFF = 0.05  # m between the base front and the furniture


def approach_pose(world: SimWorld, name: str) -> tuple[float, float, float]:
    """Base (x, y, yaw) in front of the furniture holding `name`, facing it, level with it."""
    world.get(name)
    placement = next(p for p in world.layout.movables if p.name == name)
    furniture = world.objects[placement.support]
    low, high = furniture.spec.bounds()
    front = high[0] + STANDOFF + world.config.base.half_size[0]
    local = furniture.pose.inverse().apply(world.objects[name].pose.position)
    x, y, _ = furniture.pose.apply(np.array([front, local[1], 0.0]))
    facing = -furniture.pose.rotation[:2, 0]  # furniture faces its +x; the robot faces back
    yaw = float(np.arctan2(facing[1], facing[0]))
    return float(x), float(y), yaw


def top_down_grasp(world: SimWorld, name: str) -> Pose:
    """World pose of the grasp centre for a vertical grasp across the object's narrow side."""
    obj = world.get(name)
    low, high = obj.spec.bounds()
    size = high - low
    closing = obj.pose.rotation[:, 1 if size[1] <= size[0] else 0]
    bottom = obj.pose.position[2] + low[2]
    return top_down_grasp_pose(obj.pose.apply((low + high) / 2), bottom, bottom + size[2], closing)


def look_at(world: SimWorld, point: np.ndarray) -> tuple[float, float]:
    """Pan and tilt (rad) that point the camera's optical axis near `point` (world frame)."""
    base = world.base_pose()
    pan_origin = world.robot.links["pan_link"].entity_pose.p
    local = base.rotation.T @ (np.asarray(point) - np.asarray(pan_origin))
    pan = float(np.arctan2(local[1], local[0]))
    tilt = float(np.arctan2(local[2] - 0.13, np.hypot(local[0], local[1])))
    return pan, tilt


def seed_with(layout: LayoutConfig, label: str, supports: tuple[str, ...], start: int) -> int:
    """The first seed from `start` whose layout puts an object of class `label` on one of
    `supports` ('table_0', 'shelf_0', 'toolbox_0')."""
    for seed in range(start, start + 10_000):
        if any(p.label == label and p.support in supports for p in sample_layout(seed, layout).movables):
            return seed
    places = " or ".join(supports)
    raise ValueError(f"no layout from seed {start} puts a {label} on {places}: check sim.layout")
