"""Drifting wheel odometry: the estimate follows the true motion with a seeded scale and heading
error, restarts from the truth when the base is placed by hand, and is exact when disabled."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.config import ConfigError
from vigil.hal import load_robot_config, make_robot
from vigil.hal.sim.odometry_drift import DriftingOdometry, OdometryDriftConfig
from vigil.hal.sim.robot_model import BASE_JOINTS


def test_straight_driving_drifts_by_the_drawn_scale_and_heading_error():
    drift = DriftingOdometry(OdometryDriftConfig(enabled=True, walk_deg_per_sqrt_m=0.0), seed=3)
    drift.reset((0.0, 0.0, 0.0))
    for x in np.linspace(0.0, 2.0, 401)[1:]:
        estimate = drift.update((x, 0.0, 0.0))
    assert np.hypot(*estimate[:2]) == pytest.approx(2.0 * drift.scale, rel=1e-3)
    assert estimate[2] == pytest.approx(2.0 * drift.heading_per_m, rel=1e-3)
    assert estimate[2] != 0.0 and drift.scale != 1.0
    same = DriftingOdometry(OdometryDriftConfig(enabled=True), seed=3)
    assert same.scale == drift.scale  # seeded


def test_the_sim_base_reports_the_estimate_and_a_placement_resets_it():
    config = load_robot_config("backend/sim", {"sim.seed": 3, "sim.odometry_drift.enabled": True,
                                               "sim.odometry_drift.slip": 0.1})
    robot = make_robot(config).connect()
    try:
        robot.base.drive(0.4, 0.2, 3.0)
        odometry, true = robot.base.odometry(), robot.world.robot.qpos(BASE_JOINTS)
        error = np.hypot(odometry.x - true[0], odometry.y - true[1])
        assert 0.005 < error < 0.6
        frame = robot.camera.read()  # the camera's pose is the estimate's, not the simulator's
        assert np.linalg.norm(frame.pose.position[:2] - robot.world.camera_pose().position[:2]) > 0.005
        robot.world.set_base_pose(1.0, 1.0, 0.5)
        odometry = robot.base.odometry()
        assert (odometry.x, odometry.y, odometry.yaw) == pytest.approx((1.0, 1.0, 0.5), abs=1e-4)
    finally:
        robot.close()


def test_without_drift_the_odometry_and_the_camera_pose_are_the_truth():
    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": 3})).connect()
    try:
        robot.base.drive(0.4, 0.2, 1.0)
        odometry, true = robot.base.odometry(), robot.world.robot.qpos(BASE_JOINTS)
        assert (odometry.x, odometry.y) == pytest.approx(tuple(true[:2]), abs=1e-6)
        frame = robot.camera.read()
        assert np.allclose(frame.pose.matrix(), robot.world.camera_pose().matrix(), atol=1e-5)
    finally:
        robot.close()


def test_a_negative_drift_value_is_named():
    with pytest.raises(ConfigError, match="odometry_drift.slip"):
        OdometryDriftConfig(slip=-0.1)


def test_relocalising_sets_the_odometry_and_driving_moves_on_from_there():
    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": 3})).connect()
    try:
        before = robot.base.odometry()
        target = (before.x + 0.2, before.y - 0.1, before.yaw + 0.1)
        robot.base.relocalise(*target)
        after = robot.base.odometry()
        assert (after.x, after.y, after.yaw) == pytest.approx(target, abs=1e-6)
        robot.base.drive(0.4, 0.0, 1.0)  # straight on along the corrected heading
        moved = robot.base.odometry()
        heading = np.arctan2(moved.y - after.y, moved.x - after.x)
        assert heading == pytest.approx(after.yaw, abs=0.02)
        assert moved.yaw == pytest.approx(after.yaw, abs=0.02)
        robot.world.set_base_pose(1.0, 1.0, 0.5)  # placed by hand: the wheels' reading again
        placed = robot.base.odometry()
        assert (placed.x, placed.y, placed.yaw) == pytest.approx((1.0, 1.0, 0.5), abs=1e-4)
    finally:
        robot.close()
