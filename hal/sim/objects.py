"""Objects of the paper's language L, built from primitives and described declaratively.

Every object's frame has its origin at the centre of its footprint on the floor (or on the
surface it rests on), z up; furniture faces +x. Surfaces and containers are given in that
frame so that ground-truth relations can be computed from poses alone.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import sapien

from ..geometry import Pose, primitive_half_extents
from ..language import FURNITURE_CLASSES, MOVABLE_CLASSES
from .robot_model import from_sapien, to_sapien

Shape = Literal["box", "cylinder", "sphere"]
HALF_PI = float(np.pi / 2)


@dataclass(frozen=True)
class Part:
    """One primitive: a box (`size` = half extents), a z-axis cylinder (radius, half length),
    or a sphere (radius), at `xyz` in the object frame."""

    shape: Shape
    size: tuple[float, ...]
    xyz: tuple[float, float, float]
    color: tuple[float, float, float]

    def half_extents(self) -> np.ndarray:
        return primitive_half_extents(self.shape, self.size)


@dataclass(frozen=True)
class Region:
    """An axis-aligned box in the object frame: a support surface (its top at `top`) or the
    inside of a container."""

    center_xy: tuple[float, float]
    half_xy: tuple[float, float]
    bottom: float
    top: float


@dataclass(frozen=True)
class ObjectSpec:
    label: str
    kind: Literal["movable", "furniture"]
    parts: tuple[Part, ...]
    surfaces: tuple[Region, ...] = ()
    container: Region | None = None
    mass: float = 0.3

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned bounds (low, high) of all parts in the object frame."""
        low = np.min([np.asarray(p.xyz) - p.half_extents() for p in self.parts], axis=0)
        high = np.max([np.asarray(p.xyz) + p.half_extents() for p in self.parts], axis=0)
        return low, high

    def footprint_radius(self) -> float:
        low, high = self.bounds()
        return float(np.linalg.norm(np.maximum(np.abs(low[:2]), np.abs(high[:2]))))


PERSON_HAND = (0.43, -0.25, 1.1)  # the person's open hand, in the person's frame
WOOD = (0.55, 0.38, 0.22)
DARK = (0.08, 0.08, 0.09)
METAL = (0.62, 0.64, 0.67)


def _legs(half_x: float, half_y: float, height: float, thickness: float, color) -> tuple[Part, ...]:
    half = (thickness, thickness, height / 2)
    return tuple(
        Part("box", half, (sx * half_x, sy * half_y, height / 2), color) for sx in (-1, 1) for sy in (-1, 1)
    )


