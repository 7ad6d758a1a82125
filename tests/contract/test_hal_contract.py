"""Behaviour every backend must show through the HAL, whatever drives the hardware."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.hal import BlockedError, DeviceState, EmergencyStopError, LimitError, Pose


def _settled(robot):
    """Odometry once the stopped base has reported again (a serial link's report lags)."""
    robot.sleep(0.3)
    return robot.base.odometry()


def test_base_drives_half_a_metre_and_turns_ninety_degrees(harness, robot):
    start = robot.base.odometry()
    robot.base.drive(0.25, 0.0, 2.0)
    forward = _settled(robot)
    distance = np.hypot(forward.x - start.x, forward.y - start.y)
    assert distance == pytest.approx(0.5, rel=harness.motion_tolerance)
    robot.base.drive(0.0, np.pi / 4, 2.0)
    turned = _settled(robot)
    turn = (turned.yaw - forward.yaw + np.pi) % (2 * np.pi) - np.pi
    assert turn == pytest.approx(np.pi / 2, rel=harness.motion_tolerance)
    assert np.hypot(turned.x - forward.x, turned.y - forward.y) < 0.02


def test_base_rejects_speeds_beyond_its_limits(robot):
    with pytest.raises(LimitError, match=r"v=5 m/s is outside the limit"):
        robot.base.set_velocity(5.0, 0.0)
    with pytest.raises(LimitError, match="omega"):
        robot.base.set_velocity(0.0, -9.0)


def test_pan_tilt_reaches_commanded_angles(robot):
    for pan, tilt in ((0.8, -0.5), (-1.2, 0.3), (0.0, 0.0)):
        robot.pan_tilt.set_angles(pan, tilt)
        assert robot.pan_tilt.angles() == pytest.approx((pan, tilt), abs=np.deg2rad(0.5))


@pytest.mark.parametrize("pan, tilt, limit", [(np.deg2rad(170), 0.0, "pan"), (0.0, np.deg2rad(40), "tilt"),
                                              (0.0, np.deg2rad(-50), "tilt")])
def test_pan_tilt_rejects_out_of_range_angles_and_stays_put(robot, pan, tilt, limit):
    before = robot.pan_tilt.angles()
    with pytest.raises(LimitError, match=f"{limit}=.* is outside the limit"):
        robot.pan_tilt.set_angles(pan, tilt)
    robot.sleep(0.2)
    assert robot.pan_tilt.angles() == pytest.approx(before, abs=np.deg2rad(0.3))


def test_arm_reaches_joint_targets(robot):
    target = np.array([0.3, -0.2, 1.5, 0.1, 0.5, 0.2])
    robot.arm.move_joints(target)
    assert robot.arm.joint_positions() == pytest.approx(target, abs=0.005)


def test_arm_reaches_a_pose_by_inverse_kinematics_within_a_centimetre(robot):
    reachable = robot.arm.forward_kinematics(np.array([-0.4, 0.5, 1.1, 0.2, 0.9, -0.3]))
    target = Pose(reachable.position + [0.02, -0.03, 0.01], reachable.quaternion)
    robot.arm.move_to_pose(target)
    position_error, _ = robot.arm.end_effector_pose().distance_to(target)
    assert position_error < 0.01


def test_arm_rejects_joint_targets_outside_its_limits(robot):
    with pytest.raises(LimitError, match="joint 2=3 rad is outside the limit"):
        robot.arm.move_joints([0.0, 3.0, 0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="needs 6 joint values"):
        robot.arm.move_joints([0.0, 0.0])


def test_an_arm_motion_cut_short_raises_blocked_and_leaves_the_arm_active(robot):
    """What every backend reports for a motion held back: the device answers, the target is not
    reached in time; the device stays ACTIVE (only a lost device goes to FAULT)."""
    start = robot.arm.joint_positions()
    raised = np.array([0.0, -0.2, 1.6, 0.0, 1.2, 0.0])
    with pytest.raises(BlockedError, match=r"\[arm\] joint target not reached within 0.05 s"):
        robot.arm.move_joints(raised if np.max(np.abs(raised - start)) > 0.5 else -raised, timeout=0.05)
    assert robot.arm.state is DeviceState.ACTIVE and robot.state is DeviceState.ACTIVE
    robot.arm.move_joints(start)
    assert robot.arm.joint_positions() == pytest.approx(start, abs=0.005)


def test_known_world_point_projects_to_the_expected_pixel(harness, robot):
    robot.pan_tilt.set_angles(0.2, -0.1)
    frame = robot.camera.read()
    point = frame.pose.apply(np.array([0.3, -0.1, 1.5]))  # in front of the camera
    marker = harness.place_marker(point)
    frame = robot.camera.read()
    assert frame.segmentation is not None
    rows, cols = np.nonzero(frame.segmentation == marker)
    assert rows.size > 0, "the marker is not in view"
    pixel, depth = frame.project(point)
    assert pixel == pytest.approx([cols.mean() + 0.5, rows.mean() + 0.5], abs=1.0)
    assert depth == pytest.approx(1.5, abs=1e-6)
    assert frame.depth[int(pixel[1]), int(pixel[0])] == pytest.approx(1.5 - 0.02, abs=0.01)


def test_frame_holds_rgb_depth_and_intrinsics(robot):
    frame = robot.camera.read()
    k = frame.intrinsics
    assert frame.rgb.dtype == np.uint8 and frame.rgb.shape == (k.height, k.width, 3)
    assert frame.depth.dtype == np.float32 and frame.depth.shape == (k.height, k.width)
    assert np.isfinite(frame.depth).all() and frame.depth.max() > 0.3


def test_frames_mark_the_raised_arm_as_the_robots_own_body(robot):
    """The self filter's model, posed from the arm's joint readings, lies on the measured depth."""
    # the gripper in front of the camera; the model follows the readings, wherever the arm stops
    robot.arm.move_joints([0.0, 0.5, 0.6, 0.0, 0.6, 0.0], wait=False)
    robot.pan_tilt.set_angles(0.0, -0.4)
    robot.sleep(3.0)
    frame = robot.camera.read()
    model = robot.camera.body.depth_image(frame.pose, frame.intrinsics)
    seen = np.isfinite(model) & (frame.depth > 0)
    assert seen.sum() > 2000
    assert np.median(np.abs(frame.depth - model)[seen]) < 0.005
    assert frame.body.sum() > 0.9 * seen.sum()
    robot.arm.move_joints(robot.arm.config.home)


def test_gripper_grasps_the_cup_and_lifts_it_ten_centimetres(harness, robot):
    from vigil.hal.motions import pick_from_above

    robot.arm.move_joints(robot.arm.config.home)
    grasp, base_pose = harness.stage_grasp("cup")
    before = harness.object_height("cup")
    state = pick_from_above(robot, grasp, base_pose, lift=0.10)
    assert state.holding and state.closed
    assert harness.object_height("cup") - before == pytest.approx(0.10, abs=0.01)
    assert not robot.arm.open_gripper().holding
    robot.sleep(0.5)  # a serial gripper reports its opening at its own rate
    assert robot.arm.gripper_state().opening > 0.1


def test_estop_blocks_motion_until_reset(robot):
    robot.base.set_velocity(0.2, 0.0)
    robot.estop()
    assert robot.base.state is DeviceState.ESTOPPED
    stopped = robot.base.odometry()
    robot.sleep(0.5)
    moved = robot.base.odometry()
    assert np.hypot(moved.x - stopped.x, moved.y - stopped.y) < 0.01
    with pytest.raises(EmergencyStopError, match="reset_estop"):
        robot.pan_tilt.set_angles(0.1, 0.0)
    for device in robot.devices:
        device.reset_estop()
    robot.pan_tilt.set_angles(0.1, 0.0)
