"""The vocabulary of the paper's language L: its object classes by kind and its instance names
('cup_0'). Every layer takes its classes and the lab's one-of-a-kind instances from here;
`monitor/pddl/domain.pddl` declares the same classes as types (checked by a test)."""

from __future__ import annotations

MOVABLE_CLASSES = ("cup", "spray_bottle", "hammer", "screwdriver", "spanner", "brush")
FURNITURE_CLASSES = ("table", "shelf", "toolbox", "person", "chair", "tv_monitor", "door")
LANGUAGE_OBJECTS = (*MOVABLE_CLASSES, *FURNITURE_CLASSES, "floor")
SURFACE_CLASSES = ("table", "shelf", "chair")  # furniture things are put on
CONTAINER_CLASSES = ("toolbox",)
TOOL_CLASSES = ("hammer", "screwdriver", "spanner", "brush")  # the movables the toolbox holds
# The classes a detector reports (all but the floor). The order is part of trained models: it
# fixes the mental maps' grey levels, the search policy's target encoding and the learned
# detector's class indices.
DETECTABLE_CLASSES = ("brush", "chair", "cup", "hammer", "person", "spray_bottle", "screwdriver", "spanner",
                      "shelf", "toolbox", "tv_monitor", "table", "door")


def instance(label: str, index: int = 0) -> str:
    """The name of an instance of `label`: instance('cup') -> 'cup_0'."""
    return f"{label}_{index}"


# the lab has one of each: the agents, the toolbox and the floor
ROBOT, PERSON, TOOLBOX, FLOOR = (instance(label) for label in ("robot", "person", "toolbox", "floor"))


def type_of(name: str) -> str:
    """The class of an instance name: 'spray_bottle_0' -> 'spray_bottle', 'floor' -> 'floor'."""
    head, _, tail = name.rpartition("_")
    return head if tail.isdigit() and head else name


def kind_of(name: str) -> str:
    """Coarse role of an instance: robot, person, item (movable), surface, container, fixture."""
    label = type_of(name)
    if label in ("robot", "person"):
        return label
    if label in CONTAINER_CLASSES:
        return "container"
    if label in (*SURFACE_CLASSES, "floor"):
        return "surface"
    return "item" if label in MOVABLE_CLASSES else "fixture"
