"""Views become remembered objects by class and place, not by perception's per-batch names."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.config import ConfigError
from vigil.monitor.association import AssociationConfig, associate
from vigil.perception.detection import Detection
from vigil.perception.localisation import ObjectGeometry
from vigil.perception.pipeline import PerceivedObject

pytestmark = pytest.mark.fast

NEAREST = AssociationConfig(mode="nearest", match_distance=0.5, new_confidence=0.5)


def box(x: float, y: float, size: float = 0.1) -> ObjectGeometry:
    centre = np.array([x, y, 0.8])
    return ObjectGeometry(centre, centre - size / 2, centre + size / 2)


def seen(name: str, confidence: float, x: float, y: float) -> PerceivedObject:
    label = name.rsplit("_", 1)[0]
    return PerceivedObject(name, label, confidence, Detection(label, confidence, (0, 0, 1, 1)), 0,
                           np.zeros((2, 2), bool), box(x, y))


def test_a_stray_box_more_confident_than_the_cup_does_not_take_the_cups_name_or_place():
    memory = {"cup_0": box(1.0, 1.0), "table_0": box(1.0, 1.2, 0.8)}
    views = [seen("cup_0", 0.9, 3.0, 3.0), seen("cup_1", 0.7, 1.02, 1.0)]  # per-batch names, by score
    assert associate(views, memory, NEAREST) == {"cup_0": "cup_1", "cup_1": "cup_0"}


def test_a_second_view_of_one_object_and_a_weak_stray_box_are_dropped():
    memory = {"cup_0": box(1.0, 1.0)}
    views = [seen("cup_0", 0.9, 1.0, 1.0), seen("cup_1", 0.6, 1.05, 1.0), seen("cup_2", 0.3, 4.0, 4.0)]
    assert associate(views, memory, NEAREST) == {"cup_0": "cup_0"}
    first_batch = associate([seen("cup_0", 0.9, 2.0, 2.0), seen("cup_1", 0.8, 2.1, 2.0)], {}, NEAREST)
    assert first_batch == {"cup_0": "cup_0"}


def test_by_name_keeps_perceptions_names_and_a_bad_mode_is_named():
    views = [seen("cup_0", 0.9, 3.0, 3.0)]
    assert associate(views, {"cup_0": box(0.0, 0.0)}, AssociationConfig()) == {"cup_0": "cup_0"}
    with pytest.raises(ConfigError, match="association.mode"):
        AssociationConfig(mode="closest")


def test_a_weak_view_starts_an_instance_the_task_names_but_not_a_second_one():
    config = AssociationConfig(mode="nearest", match_distance=0.5, expected_confidence=0.2)
    weak = [seen("hammer_0", 0.3, 1.0, 1.0)]
    assert associate(weak, {}, config) == {}
    assert associate(weak, {}, config, frozenset({"hammer_0"})) == {"hammer_0": "hammer_0"}
    far = [seen("hammer_0", 0.3, 4.0, 4.0)]  # hammer_1 is not the task's hammer
    assert associate(far, {"hammer_0": box(1.0, 1.0)}, config, frozenset({"hammer_0"})) == {}
    with pytest.raises(ConfigError, match="expected_confidence"):
        AssociationConfig(expected_confidence=1.5)
    persons = AssociationConfig(mode="nearest", expected_confidence=0.2,
                                expected_confidence_by_class={"person": 0.5})
    stray = [seen("person_0", 0.3, 1.0, 1.0)]
    assert associate(stray, {}, persons, frozenset({"person_0"})) == {}
    assert associate(weak, {}, persons, frozenset({"hammer_0"})) == {"hammer_0": "hammer_0"}
    with pytest.raises(ConfigError, match="expected_confidence_by_class.person"):
        AssociationConfig(expected_confidence_by_class={"person": 2.0})


def test_part_of_a_table_seen_as_a_shelf_is_the_table_but_a_shelf_beside_it_is_a_shelf():
    memory = {"table_0": box(1.0, 1.0, 0.8)}
    corner = [seen("shelf_0", 0.9, 1.2, 1.2)]  # a 0.1 m view inside the table's footprint
    assert associate(corner, memory, NEAREST) == {}
    beside = [seen("shelf_0", 0.9, 1.42, 1.0)]  # a third of it over the table's edge
    assert associate(beside, memory, NEAREST) == {"shelf_0": "shelf_0"}
    on_table = [seen("hammer_0", 0.9, 1.2, 1.2)]  # an item on the table is not furniture
    assert associate(on_table, memory, NEAREST) == {"hammer_0": "hammer_0"}
    with pytest.raises(ConfigError, match="inside_furniture"):
        AssociationConfig(inside_furniture=2.0)


def test_a_person_inside_furniture_is_that_furniture_but_one_beside_it_a_person():
    memory = {"shelf_0": box(1.0, 1.0, 0.8)}
    boxes = [seen("person_0", 0.9, 1.1, 1.0)]  # a shelf's boxes seen as a person
    assert associate(boxes, memory, NEAREST, frozenset({"person_0"})) == {}
    beside = [seen("person_0", 0.9, 1.47, 1.0)]
    assert associate(beside, memory, NEAREST, frozenset({"person_0"})) == {"person_0": "person_0"}


def test_an_item_seen_on_an_item_of_another_class_is_that_item_while_its_own_lies_elsewhere():
    brush = box(1.5, 1.0)
    hammer_view = [seen("hammer_0", 0.6, 1.51, 1.0)]  # the brush, seen as a hammer
    assert associate(hammer_view, {"brush_0": brush, "hammer_0": box(1.0, 1.0)}, NEAREST) == {}
    # the hammer's first view there starts it (no hammer remembered elsewhere) ...
    assert associate(hammer_view, {"brush_0": brush}, NEAREST) == {"hammer_0": "hammer_0"}
    # ... and one that touches the hammer remembered there is the hammer
    memory = {"brush_0": brush, "hammer_0": box(1.52, 1.0)}
    assert associate(hammer_view, memory, NEAREST) == {"hammer_0": "hammer_0"}
    with pytest.raises(ConfigError, match="on_other_item"):
        AssociationConfig(on_other_item=-0.1)


def test_of_two_boxes_of_one_tool_the_tasks_item_is_kept_else_the_more_confident():
    memory = {"screwdriver_0": box(1.0, 1.0)}
    views = [seen("screwdriver_0", 1.0, 1.0, 1.0), seen("spanner_0", 0.78, 1.02, 1.0)]
    aliases = {"screwdriver_0": frozenset({"spanner_0"}), "spanner_0": frozenset({"screwdriver_0"})}
    assert associate(views, memory, NEAREST) == {"screwdriver_0": "screwdriver_0", "spanner_0": "spanner_0"}
    assert associate(views, memory, NEAREST, aliases=aliases) == {"screwdriver_0": "screwdriver_0"}
    assert associate(views, memory, NEAREST, frozenset({"spanner_0"}), aliases) == {
        "spanner_0": "spanner_0"}  # the task's spanner, under a stronger screwdriver's box
    assert associate(views, memory, NEAREST, frozenset({"screwdriver_0"}), aliases) == {
        "screwdriver_0": "screwdriver_0"}
