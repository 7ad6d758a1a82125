"""Seeded layouts of the lab: where furniture stands, which objects rest where, robot start.

Pure numpy: the same seed and config give the same layout, with no simulator involved.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry import Pose
from ..language import FURNITURE_CLASSES, MOVABLE_CLASSES, TOOL_CLASSES, TOOLBOX
from .config import LayoutConfig
from .objects import SPECS, ObjectSpec, Region

WALL_OFFSETS = (-1.6, 0.0, 1.6)  # slot centres along each wall, m from the wall's middle
FURNITURE_ORDER = tuple(c for c in FURNITURE_CLASSES if c != "door")  # in wall slots; the door is in a wall
ROBOT_RADIUS = 0.35
PLACEMENT_TRIES = 60


@dataclass(frozen=True)
class Placement:
    """A movable object resting on `support` (a furniture name), region index `region`
    (-1: inside the container), at `pose` in the world frame."""

    name: str
    label: str
    support: str
    region: int
    pose: Pose


@dataclass(frozen=True)
class Layout:
    furniture: dict[str, Pose]
    movables: tuple[Placement, ...]
    robot: tuple[float, float, float]  # x, y, yaw

    @property
    def active_names(self) -> tuple[str, ...]:
        return (*self.furniture, *(p.name for p in self.movables))


def movable_inventory(config: LayoutConfig) -> tuple[str, ...]:
    """Names of every movable instance a world must build to realise any layout."""
    copies = 1 + config.distractors_max
    return tuple(f"{label}_{k}" for label in MOVABLE_CLASSES for k in range(copies))


def furniture_inventory() -> tuple[str, ...]:
    return (*(f"{label}_0" for label in FURNITURE_ORDER), "door_0")


def _wall_slot(wall: int, offset: float, inset: float, half_room: float) -> tuple[float, float, float]:
    """(x, y, yaw facing the room centre) of a slot `inset` metres in from wall `wall`."""
    yaw = wall * np.pi / 2 + np.pi  # wall 0 is +x; furniture there faces -x
    normal = np.array([np.cos(wall * np.pi / 2), np.sin(wall * np.pi / 2)])
    along = np.array([-normal[1], normal[0]])
    xy = normal * (half_room - inset) + along * offset
    return float(xy[0]), float(xy[1]), float(yaw)


def _depth(spec: ObjectSpec) -> float:
    low, high = spec.bounds()
    return float(max(-low[0], high[0]))


def _place_furniture(rng: np.random.Generator, config: LayoutConfig) -> dict[str, Pose]:
    half_room = config.room_size / 2
    slots = [(w, o) for w in range(4) for o in WALL_OFFSETS]
    order = rng.permutation(len(slots))
    furniture: dict[str, Pose] = {}
    yaw_jitter = np.deg2rad(config.yaw_jitter_deg)
    for label, slot_index in zip(FURNITURE_ORDER, order, strict=False):
        wall, offset = slots[slot_index]
        offset += rng.uniform(-config.furniture_jitter, config.furniture_jitter)
        inset = _depth(SPECS[label]) + 0.05 + rng.uniform(0, config.furniture_jitter)
        x, y, yaw = _wall_slot(wall, offset, inset, half_room)
        yaw += rng.uniform(-1, 1) * yaw_jitter
        furniture[f"{label}_0"] = Pose.from_xyz_rpy((x, y, 0.0), (0, 0, yaw))
    wall, offset = slots[order[len(FURNITURE_ORDER)]]
    x, y, yaw = _wall_slot(wall, offset, 0.02, half_room)
    furniture["door_0"] = Pose.from_xyz_rpy((x, y, 0.0), (0, 0, yaw))
    return furniture


def _supports_for(label: str) -> tuple[tuple[str, int], ...]:
    supports = [("table_0", 0), ("shelf_0", 0), ("shelf_0", 1)]
    if label in TOOL_CLASSES:
        supports.append((TOOLBOX, -1))
    return tuple(supports)


def _region(support: str, index: int) -> Region:
    spec = SPECS[support.rsplit("_", 1)[0]]
    region = spec.container if index < 0 else spec.surfaces[index]
    assert region is not None
    return region


def _aligned(spec: ObjectSpec, region: Region) -> tuple[float, np.ndarray]:
    """The yaw (up to a half turn) that lays the object's long side along the region's long
    side, and the slack left for its centre."""
    low, high = spec.bounds()
    half = np.maximum(np.abs(low[:2]), np.abs(high[:2]))
    along = (region.half_xy[0] >= region.half_xy[1]) == (half[0] >= half[1])
    return (0.0 if along else np.pi / 2), np.asarray(region.half_xy) - (half if along else half[::-1])


def _place_movable(
    rng: np.random.Generator, name: str, label: str, furniture: dict[str, Pose], placed: list[Placement]
) -> Placement | None:
    spec = SPECS[label]
    radius = spec.footprint_radius()
    supports = _supports_for(label)
    for _ in range(PLACEMENT_TRIES):
        support, index = supports[rng.integers(len(supports))]
        region = _region(support, index)
        slack = np.asarray(region.half_xy) - radius
        aligned = index < 0 or bool(np.any(slack <= 0))  # too long to turn freely: lay it lengthwise
        if aligned:
            base_yaw, slack = _aligned(spec, region)
        if np.any(slack <= 0):
            continue
        local_xy = np.asarray(region.center_xy) + rng.uniform(-slack, slack)
        local_yaw = base_yaw + rng.choice([0.0, np.pi]) if aligned else rng.uniform(-np.pi, np.pi)
        local = Pose.from_xyz_rpy((*local_xy, region.bottom + 0.001), (0, 0, local_yaw))
        pose = furniture[support] @ local
        clear = all(
            np.linalg.norm(pose.position[:2] - p.pose.position[:2])
            > radius + SPECS[p.label].footprint_radius() + 0.02
            for p in placed
            if p.support == support and p.region == index
        )
        if clear:
            return Placement(name, label, support, index, pose)
    return None


def _robot_start(rng: np.random.Generator, config: LayoutConfig, furniture: dict[str, Pose]):
    free = config.room_size / 2 - 2.0
    for _ in range(PLACEMENT_TRIES):
        x, y = rng.uniform(-free, free, size=2)
        if all(
            np.hypot(x - p.position[0], y - p.position[1])
            > SPECS[n.rsplit("_", 1)[0]].footprint_radius() + ROBOT_RADIUS
            for n, p in furniture.items()
        ):
            return float(x), float(y), float(rng.uniform(-np.pi, np.pi))
    return 0.0, 0.0, float(rng.uniform(-np.pi, np.pi))


def sample_layout(seed: int, config: LayoutConfig) -> Layout:
    """The layout for `seed`: furniture along the walls, movables on surfaces, robot start."""
    rng = np.random.default_rng(seed)
    furniture = _place_furniture(rng, config)
    required = list(dict.fromkeys(config.require))
    count = max(len(required), int(rng.integers(config.movable_min, config.movable_max + 1)))
    others = [c for c in MOVABLE_CLASSES if c not in required]
    labels = required + list(rng.choice(others, size=count - len(required), replace=False))
    labels += list(rng.choice(MOVABLE_CLASSES, size=int(rng.integers(0, config.distractors_max + 1))))
    used: dict[str, int] = {}
    placed: list[Placement] = []
    for label in labels:
        name = f"{label}_{used.get(label, 0)}"
        placement = _place_movable(rng, name, str(label), furniture, placed)
        if placement is not None:
            used[label] = used.get(label, 0) + 1
            placed.append(placement)
    return Layout(furniture, tuple(placed), _robot_start(rng, config, furniture))
