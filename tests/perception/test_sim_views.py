"""Staged scenes for detector renders and the grounding benchmark: the toolbox filled with a
tool before the views."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.hal import load_robot_config, make_robot
from vigil.hal.sim.ground_truth import ground_truth
from vigil.perception.sim_views import TOOLBOX, fill_toolbox, tools_outside


@pytest.fixture(scope="module")
def robot():
    made = make_robot(load_robot_config("backend/sim", {"sim.seed": 1})).connect()
    yield made
    made.close()


def tools_inside(world) -> set[str]:
    return {name for relation, name, container in ground_truth(world).relations
            if relation == "inside" and container == TOOLBOX}


def test_filling_moves_a_tool_from_outside_into_the_toolbox(robot):
    layout = robot.world.reset(3)
    outside = set(tools_outside(layout, TOOLBOX))
    assert outside, "this layout needs a tool outside the toolbox"
    before = tools_inside(robot.world)
    fill_toolbox(robot.world, layout, np.random.default_rng(0), 1.0)
    moved = tools_inside(robot.world) - before
    assert len(moved) == 1 and moved <= outside


def test_no_filling_leaves_the_layout_and_the_random_stream_alone(robot):
    layout = robot.world.reset(3)
    before = tools_inside(robot.world)
    rng = np.random.default_rng(0)
    fill_toolbox(robot.world, layout, rng, 0.0)
    assert tools_inside(robot.world) == before
    assert rng.random() == np.random.default_rng(0).random()
