"""The robot's own body in its camera's frames (a self filter): the visual shapes of the robot
description, posed by forward kinematics from the joint readings, ray-cast into a depth image of
the model. Pixels whose measured depth matches the model's are the robot; nearer ones are
something in front of it. Perception leaves the robot's pixels out of every object."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .config import BodyFilterConfig
from .geometry import Pose, primitive_half_extents
from .kinematics import ARM_JOINTS, FINGER_JOINTS, KinematicChain, robot_urdf, urdf_origin
from .types import Intrinsics

if TYPE_CHECKING:
    from .interfaces import Robot

ROOT_LINK = "base_link"
NEAREST_Z = 0.02  # m; bounding boxes are cut at this depth before they are projected
CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=np.float64)
EDGES = [(i, j) for i in range(8) for j in range(i + 1, 8) if (i ^ j) in (1, 2, 4)]  # the box's 12 edges


@dataclass(frozen=True)
class BodyState:
    """Where the robot is: its base in the world and its joint values by URDF joint name."""

    base: Pose
    joints: Mapping[str, float]


@dataclass(frozen=True)
class BodyShape:
    """One visual primitive of a link, centred on `origin` (4x4, link from shape): a box
    (`size` = half extents), a cylinder along z (radius, half length) or a sphere (radius)."""

    link: str
    kind: str
    size: tuple[float, ...]
    origin: np.ndarray

    def half_extents(self) -> np.ndarray:
        """Half extents of the shape's bounding box in its own frame."""
        return primitive_half_extents(self.kind, self.size)

    def entry_depth(self, start: np.ndarray, rays: np.ndarray) -> np.ndarray:
        """Ray parameter where each ray `start + t * rays[i]` (shape frame) first enters the
        shape, inf where it misses."""
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if self.kind == "box":
                return _box_entry(start, rays, self.half_extents())
            if self.kind == "cylinder":
                return _cylinder_entry(start, rays, *self.size)
            return _sphere_entry(start, rays, self.size[0])


