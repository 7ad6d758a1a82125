"""Randomised viewpoints in the simulated lab, for detector renders and the grounding benchmark:
the base parked in front of a piece of furniture, the head pointed at it with jitter, and
optionally an object held up in front of the camera. Simulation set-up only."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vigil.config import check
from vigil.hal.geometry import Pose
from vigil.hal.kinematics import ARM_JOINTS
from vigil.hal.language import PERSON, TOOL_CLASSES, TOOLBOX
from vigil.hal.sim.layout import Layout
from vigil.hal.sim.objects import TOOLBOX_LID_OPEN
from vigil.hal.sim.robot_model import HEAD_JOINTS
from vigil.hal.sim.staging import look_at
from vigil.hal.sim.world import SimWorld

ROBOT_RADIUS = 0.35  # m kept clear of every furniture footprint
SHOW_ARM = (0.0, 0.5, 0.6, 0.0, 0.6, 0.0)  # arm joints that hold the gripper in the camera's view
SHOW_TILT = -0.4  # rad; head tilt that sees the gripper in that pose
TARGETS = ("table_0", "shelf_0", TOOLBOX, "chair_0", PERSON, "tv_monitor_0", "door_0")


@dataclass(frozen=True)
class ViewConfig:
    distance: tuple[float, float] = (0.9, 2.2)  # m from the target's centre to the base
    bearing_deg: float = 50.0  # largest angle off the target's facing direction
    yaw_jitter_deg: float = 10.0
    pan_jitter_deg: float = 8.0
    tilt_jitter_deg: float = 6.0
    tries: int = 40
    lid_open: float = 0.5  # probability that the toolbox lid is open
    # m from a movable item to the base, in views of the item itself (where a grasp or a check
    # of it looks from) and of the item in the person's hand
    item_distance: tuple[float, float] = (0.6, 1.4)
    # m from an item lying on the floor (as a slip from the hand leaves it) to the base, in views
    # of it: a search for a dropped item sees it from across the floor
    floor_distance: tuple[float, float] = (0.6, 2.5)

    def __post_init__(self) -> None:
        check(0.3 <= self.distance[0] < self.distance[1],
              f"distance: {self.distance}: need 0.3 <= min < max")
        check(0.0 <= self.lid_open <= 1.0, f"lid_open: {self.lid_open} is outside [0, 1]")
        check(self.tries >= 1, "tries must be >= 1")
        for name in ("item_distance", "floor_distance"):
            low, high = getattr(self, name)
            check(0.3 <= low < high, f"{name}: {(low, high)}: need 0.3 <= min < max")


def _clear(world: SimWorld, x: float, y: float) -> bool:
    half = world.config.sim.layout.room_size / 2 - ROBOT_RADIUS
    if abs(x) > half or abs(y) > half:
        return False
    for name in world.layout.furniture:
        obj = world.objects[name]
        local = obj.pose.inverse().apply(np.array([x, y, 0.0]))
        low, high = obj.spec.bounds()
        if np.all(local[:2] > low[:2] - ROBOT_RADIUS) and np.all(local[:2] < high[:2] + ROBOT_RADIUS):
            return False
    return True


def target_point(world: SimWorld, name: str) -> np.ndarray:
    """The centre of the object's bounds in the world frame."""
    obj = world.objects[name]
    low, high = obj.spec.bounds()
    return obj.pose.apply((low + high) / 2)


def place_view(world: SimWorld, target: str, rng: np.random.Generator, config: ViewConfig) -> bool:
    """Park the base in front of `target`, facing it, and point the head at it (with jitter);
    False when no free spot was found."""
    return _view_from(world, target, target_point(world, target), rng, config, config.distance)


def place_item_view(world: SimWorld, item: str, support: str, rng: np.random.Generator,
                    config: ViewConfig) -> bool:
    """Park the base near `item`, on the side its `support` faces, and point the head at the
    item: the close view a grasp or a postcondition check of it has."""
    return _view_from(world, support, target_point(world, item), rng, config, config.item_distance)


def drop_on_floor(world: SimWorld, item: str, rng: np.random.Generator, config: ViewConfig) -> bool:
    """Let `item` fall onto a clear spot of the floor at a random heading, upright or on its
    side, and settle there, as a slip from the hand leaves it; False when no clear spot was found."""
    obj = world.objects[item]
    low, high = obj.spec.bounds()
    half = world.config.sim.layout.room_size / 2
    for _ in range(config.tries):
        x, y = rng.uniform(-half, half, 2)
        if not _clear(world, float(x), float(y)):
            continue
        roll = float(rng.choice([0.0, np.pi / 2]))
        world.grasp.release()
        obj.set_pose(Pose.from_xyz_rpy([x, y, float(np.max(high - low)) / 2 + 0.01],
                                       (roll, 0.0, rng.uniform(-np.pi, np.pi))) @ Pose(-(low + high) / 2))
        world.step(int(0.5 / world.dt))
        return True
    return False


