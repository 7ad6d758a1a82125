"""Grasp planning from geometry alone, no simulator: the grasps that suit an object where it
lies, their poses and where the hand lines up before coming in."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.monitor.skills.grasp_planning import GraspPlanner, GraspPlanningConfig
from vigil.perception.localisation import ObjectGeometry

pytestmark = pytest.mark.fast

CONFIG = GraspPlanningConfig()


def _extent(low, high, axis=None) -> ObjectGeometry:
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    return ObjectGeometry((low + high) / 2, low, high, None if axis is None else np.asarray(axis, float))


TABLE = _extent((0.8, -0.4, 0.0), (1.4, 0.4, 0.72))
SHELF = _extent((0.8, -0.5, 0.0), (1.2, 0.5, 1.2))  # its lower board at 0.4 m, a board above


class Surroundings:
    """Extents by name and a base standing at `base`; counts the reads of where it stands."""

    def __init__(self, extents: dict[str, ObjectGeometry], base=(0.0, 0.0)) -> None:
        self.extents, self.base, self.base_reads = extents, np.asarray(base, dtype=float), 0

    def geometry(self, name: str) -> ObjectGeometry | None:
        return self.extents.get(name)

    def located(self, name: str) -> ObjectGeometry:
        return self.extents[name]

    def known(self) -> dict[str, ObjectGeometry]:
        return dict(self.extents)

    def base_xy(self) -> np.ndarray:
        self.base_reads += 1
        return self.base


def _planner(**extents: ObjectGeometry) -> tuple[GraspPlanner, Surroundings]:
    surroundings = Surroundings(extents)
    return GraspPlanner(CONFIG, surroundings), surroundings


def test_a_cup_standing_on_a_table_is_grasped_from_the_side_half_way_up_and_come_onto_straight():
    cup = _extent((0.96, -0.04, 0.72), (1.04, 0.04, 0.82))
    planner, surroundings = _planner(table_0=TABLE, cup_0=cup)
    assert planner.kinds(cup, "table_0") == ("side",)
    assert surroundings.base_reads == 0  # the choice needs no view of the base
    candidates = planner.candidates(cup, "side")
    [(grasp, starts)] = candidates.options
    approach = grasp.rotation[:, 2]
    assert approach == pytest.approx([1.0, 0.0, 0.0])  # from the base, level
    short = CONFIG.palm_offset - CONFIG.palm_clearance  # the palm short of the cup's far side
    assert grasp.position == pytest.approx([1.0 - (0.04 - short), 0.0, 0.77])
    backs = [float((grasp.position - start.position) @ approach) for start in starts]
    assert backs == pytest.approx(list(CONFIG.side_approach_distances))  # nearest last
    assert planner.entry(cup, "table_0", starts[0], "side").position[0] == pytest.approx(
        starts[0].position[0] - CONFIG.side_entry_back)


@pytest.mark.parametrize("axis, kinds", [((1.0, 0.0, 0.0), ("pitched", "top_down")),
                                         ((0.0, 1.0, 0.0), ("top_down",))])
def test_a_flat_tool_on_a_table_is_pitched_along_the_view_else_taken_from_above(axis, kinds):
    hammer = _extent((0.85, -0.15, 0.72), (1.15, 0.15, 0.75), axis)
    planner, _ = _planner(table_0=TABLE, hammer_0=hammer)
    assert planner.kinds(hammer, "table_0") == kinds
    grasp, _ = planner.candidates(hammer, kinds[0]).options[0]
    assert abs(float(grasp.rotation[:, 1] @ hammer.axis)) < 1e-9  # the fingers close across the handle


def test_under_a_shelf_board_the_pitched_hand_lines_up_outside_the_shelf():
    tool = _extent((0.9, -0.1, 0.4), (1.1, 0.1, 0.43), (1.0, 0.0, 0.0))
    planner, _ = _planner(shelf_0=SHELF, screwdriver_0=tool)
    assert planner.covered(tool, "shelf_0")
    assert planner.kinds(tool, "shelf_0") == ("pitched", "top_down")
    grasp, starts = planner.candidates(tool, "pitched").options[0]
    pitch = np.deg2rad(CONFIG.pitched_grasp_deg)
    assert grasp.rotation[:, 2] == pytest.approx([np.cos(pitch), 0.0, -np.sin(pitch)])
    tips = grasp.position + CONFIG.finger_reach * grasp.rotation[:, 2]
    assert tips[2] >= tool.low[2]  # the fingertips stay above the board
    entry = planner.entry(tool, "shelf_0", starts[0], "pitched")
    assert entry.position == pytest.approx([SHELF.low[0] - CONFIG.entry_margin, *starts[0].position[1:]])
    assert entry.quaternion == pytest.approx(starts[0].quaternion)


def test_on_the_floor_under_a_table_the_table_covers_it_and_in_the_open_nothing_does():
    under = _extent((1.0, -0.03, 0.0), (1.2, 0.03, 0.03), (1.0, 0.0, 0.0))
    planner, _ = _planner(table_0=TABLE, spanner_0=under)
    assert planner.cover(under, "floor_0") is TABLE
    assert planner.kinds(under, "floor_0") == ("pitched", "top_down")
    open_floor = under.shifted(np.array([-0.6, 0.0, 0.0]))
    assert planner.cover(open_floor, "floor_0") is None
    assert planner.kinds(open_floor, "floor_0") == ("top_down",)


def test_a_tall_object_on_the_floor_is_taken_from_above_near_its_top_then_lower_down_to_half_way():
    bottle = _extent((0.47, -0.03, 0.0), (0.53, 0.03, 0.2))
    planner, _ = _planner(spray_bottle_0=bottle)
    assert planner.kinds(bottle, "floor_0") == ("top_down",)
    options = planner.candidates(bottle, "top_down").options
    assert [float(grasp.position[2]) for grasp, _ in options] == pytest.approx([0.16, 0.14, 0.12, 0.10])
    for grasp, starts in options:
        assert grasp.rotation[:, 2] == pytest.approx([0.0, 0.0, -1.0])  # straight down
        above = [float(start.position[2] - grasp.position[2]) for start in starts]
        assert above == pytest.approx(list(CONFIG.approach_heights))  # from highest first
    assert planner.entry(bottle, "floor_0", options[0][1][0], "top_down") is None  # in the open: no line-up
