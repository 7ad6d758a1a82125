"""What the rest of a plan needs of its predicted states, for monitoring against S_P."""

from __future__ import annotations

import pytest

from vigil.monitor.planner import Planner
from vigil.monitor.prediction import expectation

pytestmark = pytest.mark.fast

OBJECTS = {"robot_0": "robot", "person_0": "person", "cup_0": "cup", "table_0": "table",
           "toolbox_0": "toolbox"}
HELD = {("close_to", "robot_0", "table_0"), ("holding", "robot_0", "cup_0"), ("arm_raised", "robot_0"),
        ("found", "robot_0", "person_0")}


def test_the_remaining_steps_need_what_no_step_between_makes_hold():
    plan = Planner().solve(OBJECTS, HELD, {("holding", "person_0", "cup_0")})
    assert [s.name for s in plan.steps] == ["leave", "approach", "hand_over_start", "hand_over_end"]
    after_leave = expectation(plan, 1)
    # the person must still be where they were found and the cup still held, for the approach
    # and the hand-over; CloseTo the person is the approach's to make, not a need of S_1
    assert after_leave.hold[("found", "robot_0", "person_0")].name == "approach"
    assert after_leave.hold[("holding", "robot_0", "cup_0")].name == "hand_over_start"
    assert ("close_to", "robot_0", "person_0") not in after_leave.atoms
    gone = frozenset(after_leave.hold) - {("found", "robot_0", "person_0")}
    assert [s.name for s in after_leave.broken(gone).values()] == ["approach"]
    assert not expectation(plan, len(plan.steps)).atoms
