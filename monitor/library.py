"""The plan library: one PDDL problem template per kind of sub-goal, with example states.

A template names the goal it achieves and builds the planning problem for a sub-goal from the
perceived state, keeping only the objects the plan can touch, so each plan introduces at most
one primary object and one transformation action (the paper's plan library).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass

from vigil.hal.language import MOVABLE_CLASSES, PERSON, ROBOT, TOOLBOX, instance, type_of

from .planner import Atom
from .tasks import SOURCES

SURFACES = tuple(instance(label) for label in SOURCES)
ITEMS = tuple(instance(label) for label in MOVABLE_CLASSES)


@dataclass(frozen=True)
class PlanTemplate:
    name: str
    goal_predicate: str
    description: str

    def objects(self, goal: frozenset[Atom], state: frozenset[Atom]) -> dict[str, str]:
        """The robot, the person, the toolbox, the goal's objects and whatever they rest on."""
        names = {ROBOT, PERSON, TOOLBOX} | {a for atom in goal for a in atom[1:]}
        primary = {a for atom in goal for a in atom[1:]}
        for atom in state:
            if atom[0] in ("on", "inside") and atom[1] in primary:
                names.add(atom[2])
            if atom[0] == "close_to" and atom[1] == ROBOT:  # where the robot stands now
                names.add(atom[2])
        return {n: type_of(n) for n in sorted(names)}

    def problem(self, goal: frozenset[Atom], state: frozenset[Atom]):
        """(objects, init, goal) for the planner: state atoms over the template's objects."""
        objects = self.objects(goal, state)
        init = {atom for atom in state if all(a in objects for a in atom[1:])}
        return objects, init, set(goal)


TEMPLATES: dict[str, PlanTemplate] = {
    t.name: t
    for t in (
        PlanTemplate("fetch_from_surface", "holding", "grasp an object resting on a surface"),
        PlanTemplate("fetch_from_container", "holding", "grasp an object inside a container"),
        PlanTemplate("hand_over", "holding", "give the held object to the person"),
        PlanTemplate("open_container", "lid_open", "open the toolbox lid"),
        PlanTemplate("put_inside", "inside", "put the held object inside a container"),
        PlanTemplate("place_on", "on", "place the held object on a surface"),
    )
}


def _robot_states(holding: str | None) -> Iterator[set[Atom]]:
    """Variations of the robot's own state: where it is, its arm, its hand, what it has found."""
    places = [None, *SURFACES, PERSON, TOOLBOX]
    for place, arm, found_person in itertools.product(places, (False, True), (False, True)):
        atoms: set[Atom] = {("away", ROBOT)} if place is None else {("close_to", ROBOT, place)}
        if arm:
            atoms.add(("arm_raised", ROBOT))
        if found_person:
            atoms.add(("found", ROBOT, PERSON))
        atoms |= {("holding", ROBOT, holding)} if holding else {("hand_free", ROBOT), ("hand_open", ROBOT)}
        yield atoms


def example_states() -> Iterator[tuple[str, frozenset[Atom], frozenset[Atom]]]:
    """(template, goal, state) examples the plan selector learns from."""
    for item in ITEMS:
        for robot in _robot_states(None):
            for surface in SURFACES:
                state = robot | {("on", item, surface), ("free", ROBOT, item)}
                yield "fetch_from_surface", frozenset({("holding", ROBOT, item)}), frozenset(state)
            for lid in (True, False):
                state = robot | {("inside", item, TOOLBOX)} | ({("lid_open", TOOLBOX)} if lid else set())
                yield "fetch_from_container", frozenset({("holding", ROBOT, item)}), frozenset(state)
            state = robot | {("on", item, SURFACES[0])}
            yield "open_container", frozenset({("lid_open", TOOLBOX)}), frozenset(state)
        for robot in _robot_states(item):
            yield "hand_over", frozenset({("holding", PERSON, item)}), frozenset(robot)
            for lid in (True, False):
                state = robot | ({("lid_open", TOOLBOX)} if lid else set())
                yield "put_inside", frozenset({("inside", item, TOOLBOX)}), frozenset(state)
            for surface in SURFACES:
                yield (
                    "place_on",
                    frozenset({("on", item, surface)}),
                    frozenset(robot | {("clear", ROBOT, surface)}),
                )
