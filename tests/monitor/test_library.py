"""The plan library's templates plan from their example states, and naive Bayes picks them."""

from __future__ import annotations

import pytest

from vigil.monitor.library import TEMPLATES, example_states, scratch_problem
from vigil.monitor.planner import Planner, PlanningError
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


@pytest.fixture(scope="module")
def planner():
    return Planner()


@pytest.mark.parametrize("template", sorted(TEMPLATES))
def test_each_template_plans_with_exactly_its_one_transformation(planner, template):
    goal, state = _first_example_per_template()[template]
    chosen = TEMPLATES[template]
    plan = planner.restricted(chosen.actions).solve(*chosen.problem(goal, state))
    assert goal <= plan.final_state
    starts = [a[0].removesuffix("_start") for a in plan.actions if a[0].endswith("_start")]
    assert len(starts) == 1 and starts[0] in chosen.transformations and starts[0] in TRANSFORMATIONS


def test_templates_shape_the_problem_and_apply_only_where_their_roles_bind():
    cup = "cup_0"
    goal = frozenset({("holding", ROBOT, cup)})
    on_shelf = frozenset({("away", ROBOT), ("hand_free", ROBOT), ("on", cup, "shelf_0"),
                          ("on", "hammer_0", "table_0"), ("found", ROBOT, PERSON)})
    objects, init, _ = TEMPLATES["fetch_from_surface"].problem(goal, on_shelf)
    assert set(objects) == {ROBOT, cup, "shelf_0"} and ("on", "hammer_0", "table_0") not in init
    assert TEMPLATES["fetch_from_container"].problem(goal, on_shelf) is None  # not inside anything
    assert TEMPLATES["hand_over"].problem(goal, on_shelf) is None  # the robot's holding, not the person's
    everything = {ROBOT, PERSON, TOOLBOX, cup, "shelf_0", "hammer_0", "table_0"}
    assert set(scratch_problem(goal, on_shelf)[0]) == everything
    problems = {(t.actions, str(t.problem(g, s))) for t in TEMPLATES.values()
                for _, g, s in example_states() if t.problem(g, s) is not None}
    per_template = {t.name: {p for p in problems if p[0] == t.actions} for t in TEMPLATES.values()}
    assert len({t.actions for t in TEMPLATES.values()}) == len(TEMPLATES) and all(per_template.values())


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
    assert selector.select(frozenset({("holding", ROBOT, cup)}), held) is None  # no template applies


def test_the_selector_picks_only_templates_that_apply():
    selector, _ = trained_selector()
    for _, goal, state in list(example_states())[::7]:
        chosen = selector.select(goal, state)
        assert chosen is not None and chosen.roles(goal, state) is not None


def test_a_template_that_cannot_apply_fails_before_the_search(planner, monkeypatch):
    """Fetching a tool from the shut toolbox needs `open`, which the template's actions lack:
    its planner proves that ignoring deletes, without calling Fast Downward; from scratch it
    plans (open, then grasp from inside)."""
    from vigil.monitor import fast_downward

    template = TEMPLATES["fetch_from_container"]
    goal, state = next((g, s) for name, g, s in example_states()
                       if name == template.name and ("lid_open", TOOLBOX) not in s)
    restricted = planner.restricted(template.actions)
    opened = state | {("lid_open", TOOLBOX)}
    assert restricted.solve(*template.problem(goal, opened)).steps  # it applies once the lid is open
    searched = []
    original = fast_downward.FastDownward.solve
    monkeypatch.setattr(fast_downward.FastDownward, "solve",
                        lambda self, *a: searched.append(a) or original(self, *a))
    with pytest.raises(PlanningError, match="unreachable even if no action deleted anything"):
        restricted.solve(*template.problem(goal, state))
    assert searched == []
    plan = planner.solve(*scratch_problem(goal, state))
    assert {"open_start", "grasp_from_inside_start"} <= {s.name for s in plan.steps}
    assert len(searched) == 1  # the full planner searches: it holds no relaxed check