def _box_entry(start: np.ndarray, rays: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Slab test against the box [-half, half]."""
    t1, t2 = (-half - start) / rays, (half - start) / rays
    near = np.minimum(t1, t2).max(axis=1)
    far = np.maximum(t1, t2).min(axis=1)
    return np.where((far >= near) & (far > 0), np.maximum(near, 0.0), np.inf)


def _sphere_entry(start: np.ndarray, rays: np.ndarray, radius: float) -> np.ndarray:
    a = (rays * rays).sum(axis=1)
    b = rays @ start
    disc = b * b - a * (start @ start - radius * radius)
    root = np.sqrt(np.maximum(disc, 0.0))
    near, far = (-b - root) / a, (-b + root) / a
    return np.where((disc >= 0) & (far > 0), np.maximum(near, 0.0), np.inf)


def _cylinder_entry(start: np.ndarray, rays: np.ndarray, radius: float, half_length: float) -> np.ndarray:
    """The nearer of the side wall's and the end caps' first hits."""
    a = (rays[:, :2] ** 2).sum(axis=1)
    b = rays[:, :2] @ start[:2]
    disc = b * b - a * (start[:2] @ start[:2] - radius * radius)
    side = (-b - np.sqrt(np.maximum(disc, 0.0))) / a
    on_side = (disc >= 0) & (side > 0) & (np.abs(start[2] + side * rays[:, 2]) <= half_length)
    best = np.where(on_side, side, np.inf)
    for end in (-half_length, half_length):
        t = (end - start[2]) / rays[:, 2]
        hit = start[:2] + t[:, None] * rays[:, :2]
        on_cap = (t > 0) & ((hit * hit).sum(axis=1) <= radius * radius)
        best = np.where(on_cap, np.minimum(best, t), best)
    return best


def primitive(geometry: ET.Element) -> tuple[str, tuple[float, ...]] | None:
    """(kind, size) of a URDF box, cylinder or sphere, as `BodyShape` holds it; None otherwise."""
    box, cylinder, sphere = geometry.find("box"), geometry.find("cylinder"), geometry.find("sphere")
    if box is not None:
        return "box", tuple(float(v) / 2 for v in box.get("size").split())
    if cylinder is not None:
        return "cylinder", (float(cylinder.get("radius")), float(cylinder.get("length")) / 2)
    if sphere is not None:
        return "sphere", (float(sphere.get("radius")),)
    return None


def link_shapes(urdf: str | Path, links: tuple[str, ...]) -> list[BodyShape]:
    """The visual primitives of `links` (meshes are skipped)."""
    by_name = {link.get("name"): link for link in ET.parse(urdf).getroot().iter("link")}
    missing = [name for name in links if name not in by_name]
    if missing:
        raise ValueError(f"body_filter.links: {missing} are not links of {urdf}")
    shapes = []
    for name in links:
        for visual in by_name[name].iter("visual"):
            found = primitive(visual.find("geometry"))
            if found is not None:
                shapes.append(BodyShape(name, *found, urdf_origin(visual).matrix()))
    return shapes


class BodyModel:
    """The robot's shapes on the configured links, posed from `read_state()`: their depth image
    and the pixels of a frame that are the robot."""

    def __init__(self, urdf: str | Path, config: BodyFilterConfig,
                 read_state: Callable[[], BodyState]) -> None:
        self.config = config
        self.read_state = read_state
        self.shapes = link_shapes(urdf, config.links)
        self.chains = {link: KinematicChain.from_urdf(urdf, ROOT_LINK, link) for link in config.links}

    def link_poses(self, state: BodyState) -> dict[str, np.ndarray]:
        """World-from-link transform (4x4) of every configured link."""
        poses, base = {}, state.base.matrix()
        for link, chain in self.chains.items():
            missing = [name for name in chain.names if name not in state.joints]
            if missing:
                raise ValueError(f"the body state has no value for joints {missing}")
            poses[link] = base @ chain.frames([state.joints[name] for name in chain.names])[1]
        return poses

    def depth_image(self, camera: Pose, intrinsics: Intrinsics) -> np.ndarray:
        """Depth (z along the optical axis) of the model's nearest surface per pixel; inf where
        no shape is."""
        model = np.full((intrinsics.height, intrinsics.width), np.inf)
        camera_from_world = camera.inverse().matrix()
        poses = self.link_poses(self.read_state())
        for shape in self.shapes:
            camera_from_shape = camera_from_world @ poses[shape.link] @ shape.origin
            rotation, position = camera_from_shape[:3, :3], camera_from_shape[:3, 3]
            (u0, v0), (u1, v1) = _window(CORNERS * shape.half_extents() @ rotation.T + position, intrinsics)
            if u0 >= u1 or v0 >= v1:
                continue
            v, u = np.mgrid[v0:v1, u0:u1]
            # rays through the pixel centres with unit z, so a ray's parameter is its depth
            rays = np.stack([(u.ravel() + 0.5 - intrinsics.cx) / intrinsics.fx,
                             (v.ravel() + 0.5 - intrinsics.cy) / intrinsics.fy, np.ones(u.size)], axis=-1)
            entry = shape.entry_depth(-rotation.T @ position, rays @ rotation)
            model[v0:v1, u0:u1] = np.minimum(model[v0:v1, u0:u1], entry.reshape(u.shape))
        return model

    def mask(self, camera: Pose, intrinsics: Intrinsics, depth: np.ndarray) -> np.ndarray:
        """Pixels where the model is and the measured depth is the model's (within the margin)
        or missing; a nearer return is something in front of the robot."""
        model = self.depth_image(camera, intrinsics)
        return np.isfinite(model) & ((depth <= 0) | (np.abs(depth - model) <= self.config.margin))


def _window(corners: np.ndarray, intrinsics: Intrinsics) -> tuple[tuple[int, int], tuple[int, int]]:
    """The pixels (start, end) that a box with these optical-frame corners can cover: the
    projection of its part beyond `NEAREST_Z` (its corners there and its edges' crossings)."""
    front = corners[:, 2] > NEAREST_Z
    if not front.any():
        return (0, 0), (0, 0)
    crossings = [corners[i] + (NEAREST_Z - corners[i, 2]) / (corners[j, 2] - corners[i, 2])
                 * (corners[j] - corners[i]) for i, j in EDGES if front[i] != front[j]]
    pixels = intrinsics.project(np.concatenate([corners[front], np.reshape(crossings, (-1, 3))]))
    low = np.maximum(np.floor(pixels.min(axis=0)).astype(int), 0)
    high = np.minimum(np.ceil(pixels.max(axis=0)).astype(int) + 1, [intrinsics.width, intrinsics.height])
    return (int(low[0]), int(low[1])), (int(high[0]), int(high[1]))


def attach_self_filter(robot: Robot, config: BodyFilterConfig, base_pose: Callable[[], Pose]) -> None:
    """Give `robot.camera` the body model of the shared robot description, posed from the arm's
    joint and gripper readings and `base_pose()` (the base link in the world)."""
    if not config.enabled:
        return

    def read_state() -> BodyState:
        half_opening = robot.arm.gripper_state().opening / 2
        values = (*robot.arm.joint_positions(), half_opening, half_opening)
        return BodyState(base_pose(), dict(zip(ARM_JOINTS + FINGER_JOINTS, values, strict=True)))

    robot.camera.body = BodyModel(robot_urdf(), config, read_state)
