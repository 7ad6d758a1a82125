"""Monitoring against the predicted state sequence S_P: what the rest of a plan needs of the
state predicted after its executed steps, to compare with what is perceived then."""

from __future__ import annotations

from dataclasses import dataclass

from .belief import source_of
from .planner import Atom, Plan, Step

CHECKED = ("perception", "robot")  # the atoms a look or the robot's devices can confirm


def checked_requires(step: Step) -> tuple[frozenset[Atom], frozenset[Atom]]:
    """(must hold, must not hold) of `step` that perception or the robot can confirm; the end of
    a durable action needs only the robot's own state (its object is in the hand, hidden)."""
    sources = ("robot",) if step.name.endswith("_end") else CHECKED
    return (frozenset(a for a in step.requires if source_of(a) in sources),
            frozenset(a for a in step.forbids if source_of(a) in sources))


@dataclass(frozen=True)
class Expectation:
    """What the steps after the first `done` need of S_done, left unchanged by the steps
    between: each atom with the first step that needs it."""

    hold: dict[Atom, Step]
    absent: dict[Atom, Step]

    @property
    def atoms(self) -> frozenset[Atom]:
        return frozenset(self.hold) | frozenset(self.absent)

    def broken(self, perceived: frozenset[Atom]) -> dict[Atom, Step]:
        """The atoms `perceived` contradicts, with the step each breaks."""
        return ({a: s for a, s in self.hold.items() if a not in perceived}
                | {a: s for a, s in self.absent.items() if a in perceived})


def expectation(plan: Plan, done: int) -> Expectation:
    """What the remaining steps (from index `done`) need of the predicted state S_done."""
    state, changed = plan.states[done], set()
    hold: dict[Atom, Step] = {}
    absent: dict[Atom, Step] = {}
    for step in plan.steps[done:]:
        requires, forbids = checked_requires(step)
        for atom in requires - changed:
            if atom in state:
                hold.setdefault(atom, step)
        for atom in forbids - changed:
            if atom not in state:
                absent.setdefault(atom, step)
        changed |= step.adds | step.deletes | step.releases
    return Expectation(hold, absent)
