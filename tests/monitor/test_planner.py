"""The PDDL domain parses, plans reach their goals, and the state sequence is the progression."""

from __future__ import annotations

import pytest

from vigil.monitor.planner import Planner, PlanningError, ground, problem_text, progress
from vigil.monitor.tasks import TaskError, parse_task

pytestmark = pytest.mark.fast

OBJECTS = {
    "robot_0": "robot",
    "person_0": "person",
    "cup_0": "cup",
    "table_0": "table",
    "toolbox_0": "toolbox",
}
START = {
    ("away", "robot_0"),
    ("hand_free", "robot_0"),
    ("on", "cup_0", "table_0"),
    ("free", "robot_0", "cup_0"),
}


@pytest.fixture(scope="module")
def planner():
    return Planner()


def test_fetch_plan_has_one_transformation_and_progresses_by_hand(planner):
    plan = planner.solve(OBJECTS, START, {("holding", "robot_0", "cup_0")})
    names = [a[0] for a in plan.actions]
    assert names.count("grasp_start") == 1 and names.count("grasp_end") == 1
    assert names.index("grasp_start") < names.index("grasp_end")
    assert len(plan.states) == len(plan.actions) + 1 and plan.states[0] == frozenset(START)
    after = dict(zip(plan.actions, plan.states[1:], strict=True))
    grasped = after[("grasp_end", "robot_0", "cup_0", "table_0")]
    assert ("holding", "robot_0", "cup_0") in grasped
    assert ("on", "cup_0", "table_0") not in grasped and ("hand_free", "robot_0") not in grasped
    approached = after[("approach", "robot_0", "table_0")]
    assert ("close_to", "robot_0", "table_0") in approached and ("away", "robot_0") not in approached


def test_hand_over_plan_from_a_holding_state(planner):
    state = {("close_to", "robot_0", "table_0"), ("holding", "robot_0", "cup_0"), ("arm_raised", "robot_0")}
    plan = planner.solve(OBJECTS, state, {("holding", "person_0", "cup_0")})
    assert [a[0] for a in plan.actions] == [
        "localize",
        "leave",
        "approach",
        "hand_over_start",
        "hand_over_end",
    ]
    assert ("hand_free", "robot_0") in plan.final_state


def test_leaving_one_thing_leaves_the_robot_close_to_nothing_so_a_dropped_item_is_grasped_first(planner):
    objects = {**OBJECTS, "floor_0": "floor"}
    near_the_drop = {("close_to", "robot_0", "cup_0"), ("close_to", "robot_0", "floor_0"),
                     ("on", "cup_0", "floor_0"), ("found", "robot_0", "cup_0"),
                     ("found", "robot_0", "toolbox_0"),
                     ("free", "robot_0", "cup_0"), ("hand_free", "robot_0"), ("hand_open", "robot_0"),
                     ("lid_open", "toolbox_0")}
    leave = ground(planner.domain, (("leave", "robot_0", "cup_0"),), objects)
    left = progress(frozenset(near_the_drop), leave)[-1]
    assert not any(a[0] == "close_to" for a in left) and ("away", "robot_0") in left
    plan = planner.solve(objects, near_the_drop, {("inside", "cup_0", "toolbox_0")})
    names = [a[0] for a in plan.actions]
    assert names.index("grasp_end") < names.index("approach")  # not after walking away from it
    assert ("inside", "cup_0", "toolbox_0") in plan.final_state


def test_progression_rejects_an_action_whose_precondition_fails(planner):
    problem = planner.parse(problem_text(OBJECTS, START, {("holding", "robot_0", "cup_0")}))
    with pytest.raises(PlanningError, match=r"grasp_end\(robot_0, cup_0, table_0\): precondition \(close_to"):
        progress(frozenset(START), ground(problem, (("grasp_end", "robot_0", "cup_0", "table_0"),), OBJECTS))


def test_unreachable_goal_unknown_object_and_malformed_pddl_are_clear(planner):
    with pytest.raises(PlanningError, match="no plan reaches the goal"):
        planner.solve(OBJECTS, {("away", "robot_0")}, {("inside", "cup_0", "toolbox_0")})
    with pytest.raises(PlanningError, match="names unknown object.*mug_0"):
        planner.solve(OBJECTS, START, {("holding", "robot_0", "mug_0")})
    with pytest.raises(PlanningError, match="malformed PDDL"):
        planner.parse("(define (problem broken) (:domain vigil) (:objects cup_0 - cup")


def test_tasks_become_ordered_subgoals():
    task = parse_task("Collect the spray bottle from the table and hand it to the person.")
    assert task.item == "spray_bottle_0" and task.source == "table_0"
    assert task.subgoals == (
        frozenset({("holding", "robot_0", "spray_bottle_0")}),
        frozenset({("holding", "person_0", "spray_bottle_0")}),
    )
    put = parse_task("put away the hammer in the toolbox")
    assert [next(iter(g))[0] for g in put.subgoals] == ["lid_open", "holding", "inside"]
    assert task.named == {"spray_bottle_0", "person_0"} and put.named == {"hammer_0", "toolbox_0"}


def test_unknown_tasks_and_objects_list_the_valid_ones():
    with pytest.raises(TaskError, match="unknown task 'dance'; known tasks: collect <object>"):
        parse_task("dance")
    with pytest.raises(TaskError, match="cannot put away 'cup'; valid objects: hammer, screwdriver"):
        parse_task("put away the cup in the toolbox")
    with pytest.raises(TaskError, match="unknown place 'floor'"):
        parse_task("collect the cup from the floor and hand it to the person")


def test_a_malformed_domain_fails_when_the_planner_is_made_and_plans_do_not_pay_for_parsing(
        tmp_path, monkeypatch):
    import vigil.monitor.planner as planning

    broken = tmp_path / "domain.pddl"
    broken.write_text("(define (domain vigil) (:predicates (on ?x ?y)")
    with pytest.raises(PlanningError, match="malformed PDDL domain"):
        Planner(broken)
    fresh = Planner()

    def no_parsing(text):
        raise AssertionError("a plan parsed the domain")

    monkeypatch.setattr(planning, "parse_domain", no_parsing)
    plan = fresh.solve(OBJECTS, START, {("holding", "robot_0", "cup_0")})
    assert plan.steps


def test_a_small_problem_searched_in_process_gets_as_short_a_plan_as_fast_downward(planner, monkeypatch):
    """A template's planner searches breadth-first without calling Fast Downward; its plans
    are as short as Fast Downward's, and a search past its bound on states falls back to it."""
    from vigil.monitor import fast_downward
    from vigil.monitor.library import TEMPLATES, example_states

    searched = []
    original = fast_downward.FastDownward.solve
    monkeypatch.setattr(fast_downward.FastDownward, "solve",
                        lambda self, *a: searched.append(a) or original(self, *a))
    compared = []
    for name, goal, state in list(example_states())[::8]:
        template = TEMPLATES[name]
        problem = template.problem(goal, state)
        small = planner.restricted(template.actions)
        try:
            plan = small.solve(*problem)
        except PlanningError:
            continue
        assert searched == []
        full = Planner(small.domain_path, cache_size=0).solve(*problem)
        assert len(plan.steps) == len(full.steps) and goal <= plan.final_state
        searched.clear()
        compared.append((template, problem, len(plan.steps)))
    assert len(compared) >= 8
    template, problem, length = compared[-1]
    bounded = planner.restricted(template.actions, small_states=1)
    assert len(bounded.solve(*problem).steps) == length and len(searched) == 1