def place_floor_view(world: SimWorld, item: str, rng: np.random.Generator, config: ViewConfig) -> bool:
    """Drop `item` on the floor and park the base `floor_distance` from it, the head on it."""
    return (drop_on_floor(world, item, rng, config)
            and _view_from(world, item, target_point(world, item), rng, config, config.floor_distance))


def hand_to_person(world: SimWorld, item: str) -> None:
    """Put `item` in the person's open hand, as a finished hand-over leaves it (set-up only)."""
    obj = world.objects[item]
    world.grasp.release()
    obj.body.kinematic = True
    low, high = obj.spec.bounds()
    obj.set_pose(world.person_hand() @ Pose(-(low + high) / 2 + [0.0, 0.0, 0.05]))
    world.person_holds = obj


def _view_from(world: SimWorld, facing_of: str, point: np.ndarray, rng: np.random.Generator,
               config: ViewConfig, distances: tuple[float, float]) -> bool:
    """Park the base `distances` from `point`, within `bearing_deg` of the direction `facing_of`
    faces, clear of the furniture, and point the head at `point` (with jitter)."""
    obj = world.objects[facing_of]
    facing = float(np.arctan2(obj.pose.rotation[1, 0], obj.pose.rotation[0, 0]))
    for _ in range(config.tries):
        bearing = facing + np.deg2rad(rng.uniform(-config.bearing_deg, config.bearing_deg))
        distance = rng.uniform(*distances)
        x, y = point[:2] + distance * np.array([np.cos(bearing), np.sin(bearing)])
        if not _clear(world, x, y):
            continue
        yaw = float(np.arctan2(point[1] - y, point[0] - x))
        yaw += float(np.deg2rad(rng.uniform(-1, 1) * config.yaw_jitter_deg))
        world.set_base_pose(float(x), float(y), yaw)
        world.robot.teleport(ARM_JOINTS, world.config.arm.home)
        pan, tilt = look_at(world, point)
        pan += np.deg2rad(rng.uniform(-1, 1) * config.pan_jitter_deg)
        tilt += np.deg2rad(rng.uniform(-1, 1) * config.tilt_jitter_deg)
        point_head(world, pan, tilt)
        return True
    return False


def point_head(world: SimWorld, pan: float, tilt: float) -> None:
    """Set the head within its limits and hold it there."""
    limits = world.config.pan_tilt
    pan = float(np.clip(pan, *np.deg2rad(limits.pan_limits_deg)))
    tilt = float(np.clip(tilt, *np.deg2rad(limits.tilt_limits_deg)))
    world.robot.teleport(HEAD_JOINTS, (pan, tilt))
    world.robot.set_targets(HEAD_JOINTS, (pan, tilt))
    world.step(1)


def hold_in_view(world: SimWorld, name: str) -> None:
    """Raise the arm into the camera's view and put `name` between the finger pads."""
    world.robot.teleport(ARM_JOINTS, SHOW_ARM)
    world.robot.set_targets(ARM_JOINTS, SHOW_ARM)
    point_head(world, 0.0, SHOW_TILT)
    grasp = world.grasp_frame()
    obj = world.objects[name]
    low, high = obj.spec.bounds()
    world.grasp.release()
    obj.set_pose(grasp @ Pose(-(low + high) / 2))
    world.grasp.attach(obj, grasp)
    world.step(1)


def put_inside(world: SimWorld, name: str, container: str, rng: np.random.Generator) -> None:
    """Lay `name` in `container` along its long side at a random spot, and let it settle."""
    box = world.objects[container]
    region = box.spec.container
    low, high = world.objects[name].spec.bounds()
    slack = np.maximum(0.0, np.asarray(region.half_xy) - np.maximum(np.abs(low[:2]), np.abs(high[:2])))
    xy = np.asarray(region.center_xy) + rng.uniform(-slack, slack)
    yaw = float(rng.choice([0.0, np.pi]))
    local = Pose.from_xyz_rpy((*xy, region.bottom + 0.002 - low[2]), (0.0, 0.0, yaw))
    world.objects[name].set_pose(box.pose @ local)
    world.step(int(0.25 / world.dt))


def tools_outside(layout: Layout, container: str) -> list[str]:
    """Names of the layout's tools that do not rest in `container`."""
    return [p.name for p in layout.movables if p.label in TOOL_CLASSES and p.support != container]


def fill_toolbox(world: SimWorld, layout: Layout, rng: np.random.Generator, fraction: float) -> None:
    """With probability `fraction`, move one of the tools outside the toolbox into it (the
    grounding benchmark's toolbox views). Draws nothing from `rng` at fraction 0."""
    tools = tools_outside(layout, TOOLBOX)
    if fraction > 0.0 and tools and rng.random() < fraction:
        put_inside(world, tools[int(rng.integers(len(tools)))], TOOLBOX, rng)


def set_random_lid(world: SimWorld, rng: np.random.Generator, config: ViewConfig) -> None:
    world.set_lid(TOOLBOX_LID_OPEN if rng.random() < config.lid_open else 0.0)
    world.step(1)
