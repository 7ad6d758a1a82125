"""Every serial driver against its emulator, over a pty pair and over loopback UDP."""

from __future__ import annotations

import time

import numpy as np
import pytest

from vigil.hal import (
    CommunicationError,
    DeviceLostError,
    DeviceState,
    EmergencyStopError,
    LimitError,
    make_robot,
)
from vigil.hal.serial.faults import Fault
from vigil.hal.serial.hil import base_pair


@pytest.fixture
def robot(robot_config, emulators):
    with make_robot(robot_config) as connected:
        yield connected


def test_base_drives_and_reports_odometry(robot, emulators):
    end = robot.base.drive(0.4, 0.0, 0.5)
    assert end.x == pytest.approx(0.2, abs=0.03) and abs(end.y) < 1e-3
    assert emulators.base.body.x == pytest.approx(0.2, abs=0.02)
    turned = robot.base.drive(0.0, 1.0, 0.5)
    assert turned.yaw == pytest.approx(0.5, abs=0.06)
    assert not emulators.base.body.moving


def test_base_velocity_is_body_frame_with_counter_clockwise_yaw(robot, emulators):
    robot.base.drive(0.0, np.pi / 2, 1.0)  # face +y
    end = robot.base.drive(0.3, 0.0, 0.5)
    assert end.y > 0.1 and abs(end.x) < 0.03


def test_base_is_armed_by_command_long_and_disarmed_on_close(robot_config, emulators, robot):
    assert emulators.base.armed
    robot.close()
    assert not emulators.base.armed


def test_limits_are_checked_before_anything_is_sent(robot, emulators):
    before = emulators.base.body.commands
    with pytest.raises(LimitError, match=r"\[base\] v=2 m/s is outside the limit"):
        robot.base.set_velocity(2.0, 0.0)
    time.sleep(0.02)
    assert emulators.base.body.commands - before <= 1  # at most a streamed zero setpoint


def test_pan_tilt_reaches_angles_over_gimbal_v2(robot, emulators):
    robot.pan_tilt.set_angles(0.6, -0.4)
    assert robot.pan_tilt.angles() == pytest.approx((0.6, -0.4), abs=np.deg2rad(0.2))
    assert emulators.pan_tilt.axes.position == pytest.approx([0.6, -0.4])


def test_arm_reaches_joint_targets_and_poses_and_drives_the_gripper(robot):
    target = np.array([0.3, -0.2, 1.5, 0.1, 0.5, 0.2])
    robot.arm.move_joints(target)
    assert robot.arm.joint_positions() == pytest.approx(target, abs=0.005)
    reachable = robot.arm.forward_kinematics(np.array([-0.4, 0.5, 1.1, 0.2, 0.9, -0.3]))
    robot.arm.move_to_pose(reachable)
    assert robot.arm.end_effector_pose().distance_to(reachable)[0] < 0.01
    closed = robot.arm.close_gripper()
    assert closed.closed and closed.opening == pytest.approx(0.0, abs=1e-6) and not closed.holding
    opened = robot.arm.open_gripper()
    assert not opened.closed and opened.opening > 0.1


def test_camera_serves_the_recorded_rgbd_sequence_with_the_head_pose(robot):
    robot.pan_tilt.set_angles(0.0, -0.3)
    frame = robot.camera.read()
    k = frame.intrinsics
    assert frame.rgb.dtype == np.uint8 and frame.rgb.shape == (k.height, k.width, 3)
    assert frame.depth.dtype == np.float32 and frame.depth.max() > 0.3
    forward = frame.pose.rotation[:, 2]  # the optical axis, in the world frame
    assert forward[2] < -0.2  # tilted down
    assert frame.pose.position[2] > 1.0  # at head height


def test_estop_stops_the_base_and_blocks_motion_until_reset(robot, emulators):
    robot.base.set_velocity(0.3, 0.0)
    time.sleep(0.1)
    robot.estop()
    assert robot.base.state is DeviceState.ESTOPPED
    time.sleep(0.05)
    assert not emulators.base.body.moving
    with pytest.raises(EmergencyStopError, match=r"\[base\] e-stopped"):
        robot.base.set_velocity(0.1, 0.0)
    robot.base.reset_estop()
    robot.base.set_velocity(0.1, 0.0)
    time.sleep(0.05)
    assert emulators.base.body.moving


def test_setpoints_are_streamed_so_a_long_drive_is_not_cut_by_the_watchdog(signed_config):
    with base_pair(signed_config) as (emulator, driver):
        driver.set_velocity(0.2, 0.0)
        time.sleep(1.2)  # longer than the 0.5 s command watchdog
        assert emulator.body.moving
        driver.stop()


