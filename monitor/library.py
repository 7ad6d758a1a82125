"""The plan library: one plan skeleton per kind of sub-goal, with example states.

A template is the transformation its plans hold (a start and an end action; for putting
inside, either of the domain's two) with its parameters' roles: the goal's item, the support or
container it rests on, the person. Selected for a sub-goal, it binds the roles from the goal
and the perceived state, keeps only the objects they name and where the robot stands, and
plans over the domain's ecological actions and its transformation: each template plan holds
exactly one (the paper's plan library). A template that does not apply, or whose problem has
no plan, leaves the sub-goal to planning from scratch over the whole domain and everything
perceived (`scratch_problem`), whose plans may hold more than one transformation: recovering a
tool dropped by the toolbox, or fetching one from a shut toolbox, takes two.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass

from vigil.hal.language import MOVABLE_CLASSES, PERSON, ROBOT, TOOLBOX, instance, kind_of, type_of

from .planner import Atom
from .tasks import SOURCES

SURFACES = tuple(instance(label) for label in SOURCES)
ITEMS = tuple(instance(label) for label in MOVABLE_CLASSES)
ECOLOGICAL = frozenset({"localize", "approach", "leave", "look_up", "look_down", "look_left", "look_right",
                        "move_forward", "move_backward", "turn_left", "turn_right", "rise_arm",
                        "lower_arm", "open_hand", "close_hand"})


@dataclass(frozen=True)
class PlanTemplate:
    name: str
    goal: tuple[str, ...]  # the goal atom's pattern over roles, each a kind: ("holding", "robot", "item")
    # the durable actions one of which its plans hold: "grasp" -> grasp_start, grasp_end
    transformations: tuple[str, ...]
    rests: str | None  # the item's relation in the state that binds "place" ("on", "inside")
    description: str

    @property
    def actions(self) -> frozenset[str]:
        """The domain actions its plans may hold."""
        return ECOLOGICAL | {f"{t}_{end}" for t in self.transformations for end in ("start", "end")}

    def roles(self, goal: frozenset[Atom], state: frozenset[Atom]) -> dict[str, str] | None:
        """The roles bound from the one-atom `goal` and `state`; None when it does not apply."""
        if len(goal) != 1:
            return None
        (atom,) = goal
        if atom[0] != self.goal[0] or len(atom) != len(self.goal):
            return None
        roles = {"robot": ROBOT}
        for role, name in zip(self.goal[1:], atom[1:], strict=True):
            if kind_of(name) != role or roles.setdefault(role, name) != name:
                return None
        if self.rests:
            places = sorted(a[2] for a in state if a[0] == self.rests and a[1] == roles["item"])
            if not places:
                return None
            roles["place"] = places[0]
        return roles

    def problem(self, goal: frozenset[Atom], state: frozenset[Atom]):
        """(objects, init, goal) for the template's planner: the roles' objects and where the
        robot stands; None when the template does not apply."""
        roles = self.roles(goal, state)
        if roles is None:
            return None
        names = set(roles.values()) | {a[2] for a in state if a[0] == "close_to" and a[1] == ROBOT}
        objects = {n: type_of(n) for n in sorted(names)}
        return objects, {a for a in state if all(x in objects for x in a[1:])}, set(goal)


TEMPLATES: dict[str, PlanTemplate] = {
    t.name: t
    for t in (
        PlanTemplate("fetch_from_surface", ("holding", "robot", "item"), ("grasp",), "on",
                     "grasp an object resting on a surface"),
        PlanTemplate("fetch_from_container", ("holding", "robot", "item"), ("grasp_from_inside",), "inside",
                     "grasp an object inside a container"),
        PlanTemplate("hand_over", ("holding", "person", "item"), ("hand_over",), None,
                     "give the held object to the person"),
        PlanTemplate("open_container", ("lid_open", "container"), ("open",), None, "open the toolbox lid"),
        PlanTemplate("put_inside", ("inside", "item", "container"), ("put_inside", "dispose"), None,
                     "put the held object inside a container"),
        PlanTemplate("place_on", ("on", "item", "surface"), ("place",), None,
                     "place the held object on a surface"),
    )
}


def scratch_problem(goal: frozenset[Atom], state: frozenset[Atom]):
    """(objects, init, goal) of planning from scratch: every object perceived or in the goal."""
    names = {ROBOT, PERSON, TOOLBOX} | {a for atom in goal | state for a in atom[1:]}
    objects = {n: type_of(n) for n in sorted(names)}
    return objects, set(state), set(goal)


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
