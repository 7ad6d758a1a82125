"""Staged scenes for detector renders and the grounding benchmark: the toolbox filled with a
tool before the views, close views of an item, an item in the person's hand."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.config import ConfigError
from vigil.hal import load_robot_config, make_robot
from vigil.hal.sim.ground_truth import ground_truth
from vigil.perception.detector_data import RenderConfig, instance_boxes, render_set
from vigil.perception.sim_views import (
    TOOLBOX,
    ViewConfig,
    fill_toolbox,
    hand_to_person,
    place_floor_view,
    place_item_view,
    tools_outside,
)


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


def test_an_item_view_shows_the_item_and_a_handed_item_is_held_by_the_person(robot):
    world = robot.world
    layout = world.reset(3)
    placement = next(p for p in layout.movables if p.support != TOOLBOX)
    classes = tuple(sorted({p.label for p in layout.movables}))
    assert place_item_view(world, placement.name, placement.support, np.random.default_rng(0), ViewConfig())
    _, labels = instance_boxes(robot.camera.read(), classes, min_pixels=30)
    assert classes.index(placement.label) in labels
    hand_to_person(world, placement.name)
    assert ("holding", "person_0", placement.name) in ground_truth(world).relations


def test_a_floor_view_shows_the_item_lying_on_the_floor_from_its_distance(robot):
    world = robot.world
    layout = world.reset(3)
    placement = next(p for p in layout.movables if p.support != TOOLBOX)
    config = ViewConfig(floor_distance=(1.0, 1.5))
    assert place_floor_view(world, placement.name, np.random.default_rng(0), config)
    assert ground_truth(world).support_of(placement.name) == "floor_0"
    item, base = world.objects[placement.name].pose.position, world.base_pose().position
    assert 1.0 - 0.05 <= np.linalg.norm(item[:2] - base[:2]) <= 1.5 + 0.05
    classes = tuple(sorted({p.label for p in layout.movables}))
    _, labels = instance_boxes(robot.camera.read(), classes, min_pixels=30)
    assert classes.index(placement.label) in labels
    with pytest.raises(ConfigError, match="floor_distance"):
        ViewConfig(floor_distance=(2.0, 1.0))


@pytest.mark.parametrize("fraction", ["handed_fraction", "floor_fraction"])
def test_renders_of_handed_and_dropped_items_put_every_item_back_where_the_layout_placed_it(robot, fraction):
    config = RenderConfig(first_seed=3, layouts=1, views_per_layout=3, held_fraction=0.0, randomise=False,
                          **{fraction: 1.0})
    classes = ("person", "cup", "hammer", "spanner", "screwdriver", "brush", "spray_bottle")
    renders = render_set(robot, classes, config, progress=False)
    assert len(renders) == 3 and robot.world.person_holds is None
    supports = {p.name: p.support for p in robot.world.layout.movables}
    assert {n: ground_truth(robot.world).support_of(n) for n in supports} == supports
    with pytest.raises(ConfigError, match="must be <= 1"):
        RenderConfig(held_fraction=0.5, item_fraction=0.4, handed_fraction=0.2)
    with pytest.raises(ConfigError, match="must be <= 1"):
        RenderConfig(held_fraction=0.5, floor_fraction=0.6)
