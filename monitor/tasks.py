"""Tasks in words become ordered sub-goals G1..Gm, each the goal of one plan holding at most
one transformation action."""

from __future__ import annotations

import re
from dataclasses import dataclass

from vigil.hal.language import MOVABLE_CLASSES, PERSON, ROBOT, TOOL_CLASSES, TOOLBOX, instance

from .planner import Atom

SOURCES = ("table", "shelf")  # where a collect task takes its item from
PATTERNS = {
    "collect": re.compile(
        r"^collect (?:the )?(?P<object>[a-z_ ]+?) from (?:the )?(?P<source>[a-z_]+) "
        r"and hand it to (?:the )?person$"
    ),
    "put_away": re.compile(r"^put away (?:the )?(?P<object>[a-z_ ]+?) in (?:the )?toolbox$"),
}
TEMPLATES = (
    "collect <object> from <table|shelf> and hand it to the person",
    "put away <object> in the toolbox",
)


class TaskError(ValueError):
    """The task is not one the monitor knows, or names an object it cannot handle."""


@dataclass(frozen=True)
class Task:
    kind: str
    item: str  # the instance handled, e.g. "cup_0"
    source: str | None
    subgoals: tuple[frozenset[Atom], ...]
    # per sub-goal, atoms earlier sub-goals reached that it, or a later one, still needs (the
    # lid stays open while the tool is fetched): watched after every action, redone if broken
    keeps: tuple[frozenset[Atom], ...] = ()

    def __post_init__(self) -> None:
        if not self.keeps:
            object.__setattr__(self, "keeps", (frozenset(),) * len(self.subgoals))

    @property
    def named(self) -> frozenset[str]:
        """The instances its sub-goals name, the robot left out: the item, and the person or
        the toolbox."""
        return frozenset(x for goal in self.subgoals for atom in goal for x in atom[1:] if x != ROBOT)


def _label(words: str) -> str:
    return words.strip().replace(" ", "_")


def parse_task(text: str) -> Task:
    """'collect the cup from the table and hand it to the person' -> sub-goals."""
    sentence = " ".join(text.lower().split()).rstrip(".")
    for kind, pattern in PATTERNS.items():
        match = pattern.match(sentence)
        if match:
            return _build(kind, _label(match["object"]), match.groupdict().get("source"))
    raise TaskError(f"unknown task {text!r}; known tasks: {'; '.join(TEMPLATES)}")


def _build(kind: str, label: str, source: str | None) -> Task:
    valid = MOVABLE_CLASSES if kind == "collect" else TOOL_CLASSES
    if label not in valid:
        raise TaskError(f"cannot {kind.replace('_', ' ')} {label!r}; valid objects: {', '.join(valid)}")
    item = instance(label)
    if kind == "collect":
        if source not in SOURCES:
            raise TaskError(f"unknown place {source!r}; valid: {', '.join(SOURCES)}")
        goals = (frozenset({("holding", ROBOT, item)}), frozenset({("holding", PERSON, item)}))
        return Task(kind, item, instance(source), goals)
    lid = frozenset({("lid_open", TOOLBOX)})
    goals = (lid, frozenset({("holding", ROBOT, item)}), frozenset({("inside", item, TOOLBOX)}))
    return Task(kind, item, None, goals, (frozenset(), lid, frozenset()))
