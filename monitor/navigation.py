"""Base motions from odometry alone: turn to a heading, drive to a point, stand off an object.
No map and no obstacle avoidance: the monitor approaches objects the visual search has found."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vigil.config import check
from vigil.hal import Robot
from vigil.hal.errors import DeviceTimeoutError
from vigil.hal.geometry import wrap_angle


@dataclass(frozen=True)
class NavigationConfig:
    speed: float = 0.4  # m/s
    turn_rate: float = 1.0  # rad/s
    gain: float = 2.0  # 1/s, proportional gain on the remaining error
    position_tolerance: float = 0.02  # m
    heading_tolerance: float = 0.02  # rad
    control_period: float = 0.05  # s
    timeout: float = 30.0  # s per motion
    base_half_length: float = 0.225  # m, the base's front from its centre
    standoff: float = 0.05  # m between the base's front and the object it approaches

    def __post_init__(self) -> None:
        check(self.speed > 0 and self.turn_rate > 0, "speed and turn_rate must be > 0")
        check(self.control_period > 0 and self.timeout > 0, "control_period and timeout must be > 0")


class Navigator:
    def __init__(self, robot: Robot, config: NavigationConfig | None = None) -> None:
        self.robot = robot
        self.config = config or NavigationConfig()

    def _loop(self, step, what: str) -> None:
        """Call `step()` every control period until it returns True; stop the base after."""
        deadline = self.robot.clock.now() + self.config.timeout
        try:
            while not step():
                if self.robot.clock.now() > deadline:
                    raise DeviceTimeoutError("base", f"{what} not reached within {self.config.timeout:.0f} s")
                self.robot.sleep(self.config.control_period)
        finally:
            self.robot.base.stop()

    def turn_to(self, heading: float) -> None:
        c = self.config

        def step() -> bool:
            error = wrap_angle(heading - self.robot.base.odometry().yaw)
            if abs(error) < c.heading_tolerance:
                return True
            self.robot.base.set_velocity(0.0, float(np.clip(c.gain * error, -c.turn_rate, c.turn_rate)))
            return False

        self._loop(step, "heading")

    def drive_to(self, x: float, y: float) -> None:
        """Face the point, then drive to it, steering on the way."""
        c = self.config
        odometry = self.robot.base.odometry()
        if np.hypot(x - odometry.x, y - odometry.y) < c.position_tolerance:
            return
        self.turn_to(float(np.arctan2(y - odometry.y, x - odometry.x)))

        def step() -> bool:
            o = self.robot.base.odometry()
            dx, dy = x - o.x, y - o.y
            ahead = dx * np.cos(o.yaw) + dy * np.sin(o.yaw)
            if ahead < c.position_tolerance:
                return True
            bearing = wrap_angle(float(np.arctan2(dy, dx)) - o.yaw)
            self.robot.base.set_velocity(
                float(min(c.speed, c.gain * ahead)),
                float(np.clip(c.gain * bearing, -c.turn_rate, c.turn_rate)),
            )
            return False

        self._loop(step, "position")

    def stand_off(self, low: np.ndarray, high: np.ndarray, focus: np.ndarray | None = None,
                  standoff: float | None = None) -> None:
        """Stop in front of the side of an object's extent (low, high) that faces the robot and
        lies nearest `focus` (a point on it to reach, e.g. an item on a table), level with
        `focus`, facing the object."""
        o = self.robot.base.odometry()
        robot = np.array([o.x, o.y])
        centre = (low[:2] + high[:2]) / 2
        focus_xy = centre if focus is None else np.asarray(focus[:2], dtype=np.float64)
        faces = []
        for axis in (0, 1):
            for sign, bound in ((-1.0, low[axis]), (1.0, high[axis])):
                if sign * (robot[axis] - centre[axis]) <= 0:
                    continue  # this side faces away from the robot
                faces.append((abs(focus_xy[axis] - bound), axis, sign, bound))
        if not faces:  # the robot stands over the extent: back away along its heading first
            faces = [
                (0.0, 0, 1.0 if robot[0] >= centre[0] else -1.0, high[0] if robot[0] >= centre[0] else low[0])
            ]
        _, axis, sign, bound = min(faces)
        goal = np.array(focus_xy, dtype=np.float64)
        gap = self.config.standoff if standoff is None else standoff
        goal[axis] = bound + sign * (gap + self.config.base_half_length)
        other = 1 - axis
        goal[other] = np.clip(goal[other], low[other], high[other])
        self.drive_to(float(goal[0]), float(goal[1]))
        facing = np.zeros(2)
        facing[axis] = -sign
        self.turn_to(float(np.arctan2(facing[1], facing[0])))

    def back_off(self, distance: float) -> None:
        speed = self.config.speed / 2
        self.robot.base.drive(-speed, 0.0, distance / speed)
