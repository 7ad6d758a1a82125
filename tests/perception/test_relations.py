"""Each predicate of L, true and false, on constructed geometry."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vigil.hal.geometry import Pose
from vigil.perception.localisation import ObjectGeometry
from vigil.perception.relations import (
    PREDICATES,
    RelationConfig,
    Relations,
    RelationScene,
    SceneObject,
    Viewpoint,
)
from vigil.perception.state import perceived_state

pytestmark = pytest.mark.fast

# the robot looks along +x from the origin, 1 m up: left is +y
VIEW = Viewpoint.from_camera(Pose.from_matrix(np.array(
    [[0.0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, 1.0], [0, 0, 0, 1]])))


def box(name: str, label: str, low, high, confidence: float = 1.0) -> SceneObject:
    low, high = np.asarray(low, float), np.asarray(high, float)
    return SceneObject(name, label, ObjectGeometry((low + high) / 2, low, high), confidence)


TABLE = box("table_0", "table", (1.7, -0.6, 0.0), (2.3, 0.6, 0.75))
TOOLBOX = box("toolbox_0", "toolbox", (1.8, 1.0, 0.0), (2.2, 1.3, 0.18))
CUP = box("cup_0", "cup", (1.8, -0.1, 0.75), (1.88, -0.02, 0.85))
SPANNER = box("spanner_0", "spanner", (1.9, 1.1, 0.012), (2.1, 1.15, 0.02))
HAMMER = box("hammer_0", "hammer", (2.1, -0.05, 0.75), (2.2, 0.25, 0.78))
HELD = box("brush_0", "brush", (0.5, -0.05, 0.9), (0.6, 0.05, 0.95))
SHELF = box("shelf_0", "shelf", (1.7, -2.5, 0.0), (2.1, -1.6, 1.2))
BOTTLE_BY_CUP = box("spray_bottle_0", "spray_bottle", (1.8, -0.2, 0.75), (1.86, -0.12, 0.95))
BOTTLE_BY_HAMMER_END = box("spray_bottle_0", "spray_bottle", (2.1, 0.27, 0.75), (2.16, 0.33, 0.95))
BOTTLE_BY_HAMMER_MIDDLE = box("spray_bottle_0", "spray_bottle", (2.22, 0.05, 0.75), (2.28, 0.11, 0.95))


def scene(*objects: SceneObject, gripper=(0.55, 0.0, 0.92)) -> RelationScene:
    return RelationScene({o.name: o for o in objects}, VIEW, None if gripper is None else np.asarray(gripper))


ALL = scene(TABLE, TOOLBOX, CUP, SPANNER, HAMMER, HELD, SHELF)
EMPTY_BOX = scene(TABLE, TOOLBOX, CUP, HAMMER)
CASES = [  # predicate, args, scene, expected
    ("CloseTo", ("cup_0", "hammer_0"), ALL, True),
    ("CloseTo", ("cup_0", "spanner_0"), ALL, False),
    ("Found", ("cup",), ALL, True),
    ("Found", ("door",), ALL, False),
    ("Free", ("cup_0",), ALL, True),
    ("Free", ("brush_0",), ALL, False),
    ("Free", ("cup_0",), scene(TABLE, CUP, BOTTLE_BY_CUP), False),  # 2 cm from its side
    ("Free", ("hammer_0",), scene(TABLE, HAMMER, BOTTLE_BY_HAMMER_END), True),  # by its end, 2 cm off
    # 2 cm apart: the lying hammer stays below where the hand closes on the bottle, not the other way
    ("Free", ("spray_bottle_0",), scene(TABLE, HAMMER, BOTTLE_BY_HAMMER_MIDDLE), True),
    ("Free", ("hammer_0",), scene(TABLE, HAMMER, BOTTLE_BY_HAMMER_MIDDLE), False),
    # the hammer seen again as a brush: a second hypothesis for it, not a neighbour
    ("Free", ("hammer_0",), scene(TABLE, dataclasses.replace(HAMMER, same_as=frozenset({"brush_1"})),
                                  dataclasses.replace(HAMMER, name="brush_1", label="brush")), True),
    ("Free", ("hammer_0",), scene(TABLE, HAMMER, dataclasses.replace(HAMMER, name="brush_1", label="brush")),
     False),
    ("Holding", ("brush_0",), ALL, True),
    ("Holding", ("cup_0",), ALL, False),
    ("Inside", ("spanner_0", "toolbox_0"), ALL, True),
    ("Inside", ("cup_0", "toolbox_0"), ALL, False),
    ("On", ("cup_0", "table_0"), ALL, True),
    ("On", ("spanner_0", "table_0"), ALL, False),
    ("On", ("table_0", "floor_0"), ALL, True),
    ("On", ("cup_0", "floor_0"), ALL, False),
    ("InFront", ("brush_0", "table_0"), ALL, True),
    ("InFront", ("table_0", "brush_0"), ALL, False),
    ("Left", ("toolbox_0", "table_0"), ALL, True),
    ("Left", ("shelf_0", "table_0"), ALL, False),
    ("Right", ("shelf_0", "cup_0"), ALL, True),
    ("Right", ("toolbox_0", "cup_0"), ALL, False),
    ("Under", ("table_0", "cup_0"), ALL, True),
    ("Under", ("cup_0", "table_0"), ALL, False),
    ("Behind", ("table_0", "brush_0"), ALL, True),
    ("Behind", ("brush_0", "table_0"), ALL, False),
    ("Clear", ("shelf_0",), ALL, True),
    ("Clear", ("table_0",), ALL, False),
    ("Empty", ("toolbox_0",), EMPTY_BOX, True),
    ("Empty", ("toolbox_0",), ALL, False),
]


@pytest.mark.parametrize("predicate, args, where, expected", CASES,
                         ids=[f"{c[0]}{c[1]}={c[3]}" for c in CASES])
def test_predicate(predicate, args, where, expected):
    assert Relations().holds(predicate, args, where) is expected


def test_every_predicate_has_a_true_and_a_false_case():
    assert {(c[0], c[3]) for c in CASES} == {(p, v) for p in PREDICATES for v in (True, False)}


def test_thresholds_come_from_config():
    assert not Relations(RelationConfig(close_distance=0.1)).holds("CloseTo", ("cup_0", "hammer_0"), ALL)
    assert Relations().holds("CloseTo", ("cup_0", "hammer_0"), ALL)


def test_close_to_is_within_close_distance_of_the_extent():
    base = box("robot_0", "robot", (1.0, -0.2, 0.0), (1.4, 0.2, 0.4)).geometry  # 0.3 m before the table
    assert Relations().close(base, TABLE.geometry)
    assert not Relations(RelationConfig(close_distance=0.25)).close(base, TABLE.geometry)


def test_holding_needs_the_gripper():
    assert not Relations().holds("Holding", ("brush_0",), scene(HELD, gripper=None))


def test_unknown_class_predicate_and_arity_are_clear_errors():
    relations = Relations()
    with pytest.raises(ValueError, match="unknown class 'unicorn'; the objects of L: cup"):
        relations.holds("Found", ("unicorn",), ALL)
    with pytest.raises(ValueError, match="unknown predicate 'Above'"):
        relations.holds("Above", ("cup_0", "table_0"), ALL)
    with pytest.raises(ValueError, match="On takes 2 argument"):
        relations.holds("On", ("cup_0",), ALL)


def test_perceived_state_holds_atoms_with_the_weakest_confidence():
    weak_cup = box("cup_0", "cup", CUP.geometry.low, CUP.geometry.high, confidence=0.4)
    state = perceived_state(scene(TABLE, weak_cup, HAMMER), Relations())
    assert state.confidence("On", "cup_0", "table_0") == pytest.approx(0.4)
    assert state.confidence("Found", "table") == pytest.approx(1.0)
    assert state.holds("On", "table_0", "floor_0")
    assert not state.holds("Clear", "table_0")
    assert state.confidence("Inside", "cup_0", "table_0") == 0.0


def test_an_object_inside_a_container_is_not_on_the_floor():
    assert not Relations().holds("On", ("spanner_0", "floor_0"), ALL)
    assert Relations().holds("On", ("spanner_0", "floor_0"), scene(SPANNER))


def test_left_and_right_use_the_middle_of_the_extent_not_the_mean_point():
    # a wide table whose seen points crowd on its right end (mean at y = -0.5, extent -0.6..0.6)
    seen = ObjectGeometry(np.array([2.0, -0.5, 0.5]), np.array([1.7, -0.6, 0.0]), np.array([2.3, 0.6, 0.75]))
    table = SceneObject("table_0", "table", seen)
    cup = box("cup_0", "cup", (2.0, -0.4, 0.75), (2.05, -0.35, 0.85))
    assert Relations().holds("Right", ("cup_0", "table_0"), scene(table, cup))


def test_in_front_counts_what_a_nearer_object_hides_of_the_one_behind_by_its_box():
    # the held brush hides the table's middle: the table's points lie only to the brush's left
    seen_part = box("table_0", "table", (1.7, 0.1, 0.0), (2.3, 0.6, 0.75))
    relations = Relations()
    assert not relations.holds("InFront", ("brush_0", "table_0"), scene(seen_part, HELD))
    whole_box = dataclasses.replace(seen_part, box_lateral=(-0.6, 0.6))
    assert relations.holds("InFront", ("brush_0", "table_0"), scene(whole_box, HELD))
    aside = dataclasses.replace(seen_part, box_lateral=(0.1, 0.6))
    assert not relations.holds("InFront", ("brush_0", "table_0"), scene(aside, HELD))


def test_in_front_holds_for_an_object_that_goes_on_behind_the_nearer_one():
    seen_part = box("table_0", "table", (1.7, 0.1, 0.0), (2.3, 0.6, 0.75))  # beside the brush only
    hidden = dataclasses.replace(seen_part, occluded_by=frozenset({"brush_0"}))
    relations = Relations()
    assert relations.holds("InFront", ("brush_0", "table_0"), scene(hidden, HELD))
    assert relations.holds("Behind", ("table_0", "brush_0"), scene(hidden, HELD))
    assert not relations.holds("InFront", ("table_0", "brush_0"), scene(hidden, HELD))  # depth first


def test_a_neighbour_too_weak_to_be_found_does_not_block_free_when_configured():
    weak_bottle = dataclasses.replace(BOTTLE_BY_CUP, confidence=0.1)
    where = scene(TABLE, CUP, weak_bottle)
    lenient = Relations(RelationConfig(blocker_confidence=0.2))
    assert not Relations().holds("Free", ("cup_0",), where)
    assert lenient.holds("Free", ("cup_0",), where)
    assert not lenient.holds("Free", ("cup_0",), scene(TABLE, CUP, BOTTLE_BY_CUP))
    with pytest.raises(ValueError, match="blocker_confidence"):
        RelationConfig(blocker_confidence=1.5)
