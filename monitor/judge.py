"""The task's outcome judged by the simulator's ground truth, not by what the monitor believes:
the item really in the person's hand, really inside the toolbox."""

from __future__ import annotations

from dataclasses import dataclass

from vigil.hal import Robot
from vigil.hal.language import ROBOT

from .planner import Atom
from .tasks import Task

LID_OPEN_RAD = 1.05  # a lid opened at least this far (60 degrees) counts as open


@dataclass(frozen=True)
class Judgement:
    success: bool
    where: str  # where the item really is, in words: "held by person_0", "on table_0", ...


def judge(robot: Robot, task: Task) -> Judgement | None:
    """Whether every atom of the task's last sub-goal holds in the simulated world; None when the
    robot has no simulator behind it."""
    world = robot.world
    if world is None:
        return None
    from vigil.hal.sim.ground_truth import ground_truth

    truth = ground_truth(world)
    relations = {(p, ROBOT if s == "robot" else s, o) for p, s, o in truth.relations}
    return Judgement(all(_holds(atom, relations, truth.lid_angle) for atom in task.subgoals[-1]),
                     _where(task.item, relations))


def _holds(atom: Atom, relations: set[tuple[str, str, str]], lid_angle: float) -> bool:
    if atom[0] == "lid_open":
        return lid_angle >= LID_OPEN_RAD
    return tuple(atom) in relations


def _where(item: str, relations: set[tuple[str, str, str]]) -> str:
    held = next((s for p, s, o in relations if p == "holding" and o == item), None)
    if held is not None:
        return f"held by {held}"
    placed = next((f"{p} {o}" for p, s, o in relations if s == item and p in ("on", "inside")), None)
    return placed or "resting on no surface, inside no container"
