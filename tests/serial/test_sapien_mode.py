"""Hardware-in-the-loop with simulated physics: the serial drivers against emulators that drive
the SAPIEN world (`vigil emulate --mode sapien`)."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.config import replace
from vigil.hal import load_robot_config, make_robot
from vigil.hal.motions import pick_from_above
from vigil.hal.serial.emulators import loopback_config, make_emulators

# s; a lost link puts a device in FAULT until reconnect(), and on a loaded two-core machine the
# real-time plant has held every link's heartbeats back for over a second (the link timings
# themselves are checked against the kinematic emulators, at the config's 0.35 s)
LINK_TIMEOUT = 3.0


@pytest.fixture(scope="module")
def plant_and_robot(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sapien-hil")
    config = replace(load_robot_config("backend/serial"), {
        "sim.seed": 11, "sim.layout.require": ["cup"],
        **{f"serial.{link}.link_timeout": LINK_TIMEOUT for link in ("base", "arm", "pan_tilt")}})
    config = loopback_config(config, "pty", folder, camera_frames=0)
    config = replace(config, {"serial.camera.sequence": str(folder / "camera")})
    with make_emulators(config, folder / "camera") as emulators, make_robot(config) as robot:
        yield robot, emulators.plant


@pytest.fixture
def hil(plant_and_robot):
    """The robot with every device ACTIVE (one an earlier test left in FAULT reconnected)."""
    plant_and_robot[0].reconnect()
    return plant_and_robot


def test_the_base_drives_half_a_metre_in_the_simulated_world(hil):
    robot, plant = hil
    before = plant.world.base_pose().position
    robot.base.drive(0.25, 0.0, 2.0)
    moved = np.linalg.norm(plant.world.base_pose().position[:2] - before[:2])
    assert moved == pytest.approx(0.5, rel=0.05)


def test_frames_are_rendered_and_posed_like_the_simulated_camera(hil):
    robot, plant = hil
    robot.pan_tilt.set_angles(0.3, -0.2)
    plant.render()
    frame = robot.camera.read()
    assert frame.depth.max() > 0.3 and frame.rgb.std() > 1.0
    with plant.lock:
        truth = plant.world.camera_pose()
    position_error, angle_error = frame.pose.distance_to(truth)
    assert position_error < 0.01 and angle_error < 0.01


def test_the_numpy_arm_kinematics_match_the_simulators(hil):
    robot, plant = hil
    rng = np.random.default_rng(0)
    limits = robot.arm.joint_limits
    for q in rng.uniform(limits[:, 0], limits[:, 1], size=(5, 6)):
        position_error, angle_error = robot.arm.forward_kinematics(q).distance_to(
            plant.robot.arm.forward_kinematics(q))
        assert position_error < 1e-5 and angle_error < 1e-5


def test_the_serial_arm_grasps_the_cup_and_lifts_it(hil):
    from vigil.hal.sim.staging import approach_pose, look_at, top_down_grasp

    robot, plant = hil
    robot.arm.move_joints(robot.arm.config.home)
    world = plant.world
    with plant.lock:
        world.set_base_pose(*approach_pose(world, "cup_0"))
        target = world.get("cup_0").pose.position
    robot.pan_tilt.set_angles(*look_at(world, target))
    robot.sleep(0.3)  # fresh odometry after the teleport
    base_pose = robot.base.odometry().pose()
    with plant.lock:
        grasp = base_pose.inverse() @ top_down_grasp(world, "cup_0")
        before = float(world.get("cup_0").pose.position[2])
    state = pick_from_above(robot, grasp, base_pose, lift=0.10)
    assert state.holding and state.closed
    with plant.lock:
        lifted = float(world.get("cup_0").pose.position[2]) - before
    assert lifted == pytest.approx(0.10, abs=0.015)
    assert not robot.arm.open_gripper().holding
