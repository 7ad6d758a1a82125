"""What the robot remembers about objects while it works, for the skills' next choices."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..lid import OpenedLid

Side = tuple[int, float]  # a side of an extent: the axis across it and the sign (Navigator.side_of)


@dataclass
class SkillMemory:
    """Per object: the sides where arm work got stuck, looked from and (a person) held out
    from; the grasps tried in vain; the lids opened here. `focus` is the task's item."""

    focus: str | None = None  # set by whoever runs the task
    blocked_sides: dict[str, set[Side]] = field(default_factory=dict)
    looked_from: dict[str, set[Side]] = field(default_factory=dict)
    offered_from: dict[str, set[Side]] = field(default_factory=dict)
    failed_grasps: dict[str, set[str]] = field(default_factory=dict)  # grasp kinds, per item
    lids: dict[str, OpenedLid] = field(default_factory=dict)  # how, how far and from where

    def note_blocked(self, name: str, side: Side) -> None:
        """Arm work at `side` of `name` got stuck: next time it works from another side."""
        self.blocked_sides.setdefault(name, set()).add(side)

    def blocked(self, name: str) -> set[Side]:
        return self.blocked_sides.get(name, set())

    def looks(self, name: str) -> set[Side]:
        """The sides `name` was looked at from (the set itself, to add to)."""
        return self.looked_from.setdefault(name, set())

    def forget_looks(self, name: str) -> None:
        """What is in or on `name` changed: every side is worth a look again."""
        self.looked_from.pop(name, None)

    def note_offered(self, person: str, side: Side) -> None:
        self.offered_from.setdefault(person, set()).add(side)

    def offered(self, person: str) -> set[Side]:
        return self.offered_from.get(person, set())

    def untried_first(self, item: str, kinds: tuple[str, ...]) -> list[str]:
        """`kinds` of grasp of `item` in order, those not yet tried in vain before the others
        (all again, in order, once all were)."""
        failed = self.failed_grasps.setdefault(item, set())
        if failed >= set(kinds):
            failed.clear()
        return sorted(kinds, key=lambda kind: kind in failed)

    def note_failed_grasp(self, item: str, kind: str) -> None:
        self.failed_grasps.setdefault(item, set()).add(kind)

    def note_opened(self, container: str, lid: OpenedLid) -> None:
        self.lids[container] = lid

    def opened(self, container: str) -> OpenedLid | None:
        """How the lid of `container` was opened here; None when it was not."""
        return self.lids.get(container)
