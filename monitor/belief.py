"""Where the monitor's belief comes from, atom by atom.

Relations of L (Found, CloseTo, Holding, On, Inside, ...) are verified with perception. The
robot's own state (hand, arm) is read from its devices. Durable actions in progress are known
only from the plan. `away` (close to nothing) is derived from the perceived CloseTo atoms.
"""

from __future__ import annotations

from .planner import Atom

PERCEIVED = frozenset(
    {
        "found",
        "close_to",
        "holding",
        "on",
        "inside",
        "free",
        "in_front",
        "left_of",
        "right_of",
        "under",
        "behind",
        "clear",
        "empty",
        "lid_open",
    }
)
ROBOT_STATE = frozenset({"hand_free", "hand_open", "arm_raised"})
DERIVED = frozenset({"away"})


def source_of(atom: Atom) -> str:
    """'perception', 'robot', 'derived' or 'plan'."""
    if atom[0] in PERCEIVED:
        return "perception"
    if atom[0] in ROBOT_STATE:
        return "robot"
    return "derived" if atom[0] in DERIVED else "plan"


def belief(
    perceived: frozenset[Atom],
    robot_state: frozenset[Atom],
    in_progress: frozenset[Atom],
    robot: str,
    distrusted: frozenset[Atom] = frozenset(),
) -> frozenset[Atom]:
    """Everything the monitor holds true now: perceived atoms but the `distrusted` ones (a
    failure showed them wrong), and `away` derived from the CloseTo atoms left."""
    seen = perceived - distrusted
    atoms = set(seen) | set(robot_state) | set(in_progress)
    if not any(a[0] == "close_to" and a[1] == robot for a in seen):
        atoms.add(("away", robot))
    return frozenset(atoms)
