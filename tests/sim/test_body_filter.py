"""The simulated camera's self filter against the renderer's own segmentation of the robot."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.hal import load_robot_config, make_robot
from vigil.perception.sim_views import hold_in_view


@pytest.fixture(scope="module")
def robot():
    made = make_robot(load_robot_config("backend/sim", {"sim.seed": 1})).connect()
    yield made
    made.close()


def robot_pixels(frame) -> np.ndarray:
    return np.isin(frame.segmentation, [i for i, label in frame.labels.items() if label == "robot"])


@pytest.mark.parametrize("tool", ["hammer_0", "screwdriver_0"])
def test_the_body_is_the_rendered_arm_and_not_the_tool_it_holds(robot, tool):
    world = robot.world
    world.reset(1)
    hold_in_view(world, tool)
    frame = robot.camera.read()
    truth = robot_pixels(frame)
    held = np.isin(frame.segmentation, [i for i, name in frame.names.items() if name == tool])
    assert truth.sum() > 3000 and held.sum() > 100
    assert (frame.body & truth).sum() / (frame.body | truth).sum() > 0.97
    assert (frame.body & held).sum() < 0.02 * held.sum()
    model = robot.camera.body.depth_image(frame.pose, frame.intrinsics)
    assert np.median(np.abs(frame.depth - model)[truth & np.isfinite(model)]) < 0.002