SPECS: dict[str, ObjectSpec] = {
    "cup": ObjectSpec(
        "cup",
        "movable",
        (
            Part("cylinder", (0.04, 0.05), (0, 0, 0.05), (0.85, 0.15, 0.12)),
            Part("box", (0.008, 0.006, 0.028), (0.046, 0, 0.055), (0.85, 0.15, 0.12)),
        ),
        mass=0.2,
    ),
    "spray_bottle": ObjectSpec(
        "spray_bottle",
        "movable",
        (
            Part("box", (0.03, 0.045, 0.08), (0, 0, 0.08), (0.15, 0.55, 0.85)),
            Part("cylinder", (0.013, 0.02), (0, 0, 0.18), (0.95, 0.95, 0.95)),
            Part("box", (0.035, 0.018, 0.018), (0.01, 0, 0.215), (0.95, 0.95, 0.95)),
        ),
        mass=0.4,
    ),
    "hammer": ObjectSpec(
        "hammer",
        "movable",
        (
            Part("box", (0.15, 0.013, 0.013), (0, 0, 0.013), (0.60, 0.42, 0.20)),
            Part("box", (0.016, 0.055, 0.018), (0.14, 0, 0.018), METAL),
        ),
        mass=0.5,
    ),
    "screwdriver": ObjectSpec(
        "screwdriver",
        "movable",
        (
            Part("box", (0.05, 0.015, 0.015), (-0.05, 0, 0.015), (0.95, 0.80, 0.10)),
            Part("box", (0.06, 0.004, 0.004), (0.06, 0, 0.015), METAL),
        ),
        mass=0.15,
    ),
    "spanner": ObjectSpec(
        "spanner",
        "movable",
        (
            Part("box", (0.10, 0.012, 0.005), (0, 0, 0.005), METAL),
            Part("box", (0.02, 0.024, 0.005), (0.11, 0, 0.005), METAL),
            Part("box", (0.02, 0.024, 0.005), (-0.11, 0, 0.005), METAL),
        ),
        mass=0.2,
    ),
    "brush": ObjectSpec(
        "brush",
        "movable",
        (
            Part("box", (0.10, 0.014, 0.012), (-0.05, 0, 0.012), (0.20, 0.65, 0.25)),
            Part("box", (0.05, 0.03, 0.025), (0.10, 0, 0.025), (0.92, 0.85, 0.55)),
        ),
        mass=0.2,
    ),
    "table": ObjectSpec(
        "table",
        "furniture",
        (
            Part("box", (0.3, 0.6, 0.02), (0, 0, 0.73), WOOD),
            *_legs(0.25, 0.55, 0.71, 0.025, WOOD),
        ),
        surfaces=(Region((0.1, 0), (0.19, 0.55), 0.75, 0.75),),
    ),  # the front, within the arm's reach
    "shelf": ObjectSpec(
        "shelf",
        "furniture",
        (
            Part("box", (0.175, 0.015, 0.6), (0, 0.415, 0.6), WOOD),
            Part("box", (0.175, 0.015, 0.6), (0, -0.415, 0.6), WOOD),
            Part("box", (0.01, 0.43, 0.6), (-0.185, 0, 0.6), WOOD),
            Part("box", (0.175, 0.4, 0.012), (0, 0, 0.438), WOOD),
            Part("box", (0.175, 0.4, 0.012), (0, 0, 0.838), WOOD),
            Part("box", (0.175, 0.4, 0.012), (0, 0, 1.19), WOOD),
        ),
        surfaces=(Region((0.0, 0), (0.14, 0.36), 0.45, 0.45), Region((0.0, 0), (0.14, 0.36), 0.85, 0.85)),
    ),
    "toolbox": ObjectSpec(
        "toolbox",
        "furniture",
        (
            Part("box", (0.22, 0.13, 0.006), (0, 0, 0.006), (0.80, 0.10, 0.08)),
            Part("box", (0.22, 0.006, 0.09), (0, 0.124, 0.09), (0.80, 0.10, 0.08)),
            Part("box", (0.22, 0.006, 0.09), (0, -0.124, 0.09), (0.80, 0.10, 0.08)),
            Part("box", (0.006, 0.13, 0.09), (0.214, 0, 0.09), (0.80, 0.10, 0.08)),
            Part("box", (0.006, 0.13, 0.09), (-0.214, 0, 0.09), (0.80, 0.10, 0.08)),
        ),
        container=Region((0, 0), (0.205, 0.115), 0.012, 0.18),
    ),
    "person": ObjectSpec(
        "person",
        "furniture",
        (
            Part("box", (0.06, 0.08, 0.42), (0, 0.1, 0.42), (0.15, 0.18, 0.35)),
            Part("box", (0.06, 0.08, 0.42), (0, -0.1, 0.42), (0.15, 0.18, 0.35)),
            Part("box", (0.11, 0.2, 0.3), (0, 0, 1.14), (0.85, 0.55, 0.20)),
            Part("sphere", (0.11,), (0, 0, 1.57), (0.90, 0.72, 0.58)),
            Part("box", (0.04, 0.04, 0.27), (0, 0.25, 1.15), (0.85, 0.55, 0.20)),
            Part("box", (0.2, 0.04, 0.04), (0.2, -0.25, 1.1), (0.85, 0.55, 0.20)),
            Part("sphere", (0.05,), PERSON_HAND, (0.90, 0.72, 0.58)),
        ),
    ),
    "chair": ObjectSpec(
        "chair",
        "furniture",
        (
            Part("box", (0.22, 0.22, 0.025), (0, 0, 0.45), (0.25, 0.30, 0.55)),
            Part("box", (0.02, 0.22, 0.25), (-0.2, 0, 0.73), (0.25, 0.30, 0.55)),
            *_legs(0.19, 0.19, 0.43, 0.02, DARK),
        ),
    ),
    "tv_monitor": ObjectSpec(
        "tv_monitor",
        "furniture",
        (
            Part("box", (0.15, 0.12, 0.01), (0, 0, 0.01), DARK),
            Part("box", (0.02, 0.02, 0.45), (0, 0, 0.46), DARK),
            Part("box", (0.03, 0.42, 0.26), (0.02, 0, 1.15), DARK),
            Part("box", (0.002, 0.39, 0.23), (0.051, 0, 1.15), (0.10, 0.22, 0.45)),
        ),
    ),
    "door": ObjectSpec(
        "door",
        "furniture",
        (
            Part("box", (0.02, 0.45, 1.0), (0, 0, 1.0), (0.45, 0.30, 0.18)),
            Part("box", (0.03, 0.06, 0.012), (0.04, -0.35, 1.0), METAL),
        ),
    ),
}
assert {s.label for s in SPECS.values() if s.kind == "movable"} == set(MOVABLE_CLASSES)
assert {s.label for s in SPECS.values() if s.kind == "furniture"} == set(FURNITURE_CLASSES)
TOOLBOX_LID_HALF = (0.22, 0.13, 0.006)
TOOLBOX_LID_OPEN = 1.9  # rad
TOOLBOX_HINGE = (0.0, TOOLBOX_LID_HALF[1], 0.18 + TOOLBOX_LID_HALF[2])  # in the toolbox's frame; axis x
TOOLBOX_HANDLE = Part("box", (0.05, 0.012, 0.012), (0, -TOOLBOX_LID_HALF[1] + 0.02, 0.018), DARK)  # lid frame


