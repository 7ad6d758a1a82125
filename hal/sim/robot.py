"""Assemble the simulated robot: one SAPIEN world, four devices, one simulated clock."""

from __future__ import annotations

from ..body_model import attach_self_filter
from ..config import RobotConfig
from ..geometry import Pose
from ..interfaces import Robot
from .arm import SimArm
from .base import SimBase
from .camera import SimCamera
from .clock import SimClock
from .pan_tilt import SimPanTilt
from .world import SimWorld


class SimRobot(Robot):
    """A `Robot` whose `world` gives simulation-only access: ground truth and fault injection."""

    def __init__(self, world: SimWorld, config: RobotConfig) -> None:
        clock = SimClock(world)
        poll = config.poll_period
        base = SimBase(world, clock, config.base, poll, config.sim.odometry_drift, config.sim.seed)

        def base_estimate() -> Pose:
            return base.odometry().pose()

        super().__init__(
            base=base,
            arm=SimArm(world, clock, config.arm, config.gripper, poll),
            camera=SimCamera(world, clock, config.camera, config.sim.segmentation, config.sim.camera_noise,
                             config.sim.seed, base_estimate),
            pan_tilt=SimPanTilt(world, clock, config.pan_tilt, poll),
            clock=clock,
        )
        self.world = world
        attach_self_filter(self, config.camera.body_filter, base_estimate)


def build_sim_robot(config: RobotConfig) -> SimRobot:
    return SimRobot(SimWorld(config), config)
