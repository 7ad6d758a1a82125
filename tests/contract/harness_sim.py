"""Contract-suite harness for the SAPIEN backend."""

from __future__ import annotations

import numpy as np

from vigil.hal import Pose, Robot, load_robot_config, make_robot
from vigil.hal.sim.robot_model import to_sapien
from vigil.hal.sim.staging import approach_pose, look_at, top_down_grasp

CONTRACT_SEED = 11


class SimHarness:
    """Builds a connected simulated robot; stages scenes through simulation-only access."""

    name = "sim"
    motion_tolerance = 0.05  # relative; simulated time: only the controllers' settling

    def __init__(self) -> None:
        config = load_robot_config("backend/sim", {"sim.seed": CONTRACT_SEED,
                                                   "sim.layout.require": ["cup"]})
        self.robot: Robot = make_robot(config).connect()
        self.world = self.robot.world

    def close(self) -> None:
        self.robot.close()

    def place_marker(self, point: np.ndarray) -> int:
        """A small box at `point` (world frame); returns its segmentation id."""
        builder = self.world.scene.create_actor_builder()
        builder.add_box_visual(half_size=[0.02, 0.02, 0.02], material=[1.0, 0.0, 1.0])
        builder.set_initial_pose(to_sapien(Pose(point)))
        entity = builder.build_static(name="marker")
        return entity.per_scene_id

    def stage_grasp(self, label: str) -> tuple[Pose, Pose]:
        """Park in front of an object of class `label`, look at it; (grasp in base frame, base pose)."""
        name = f"{label}_0"
        self.world.set_base_pose(*approach_pose(self.world, name))
        self.robot.pan_tilt.set_angles(*look_at(self.world, self.world.get(name).pose.position))
        base_pose = self.robot.base.odometry().pose()
        return base_pose.inverse() @ top_down_grasp(self.world, name), base_pose

    def object_height(self, label: str) -> float:
        return float(self.world.get(f"{label}_0").pose.position[2])