@dataclass
class SimObject:
    """A built object: its spec, its physical body and the entity ids that render it."""

    name: str
    spec: ObjectSpec
    body: sapien.physx.PhysxRigidBodyComponent | sapien.physx.PhysxArticulation
    entity_ids: tuple[int, ...]
    lid: sapien.physx.PhysxArticulationJoint | None = None

    @property
    def label(self) -> str:
        return self.spec.label

    @property
    def pose(self) -> Pose:
        if isinstance(self.body, sapien.physx.PhysxArticulation):
            return from_sapien(self.body.get_root_pose())
        return from_sapien(self.body.entity_pose)

    def set_pose(self, pose: Pose) -> None:
        if isinstance(self.body, sapien.physx.PhysxArticulation):
            self.body.set_root_pose(to_sapien(pose))
            return
        self.body.entity_pose = to_sapien(pose)
        if isinstance(self.body, sapien.physx.PhysxRigidDynamicComponent) and not self.body.kinematic:
            self.body.set_linear_velocity([0, 0, 0])
            self.body.set_angular_velocity([0, 0, 0])


def _add_part(builder, part: Part, collision: bool) -> None:
    material = sapien.render.RenderMaterial(base_color=[*part.color, 1.0], roughness=0.7)
    if part.shape == "box":
        pose = sapien.Pose(part.xyz)
        builder.add_box_visual(pose, part.size, material)
        if collision:
            builder.add_box_collision(pose, part.size)
    elif part.shape == "cylinder":  # SAPIEN cylinders run along x: turn them to z
        pose = sapien.Pose(part.xyz, [np.cos(HALF_PI / 2), 0, -np.sin(HALF_PI / 2), 0])
        builder.add_cylinder_visual(pose, part.size[0], part.size[1], material)
        if collision:
            builder.add_cylinder_collision(pose, part.size[0], part.size[1])
    else:
        pose = sapien.Pose(part.xyz)
        builder.add_sphere_visual(pose, part.size[0], material)
        if collision:
            builder.add_sphere_collision(pose, part.size[0])


def build_object(scene: sapien.Scene, spec: ObjectSpec, name: str) -> SimObject:
    """Build `spec` into `scene`: movables are dynamic, furniture kinematic (moved on reset),
    the toolbox an articulation whose lid turns on a hinge."""
    if spec.label == "toolbox":
        return _build_toolbox(scene, spec, name)
    builder = scene.create_actor_builder()
    for part in spec.parts:
        _add_part(builder, part, collision=True)
    if spec.kind == "movable":
        low, high = spec.bounds()
        builder.set_mass_and_inertia(spec.mass, sapien.Pose((low + high) / 2), np.full(3, spec.mass * 0.002))
        entity = builder.build(name=name)
    else:
        entity = builder.build_kinematic(name=name)
    body = entity.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)
    return SimObject(name, spec, body, (entity.per_scene_id,))


def _build_toolbox(scene: sapien.Scene, spec: ObjectSpec, name: str) -> SimObject:
    builder = scene.create_articulation_builder()
    body = builder.create_link_builder()
    body.set_name(f"{name}_body")
    for part in spec.parts:
        _add_part(body, part, collision=True)
    lid = builder.create_link_builder(body)
    lid.set_name(f"{name}_lid")
    lid.set_joint_name(f"{name}_hinge")
    # hinge along x at the back top edge; negative angles lift the lid
    lid.set_joint_properties(
        "revolute",
        [[-TOOLBOX_LID_OPEN, 0.0]],
        sapien.Pose(list(TOOLBOX_HINGE)),
        sapien.Pose([0, TOOLBOX_LID_HALF[1], 0]),
        friction=0.0,
        damping=0.5,
    )
    _add_part(lid, Part("box", TOOLBOX_LID_HALF, (0, 0, 0), (0.80, 0.10, 0.08)), collision=True)
    _add_part(lid, TOOLBOX_HANDLE, collision=True)
    articulation = builder.build(fix_root_link=True)
    articulation.set_name(name)
    hinge = articulation.get_active_joints()[0]
    hinge.set_drive_properties(50.0, 5.0, 100.0, "acceleration")
    ids = tuple(link.entity.per_scene_id for link in articulation.get_links())
    return SimObject(name, spec, articulation, ids, lid=hinge)