def test_host_crash_stops_the_base_within_the_watchdog_time(signed_config):
    with base_pair(signed_config) as (emulator, driver):
        driver.set_velocity(0.2, 0.0)
        time.sleep(0.2)
        driver.link.close()  # the host process dies: nothing more is sent
        crashed_at = time.monotonic()
        while emulator.body.moving and time.monotonic() - crashed_at < 2.0:
            time.sleep(0.01)
        assert not emulator.body.moving
        watchdog = signed_config.serial.base.command_timeout
        assert emulator.body.stopped_at - emulator.body.last_command_at <= watchdog + 0.01


def test_a_missing_device_fails_connect_naming_device_and_port(unsigned_config):
    robot = make_robot(unsigned_config)
    started = time.monotonic()
    with pytest.raises(DeviceLostError, match=r"\[base\] no first HEARTBEAT .* on udpout:127\.0\.0\.1"):
        robot.connect()
    assert time.monotonic() - started < unsigned_config.serial.base.connect_timeout + 0.5


def test_a_missing_serial_port_fails_connect_with_a_communication_error(tmp_path, unsigned_config):
    from vigil.config import replace

    config = replace(unsigned_config, {"serial.base.port": str(tmp_path / "nothing")})
    with pytest.raises(CommunicationError, match=r"\[base\] cannot open .*nothing"):
        make_robot(config).connect()


@pytest.mark.parametrize("fault", [Fault.SILENT, Fault.DISCONNECT], ids=str)
def test_arm_and_pan_tilt_hold_still_when_their_link_fails_and_move_only_after_reconnect(robot, emulators,
                                                                                           fault):
    far = np.array([-3.0, 0.5, -2.0, 3.0, -2.0, 3.0])  # over a second away at the test speed
    robot.arm.move_joints(far, wait=False)
    robot.pan_tilt.set_angles(-2.5, 0.5, wait=False)
    time.sleep(0.1)
    for device in (emulators.arm, emulators.pan_tilt):
        device.inject(fault)
    time.sleep(robot.arm.link.config.link_timeout + 0.2)
    held_joints, held_axes = emulators.arm.joints.position.copy(), emulators.pan_tilt.axes.position.copy()
    assert not emulators.arm.joints.moving and not emulators.pan_tilt.axes.moving
    assert np.max(np.abs(held_joints - far)) > 0.1  # stopped short of the target
    assert robot.arm.state is DeviceState.FAULT and robot.pan_tilt.state is DeviceState.FAULT
    with pytest.raises(CommunicationError, match=r"\[arm\] in FAULT: link to .* is down"):
        robot.arm.move_joints(far)
    with pytest.raises(CommunicationError, match=r"\[pan_tilt\] in FAULT: link to .* is down"):
        robot.pan_tilt.set_angles(0.0, 0.0)
    for device in (emulators.arm, emulators.pan_tilt):
        device.clear_fault()
    robot.arm.link.wait_for(lambda: robot.arm.link.healthy and robot.pan_tilt.link.healthy, 3.0, "recovery")
    with pytest.raises(DeviceLostError, match=r"\[pan_tilt\] in FAULT: .*call reconnect\(\)"):
        robot.pan_tilt.set_angles(0.0, 0.0)  # the link is back, the device still in FAULT
    robot.reconnect()
    assert robot.state is DeviceState.ACTIVE
    robot.pan_tilt.set_angles(0.0, 0.0)
    assert robot.pan_tilt.angles() == pytest.approx((0.0, 0.0), abs=np.deg2rad(0.2))
    assert np.abs(held_axes).max() > 0.1


def test_native_drivers_make_the_same_robot_with_only_the_config_changed(tmp_path, transport, udp_port):
    from vigil.config import replace
    from vigil.hal.serial.emulators import loopback_config, make_emulators
    from vigil.hal.serial.hil import hil_config

    config = replace(hil_config(tmp_path, transport, udp_port, protocol="arcos"),
                     {"serial.pan_tilt.driver": "ptu46"})
    config = loopback_config(config, transport, tmp_path, udp_port, camera_frames=2)
    with make_emulators(config), make_robot(config) as robot:
        assert robot.base.drive(0.25, 0.0, 0.8).x == pytest.approx(0.2, abs=0.02)
        robot.pan_tilt.set_angles(0.5, -0.3)
        assert robot.pan_tilt.angles() == pytest.approx((0.5, -0.3), abs=np.deg2rad(0.2))
        assert robot.camera.read().pose.position[2] > 1.0
