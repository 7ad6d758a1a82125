"""What the skills remember about objects (no simulator): grasps tried in vain, sides to avoid."""

from __future__ import annotations

import pytest

from vigil.monitor.skills.memory import SkillMemory

pytestmark = pytest.mark.fast


def test_grasps_tried_in_vain_come_last_until_every_kind_was_then_all_again_best_first():
    memory = SkillMemory()
    kinds = ("pitched", "top_down")
    assert memory.untried_first("hammer_0", kinds) == ["pitched", "top_down"]
    memory.note_failed_grasp("hammer_0", "pitched")
    assert memory.untried_first("hammer_0", kinds) == ["top_down", "pitched"]
    assert memory.untried_first("cup_0", kinds) == ["pitched", "top_down"]  # per item
    memory.note_failed_grasp("hammer_0", "top_down")
    assert memory.untried_first("hammer_0", kinds) == ["pitched", "top_down"]
    assert memory.failed_grasps["hammer_0"] == set()


def test_sides_are_remembered_per_object_and_looks_are_forgotten_when_what_is_inside_changed():
    memory = SkillMemory()
    memory.note_blocked("toolbox_0", (0, 1.0))
    memory.note_offered("person_0", (1, -1.0))
    memory.looks("toolbox_0").add((0, -1.0))
    assert memory.blocked("toolbox_0") == {(0, 1.0)} and memory.blocked("table_0") == set()
    assert memory.offered("person_0") == {(1, -1.0)}
    assert memory.looks("toolbox_0") == {(0, -1.0)}
    memory.forget_looks("toolbox_0")
    assert memory.looks("toolbox_0") == set()
