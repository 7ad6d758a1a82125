"""Faults a simulated world can suffer, for the execution monitor's experiments: the held
object slips, an object is pushed aside, the person walks elsewhere. Ground truth is used to
make them happen, never to detect them."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..geometry import Pose
from ..language import PERSON
from .objects import SPECS
from .world import SimWorld


def slip_after(world: SimWorld, seconds: float) -> Callable[[], bool]:
    """Arm a slip: `seconds` of simulated time from now, whatever the gripper holds falls.
    Returns a function telling whether it has fallen yet."""
    at = world.time + seconds
    fallen: list[str] = []

    def hook() -> None:
        if not fallen and world.time >= at and world.grasp.held is not None:
            fallen.append(world.grasp.held.name)
            world.grasp.release()

    world.add_pre_step(hook)
    return lambda: bool(fallen)


def _footprint(obj, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """World-frame (x, y) bounds of the object's extent at `pose`."""
    low, high = obj.spec.bounds()
    corners = pose.apply(np.array([[x, y, 0.0] for x in (low[0], high[0]) for y in (low[1], high[1])]))
    return corners[:, :2].min(axis=0), corners[:, :2].max(axis=0)


def push_aside(world: SimWorld, name: str, distance: float, rng: np.random.Generator,
               margin: float = 0.05, spacing: float = 0.08) -> np.ndarray:
    """Slide `name` across its support by `distance` (m) in a random direction, to a spot where
    its whole footprint stays `margin` inside the support's (an object pushed over the edge
    would fall) and `spacing` clear of the other objects (one jammed against another is
    clutter, a fault of its own); returns the shift, zero when no such spot was found."""
    obj = world.get(name)
    support = next(p.support for p in world.layout.movables if p.name == name)
    furniture = world.objects[support]
    low, high = furniture.spec.bounds()
    others = [_footprint(other, other.pose)
              for other in (world.get(p.name) for p in world.layout.movables) if other.name != name]
    for _ in range(40):
        angle = rng.uniform(-np.pi, np.pi)
        shift = distance * np.array([np.cos(angle), np.sin(angle), 0.0])
        target = Pose(obj.pose.position + shift, obj.pose.quaternion)
        area = _footprint(obj, furniture.pose.inverse() @ target)
        on_support = np.all(area[0] > low[:2] + margin) and np.all(area[1] < high[:2] - margin)
        spot = _footprint(obj, target)
        apart = all(np.any(spot[0] > o_high + spacing) or np.any(o_low > spot[1] + spacing)
                    for o_low, o_high in others)
        if on_support and apart:
            obj.set_pose(Pose(target.position + [0.0, 0.0, 0.005], target.quaternion))
            world.step(int(0.2 / world.dt))
            return shift
    return np.zeros(3)


def move_person(world: SimWorld, distance: float, rng: np.random.Generator) -> Pose:
    """Walk the person `distance` (m) sideways along the wall it stands by, to a spot clear of
    the other furniture and the robot; returns the new pose."""
    person = world.objects[PERSON]
    start = person.pose
    radius = SPECS["person"].footprint_radius()
    half_room = world.config.sim.layout.room_size / 2 - radius
    for sign in rng.permutation([-1.0, 1.0]):
        pose = start @ Pose((0.0, sign * distance, 0.0))
        x, y = pose.position[:2]
        clear = all(
            np.hypot(x - p.position[0], y - p.position[1])
            > radius + SPECS[n.rsplit("_", 1)[0]].footprint_radius()
            for n, p in world.layout.furniture.items() if n != PERSON
        ) and np.hypot(x - world.base_pose().position[0], y - world.base_pose().position[1]) > radius + 0.5
        if abs(x) < half_room and abs(y) < half_room and clear:
            person.set_pose(pose)
            return pose
    return start
