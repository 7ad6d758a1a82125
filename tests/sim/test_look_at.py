"""The HAL look-at points the camera at a world point from the camera's own pose alone."""

from __future__ import annotations

import numpy as np

from vigil.hal import load_robot_config, make_robot
from vigil.hal.motions import look_at


def test_look_at_centres_the_point_in_the_picture():
    with make_robot(load_robot_config("backend/sim", {"sim.seed": 2})) as robot:
        base = robot.world.base_pose()
        for offset in ([1.5, 0.6, 0.8], [1.2, -0.8, 0.2]):
            point = base.apply(np.array(offset))
            look_at(robot, point)
            frame = robot.camera.read()
            (u, v), depth = frame.project(point)
            assert depth > 0
            assert abs(u - frame.rgb.shape[1] / 2) < 8 and abs(v - frame.rgb.shape[0] / 2) < 8
