"""Bad input gives one clear error: the planner names the atom, object, type or goal at fault,
and a run config names its file and line."""

from __future__ import annotations

import pytest

from vigil.config import ConfigError
from vigil.monitor.planner import Planner, PlanningError
from vigil.monitor.runner import load_run_config

pytestmark = pytest.mark.fast

OBJECTS = {"robot_0": "robot", "person_0": "person", "cup_0": "cup", "table_0": "table",
           "toolbox_0": "toolbox"}
START = {("away", "robot_0"), ("hand_free", "robot_0"), ("on", "cup_0", "table_0"),
         ("free", "robot_0", "cup_0")}
HOLD = {("holding", "robot_0", "cup_0")}


@pytest.fixture(scope="module")
def planner():
    return Planner()


@pytest.mark.parametrize("objects, init, goal, message", [
    ({**OBJECTS, "mug_0": "mug"}, START, HOLD, r"object mug_0: unknown type 'mug'; types: agent"),
    (OBJECTS, START | {("onn", "cup_0", "table_0")}, HOLD,
     r"initial state: \(onn cup_0 table_0\) unknown predicate 'onn'; the domain's predicates: arm_raised"),
    (OBJECTS, START, {("holdin", "robot_0", "cup_0")}, r"goal: \(holdin robot_0 cup_0\) unknown predicate"),
    (OBJECTS, START | {("on", "cup_0")}, HOLD,
     r"initial state: \(on cup_0\) on takes 2 argument\(s\), got 1"),
    (OBJECTS, START | {("on", "table_0", "cup_0")}, HOLD,
     r"\(on table_0 cup_0\) argument 1 of on must be of type thing, table_0 is of type table"),
    (OBJECTS, START, {("holding", "robot_0", "mug_0")},
     r"goal: \(holding robot_0 mug_0\) names unknown object"),
    (OBJECTS, {("away", "robot_0")}, {("inside", "cup_0", "toolbox_0")},
     r"no plan reaches the goal \(inside cup_0 toolbox_0\) from this state \(unsolvable\)"),
])
def test_a_bad_problem_names_what_is_wrong(planner, objects, init, goal, message):
    with pytest.raises(PlanningError, match=message):
        planner.solve(objects, init, goal)


def test_atoms_the_domain_cannot_state_are_left_out_of_a_perceived_state(planner):
    perceived = START | {("on", "toolbox_0", "table_0")}  # perception relates furniture too
    assert planner.well_typed(OBJECTS, perceived) == START
    assert planner.solve(OBJECTS, planner.well_typed(OBJECTS, perceived), HOLD).final_state >= HOLD


@pytest.mark.parametrize("problem, message", [
    ("(define (problem x) (:domain vigil) (:objects cup_0 - mug) (:init) (:goal (lifted cup_0)))",
     "malformed PDDL problem: unknown type or object 'mug'"),
    ("(define (problem x) (:domain vigil) (:objects cup_0 - cup) (:init (onn cup_0)) (:goal (lifted cup_0)))",
     r"malformed PDDL problem: Not able to handle: \(onn cup_0\) found at line: 1"),
])
def test_a_malformed_problem_text_names_the_element(planner, problem, message):
    with pytest.raises(PlanningError, match=message):
        planner.parse(problem)


def test_a_malformed_domain_names_its_file_and_the_element(tmp_path):
    domain = tmp_path / "domain.pddl"
    domain.write_text("(define (domain vigil) (:requirements :strips) (:types a)\n"
                      "  (:predicates (on ?x - b)))")
    message = f"{domain}: malformed PDDL domain: Undefined parameter's type: b"
    with pytest.raises(PlanningError, match=message):
        Planner(domain)


@pytest.mark.parametrize("text, message", [
    ("monitor:\n  max_replans: 3\n   other_sides: 2\n",
     "line 3, column 15: not valid YAML: mapping values are not allowed here"),
    ("monitor:\n  max_replans: [3\n", r"line 3, column 1: not valid YAML: expected ',' or '\]'"),
    ("seed: 1\nmonitor:\n  max_replans: many\n",
     "line 3: run.monitor.max_replans: expected a number, got 'many'"),
    ("seed: 1\nmonitor:\n  max_replans: 2\n  bogus: 3\n", "line 4: run.monitor: unknown key\\(s\\) 'bogus'"),
    ("monitor:\n  vantage_points:\n    - [0, 0]\n    - [1, x]\n",
     r"line 4: run.monitor.vantage_points\[1\]\[1\]: expected a number"),
])
def test_a_bad_run_config_names_its_file_and_line(tmp_path, text, message):
    path = tmp_path / "run.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=f"{path}, {message}"):
        load_run_config(str(path))


@pytest.mark.parametrize("name", ["tasks/default", "tasks/main", "tasks/learned", "tasks/drift"])
def test_every_shipped_run_config_loads_and_the_drift_config_has_walls_to_relocalise_by(name):
    from vigil.hal import load_robot_config

    config = load_run_config(name)
    robot = load_robot_config(config.robot_config, config.robot_overrides)
    drifts = robot.sim.odometry_drift.enabled
    assert drifts == (name == "tasks/drift")
    assert bool(config.world.floor_plan.walls) == drifts  # drift without walls would go uncorrected
