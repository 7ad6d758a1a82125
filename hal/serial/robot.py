"""Builds the serial-driver `Robot` from a config: one driver per device, one signing key."""

from __future__ import annotations

import numpy as np

from ..body_model import attach_self_filter
from ..config import RobotConfig
from ..geometry import Pose
from ..interfaces import Clock, Robot, WallClock
from ..kinematics import OPTICAL_FROM_CAMERA, KinematicChain, robot_urdf
from .arcos_base import ArcosBase
from .endpoint import read_signing_key
from .mavlink_arm import MavlinkArm
from .mavlink_base import MavlinkBase
from .mavlink_pan_tilt import MavlinkPanTilt
from .opencv_camera import OpenCVCamera
from .ptu46_pan_tilt import Ptu46PanTilt
from .streaming_base import StreamingBase


def build_base(config: RobotConfig, key: bytes | None, clock: Clock) -> StreamingBase:
    """The base driver `config.serial.base.driver` names."""
    link = config.serial.base
    if link.driver == "arcos":
        return ArcosBase("base", clock, config.base, link, config.poll_period)
    return MavlinkBase("base", clock, config.base, link, key, config.serial.signing_link_id,
                       config.poll_period)


def build_serial_robot(config: RobotConfig) -> Robot:
    """Drivers for `config.serial`; the camera's pose comes from base odometry and head angles."""
    serial = config.serial
    key = read_signing_key(serial.signing_key_file) if serial.signing_key_file else None
    link_id, clock, poll = serial.signing_link_id, WallClock(), config.poll_period
    base = build_base(config, key, clock)
    arm = MavlinkArm("arm", clock, config.arm, config.gripper, serial.arm, key, link_id, poll)
    if serial.pan_tilt.driver == "ptu46":
        pan_tilt = Ptu46PanTilt("pan_tilt", clock, config.pan_tilt, serial.pan_tilt, poll)
    else:
        pan_tilt = MavlinkPanTilt("pan_tilt", clock, config.pan_tilt, serial.pan_tilt, key, link_id, poll)
    head = KinematicChain.from_urdf(robot_urdf(), "base_link", "camera_link")
    optical = np.eye(4)
    optical[:3, :3] = OPTICAL_FROM_CAMERA
    optical_pose = Pose.from_matrix(optical)

    def base_pose() -> Pose:
        odometry = base.odometry()
        return Pose.from_xyz_rpy([odometry.x, odometry.y, 0.0], [0.0, 0.0, odometry.yaw])

    def camera_pose() -> Pose:
        return base_pose() @ head.forward(pan_tilt.angles()) @ optical_pose

    camera = OpenCVCamera("camera", clock, config.camera, serial.camera, camera_pose)
    robot = Robot(base, arm, camera, pan_tilt, clock)
    attach_self_filter(robot, config.camera.body_filter, base_pose)
    return robot
