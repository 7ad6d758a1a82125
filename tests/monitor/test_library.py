"""The plan library's templates plan from their example states, and naive Bayes picks them."""

from __future__ import annotations

import pytest

from vigil.monitor.library import TEMPLATES, example_states
from vigil.monitor.planner import Planner
from vigil.monitor.selection import trained_selector
from vigil.monitor.tasks import PERSON, ROBOT, TOOLBOX

pytestmark = pytest.mark.fast

TRANSFORMATIONS = (
    "grasp",
    "grasp_from_inside",
    "place",
    "put_inside",
    "hand_over",
    "open",
    "close",
    "lift",
    "push",
    "spin",
    "dispose",
)


def _first_example_per_template():
    seen = {}
    for template, goal, state in example_states():
        if template not in seen and ("away", ROBOT) in state and ("found", ROBOT, PERSON) not in state:
            seen[template] = (goal, state)
    return seen


@pytest.mark.parametrize("template", sorted(TEMPLATES))
def test_each_template_plans_with_at_most_one_transformation(template):
    goal, state = _first_example_per_template()[template]
    plan = Planner().solve(*TEMPLATES[template].problem(goal, state))
    assert goal <= plan.final_state
    starts = [a[0] for a in plan.actions if a[0].endswith("_start")]
    assert len(starts) <= 1 and all(s.removesuffix("_start") in TRANSFORMATIONS for s in starts)


def test_naive_bayes_picks_the_plan_for_constructed_states():
    selector, held_out_accuracy = trained_selector()
    assert held_out_accuracy > 0.95
    cup = "cup_0"
    on_shelf = frozenset({("away", ROBOT), ("hand_free", ROBOT), ("on", cup, "shelf_0")})
    in_box = frozenset({("close_to", ROBOT, TOOLBOX), ("hand_free", ROBOT), ("inside", cup, TOOLBOX)})
    held = frozenset({("holding", ROBOT, cup), ("close_to", ROBOT, "table_0")})
    assert selector.select(frozenset({("holding", ROBOT, cup)}), on_shelf).name == "fetch_from_surface"
    assert selector.select(frozenset({("holding", ROBOT, cup)}), in_box).name == "fetch_from_container"
    assert selector.select(frozenset({("holding", PERSON, cup)}), held).name == "hand_over"
    assert selector.select(frozenset({("inside", cup, TOOLBOX)}), held).name == "put_inside"
