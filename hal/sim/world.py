"""The SAPIEN lab world: scene, robot, objects of L, seeded resets, stepping and rendering."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

with warnings.catch_warnings():  # SAPIEN warns when it falls back to its bundled libvulkan
    warnings.simplefilter("ignore")
    import sapien

from ..config import RobotConfig
from ..errors import BackendUnavailableError
from ..geometry import Pose
from ..kinematics import ARM_JOINTS, FINGER_JOINTS, OPTICAL_FROM_CAMERA
from ..language import FLOOR, PERSON, TOOLBOX
from .grasp import GraspConstraint
from .layout import Layout, furniture_inventory, movable_inventory, sample_layout
from .lid import LidHandle
from .objects import PERSON_HAND, SPECS, TOOLBOX_LID_OPEN, SimObject, build_object
from .robot_model import BASE_JOINTS, HEAD_JOINTS, RobotModel, from_sapien

PARKING_X = 100.0  # m; unused objects wait here, out of every view
WALL_HEIGHT = 2.6
WALL_THICKNESS = 0.1


@dataclass(frozen=True)
class RenderedImages:
    rgb: np.ndarray
    depth: np.ndarray
    segmentation: np.ndarray


class SimWorld:
    """Owns the SAPIEN scene. Simulated time advances only through `step()`."""

    def __init__(self, config: RobotConfig) -> None:
        self.config = config
        try:
            self.scene = sapien.Scene()
        except RuntimeError as exc:
            raise BackendUnavailableError(
                "sim",
                f"SAPIEN could not start ({exc}); run scripts/bootstrap.sh, which "
                "installs a Vulkan driver SAPIEN can render with",
            ) from None
        self.dt = 1.0 / config.sim.physics_hz
        self.scene.set_timestep(self.dt)
        self.time = 0.0
        self.labels: dict[int, str] = {}
        self.names: dict[int, str] = {}
        self._pre_step: list[Callable[[], None]] = []
        self._build_room()
        self.robot = RobotModel(self.scene, config)
        for link in self.robot.articulation.get_links():
            self._register(link.entity.per_scene_id, "robot", "robot")
        self.camera = self._mount_camera()
        self.objects: dict[str, SimObject] = {}
        for name in (*furniture_inventory(), *movable_inventory(config.sim.layout)):
            obj = build_object(self.scene, SPECS[name.rsplit("_", 1)[0]], name)
            self.objects[name] = obj
            for entity_id in obj.entity_ids:
                self._register(entity_id, obj.label, name)
        self.grasp = GraspConstraint(config.sim.grasp_tolerance)
        self.lid = LidHandle(self.objects[TOOLBOX], config.sim.grasp_tolerance)
        self.person_holds: SimObject | None = None
        self.base_placements = 0  # times the base was put somewhere by hand (reset, set-up)
        self.layout: Layout | None = None
        self.reset(config.sim.seed)

    # -- building -------------------------------------------------------------------------
    def _register(self, entity_id: int, label: str, name: str) -> None:
        self.labels[entity_id] = label
        self.names[entity_id] = name

    def _build_room(self) -> None:
        half = self.config.sim.layout.room_size / 2
        ambient = self.config.sim.ambient_light
        self.scene.set_ambient_light([ambient] * 3)
        self.scene.add_directional_light([0.3, 0.4, -1.0], [0.9, 0.9, 0.85])
        self.scene.add_point_light([0.0, 0.0, 2.4], [2.0, 2.0, 2.0])
        floor_material = sapien.render.RenderMaterial(base_color=[0.55, 0.55, 0.52, 1.0])
        ground = self.scene.add_ground(
            0.0, render_material=floor_material, render_half_size=[half + 0.5, half + 0.5]
        )
        self._register(ground.per_scene_id, "floor", FLOOR)
        wall_material = sapien.render.RenderMaterial(base_color=[0.82, 0.82, 0.78, 1.0])
        for wall in range(4):
            angle = wall * np.pi / 2
            center = (half + WALL_THICKNESS / 2) * np.array([np.cos(angle), np.sin(angle)])
            size = [WALL_THICKNESS / 2, half + WALL_THICKNESS, WALL_HEIGHT / 2]
            builder = self.scene.create_actor_builder()
            builder.add_box_visual(half_size=size, material=wall_material)
            builder.add_box_collision(half_size=size)
            builder.set_initial_pose(
                sapien.Pose([*center, WALL_HEIGHT / 2], [np.cos(angle / 2), 0, 0, np.sin(angle / 2)])
            )
            entity = builder.build_static(name=f"wall_{wall}")
            self._register(entity.per_scene_id, "wall", entity.name)

    def _mount_camera(self):
        cam = self.config.camera
        shader_dir = str(Path(sapien.__file__).parent / "vulkan_shader" / self.config.sim.shader)
        camera = sapien.render.RenderCameraComponent(cam.width, cam.height, shader_dir)
        camera.set_fovy(np.deg2rad(cam.fovy_deg), compute_x=True)
        camera.near, camera.far, camera.name = cam.near, cam.far, "rgbd"
        self.robot.links["camera_link"].entity.add_component(camera)
        return camera

    # -- layout -----------------------------------------------------------------------------
    def reset(self, seed: int) -> Layout:
        """Lay the world out for `seed` and put the robot at its start, arm home, gripper open."""
        self.grasp.release()
        self.lid.release()
        self.person_holds = None
        layout = sample_layout(seed, self.config.sim.layout)
        active = set(layout.active_names)
        for index, (name, obj) in enumerate(self.objects.items()):
            if name not in active and obj.spec.kind == "movable":
                obj.body.kinematic = True
                obj.set_pose(Pose((PARKING_X + index, 0.0, 0.0)))
        for name, pose in layout.furniture.items():
            self.objects[name].set_pose(pose)
        self.set_lid(TOOLBOX_LID_OPEN if self.config.sim.layout.toolbox_lid_open else 0.0)
        for placement in layout.movables:
            obj = self.objects[placement.name]
            obj.body.kinematic = False
            obj.set_pose(placement.pose)
        self.robot.teleport(BASE_JOINTS, layout.robot)
        self.base_placements += 1
        self.robot.set_velocity_targets(BASE_JOINTS, (0.0, 0.0, 0.0))
        self.robot.teleport(ARM_JOINTS, self.config.arm.home)
        self.robot.teleport(FINGER_JOINTS, (self.config.gripper.max_opening / 2,) * 2)
        self.robot.teleport(HEAD_JOINTS, (0.0, 0.0))
        self.layout = layout
        self.step(int(0.25 / self.dt))  # let objects settle on their supports
        return layout

    def person_hand(self) -> Pose:
        return self.objects[PERSON].pose @ Pose(PERSON_HAND)

    def release_grasp(self) -> SimObject | None:
        """Open the grasp: the object falls, unless the person's hand is near enough to take it;
        a lid let go of stays where it is when near or past upright, and falls shut when lower."""
        self.lid.release()
        obj = self.grasp.release()
        if obj is not None and obj.pose.distance_to(self.person_hand())[0] < self.config.sim.person_reach:
            obj.body.kinematic = True
            obj.set_pose(Pose(self.person_hand().position + [0.0, 0.0, 0.05], obj.pose.quaternion))
            self.person_holds = obj
        return obj

    def set_base_pose(self, x: float, y: float, yaw: float) -> None:
        """Teleport the base (simulation set-up only; a real robot drives there)."""
        self.robot.teleport(BASE_JOINTS, (x, y, yaw))
        self.base_placements += 1

    def set_lid(self, angle: float) -> None:
        """Open the toolbox lid to `angle` rad (0 closed); the hinge holds it there when near or
        past upright (lower, it falls shut)."""
        self.lid.set_angle(angle)

    def lid_angle(self) -> float:
        return self.lid.angle()

    # -- time ---------------------------------------------------------------------------------
    def add_pre_step(self, hook: Callable[[], None]) -> None:
        """Run `hook` before every physics step (controllers)."""
        self._pre_step.append(hook)

    def step(self, steps: int = 1) -> None:
        for _ in range(max(0, steps)):
            for hook in self._pre_step:
                hook()
            self.scene.step()
            self.time += self.dt
            if self.grasp.held is not None:
                self.grasp.follow(self.grasp_frame())
            if self.lid.held:
                self.lid.follow(self.grasp_frame())

    # -- queries ------------------------------------------------------------------------------
    def grasp_frame(self) -> Pose:
        return from_sapien(self.robot.links["grasp_link"].entity_pose)

    def base_pose(self) -> Pose:
        return from_sapien(self.robot.links["base_link"].entity_pose)

    def get(self, name: str) -> SimObject:
        """The object called `name`, or an error listing the objects of the current layout."""
        if name not in self.objects or (self.layout and name not in self.layout.active_names):
            known = ", ".join(self.layout.active_names) if self.layout else ""
            raise ValueError(f"unknown object {name!r}; objects in this world: {known}")
        return self.objects[name]

    def active_movables(self) -> list[SimObject]:
        names = {p.name for p in self.layout.movables} if self.layout else set()
        return [self.objects[n] for n in names]

    def camera_pose(self) -> Pose:
        """Optical frame (x right, y down, z forward) in the world frame."""
        mount = from_sapien(self.camera.entity_pose)
        return Pose.from_matrix(
            np.block(
                [
                    [mount.rotation @ OPTICAL_FROM_CAMERA, mount.position[:, None]],
                    [np.zeros((1, 3)), np.ones((1, 1))],
                ]
            )
        )

    def render(self) -> RenderedImages:
        """Render the camera; reading the pictures back also waits for the GPU work to finish."""
        self.scene.update_render()
        self.camera.take_picture()
        rgb = (np.clip(self.camera.get_picture("Color")[..., :3], 0.0, 1.0) * 255).astype(np.uint8)
        if self.config.sim.shader == "minimal":  # camera-frame position in mm, entity id
            packed = self.camera.get_picture("PositionSegmentation")
            depth, segmentation = -packed[..., 2] / 1000.0, packed[..., 3]
        else:
            depth = -self.camera.get_picture("Position")[..., 2]
            segmentation = self.camera.get_picture("Segmentation")[..., 1]
        depth = depth.astype(np.float32)
        cam = self.config.camera
        depth[(depth < cam.min_depth) | (depth > cam.max_depth)] = 0.0
        return RenderedImages(rgb, depth, segmentation.astype(np.int32))
