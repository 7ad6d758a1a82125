"""A task's outcome by the simulator's ground truth: where the item really is, not what the
monitor believes."""

from __future__ import annotations

import pytest

from vigil.hal import load_robot_config, make_robot
from vigil.monitor.judge import judge
from vigil.monitor.tasks import parse_task


@pytest.fixture
def robot():
    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": 3, "sim.layout.distractors_max": 0}))
    yield robot.connect()
    robot.close()


def test_a_collect_task_succeeds_only_once_the_person_really_holds_the_item(robot):
    task = parse_task("collect the cup from the table and hand it to the person")
    before = judge(robot, task)
    assert not before.success and before.where.startswith(("on ", "inside "))
    robot.world.person_holds = robot.world.get("cup_0")
    after = judge(robot, task)
    assert after.success and after.where == "held by person_0"


def test_a_put_away_task_is_not_done_while_the_tool_lies_elsewhere(robot):
    verdict = judge(robot, parse_task("put away the hammer in the toolbox"))
    assert not verdict.success and "inside toolbox_0" not in verdict.where


def test_without_a_simulator_there_is_no_judgement():
    robot = make_robot(load_robot_config("backend/serial"))  # built, never connected
    assert judge(robot, parse_task("put away the hammer in the toolbox")) is None
