"""Contract-suite harness for the serial backend: the drivers over pseudo-terminals against the
SAPIEN-backed emulators, so motions happen in the same simulated world as on `sim`. Serial
frames carry no ground-truth segmentation (no real camera has it), so the test that needs one
skips here."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest

from vigil.config import replace
from vigil.hal import Pose, Robot, load_robot_config, make_robot
from vigil.hal.serial.emulators import loopback_config, make_emulators

from .harness_sim import CONTRACT_SEED


class SerialHarness:
    """Starts every device emulator on a pty pair, then builds and connects the serial robot."""

    name = "serial"
    # relative; the links and the real-time plant run on wall-clock time, and on a loaded
    # two-core machine a stop has landed 0.2 s late (a 90 degree turn read 100 degrees)
    motion_tolerance = 0.15
    # s; a lost link puts a device in FAULT until reconnect(), and on a loaded two-core machine
    # the real-time plant has held every link's heartbeats back for over a second (the link
    # timings themselves are checked against the kinematic emulators, at the config's 0.35 s)
    link_timeout = 3.0

    def __init__(self) -> None:
        self._folder = tempfile.TemporaryDirectory(prefix="vigil-contract-")
        folder = Path(self._folder.name)
        config = replace(load_robot_config("backend/serial"),
                         {"sim.seed": CONTRACT_SEED, "sim.layout.require": ["cup"],
                          **{f"serial.{link}.link_timeout": self.link_timeout
                             for link in ("base", "arm", "pan_tilt")}})
        config = loopback_config(config, "pty", folder, camera_frames=0)
        config = replace(config, {"serial.camera.sequence": str(folder / "camera")})
        self.emulators = make_emulators(config, folder / "camera").start()
        self.plant = self.emulators.plant
        self.robot: Robot = make_robot(config).connect()

    def close(self) -> None:
        try:
            self.robot.close()
        finally:
            self.emulators.stop()
            self._folder.cleanup()

    def place_marker(self, point: np.ndarray) -> int:
        pytest.skip("serial frames carry no ground-truth segmentation")

    def stage_grasp(self, label: str) -> tuple[Pose, Pose]:
        """Park in front of an object of class `label`, look at it; (grasp in base frame, base pose)."""
        from vigil.hal.sim.staging import approach_pose, look_at, top_down_grasp

        name, world = f"{label}_0", self.plant.world
        with self.plant.lock:
            world.set_base_pose(*approach_pose(world, name))
            target = world.get(name).pose.position
        self.robot.pan_tilt.set_angles(*look_at(world, target))
        self.robot.sleep(0.3)  # odometry after the teleport
        base_pose = self.robot.base.odometry().pose()
        with self.plant.lock:
            return base_pose.inverse() @ top_down_grasp(world, name), base_pose

    def object_height(self, label: str) -> float:
        with self.plant.lock:
            return float(self.plant.world.get(f"{label}_0").pose.position[2])
