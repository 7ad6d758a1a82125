"""The perceived state: the ground atoms of L that hold in a scene, each with a confidence
(the smallest batch confidence of the objects it names). This is what the execution monitor
compares with plan postconditions."""

from __future__ import annotations

from dataclasses import dataclass

from vigil.hal.language import FLOOR

from .relations import PREDICATES, Relations, RelationScene

Atom = tuple[str, tuple[str, ...]]  # (predicate, arguments)


@dataclass(frozen=True)
class PerceivedState:
    atoms: dict[Atom, float]

    def confidence(self, predicate: str, *args: str) -> float:
        """Confidence of predicate(args); 0 when it is not perceived to hold."""
        return self.atoms.get((predicate, tuple(args)), 0.0)

    def holds(self, predicate: str, *args: str) -> bool:
        return (predicate, tuple(args)) in self.atoms


def perceived_state(scene: RelationScene, relations: Relations) -> PerceivedState:
    """Every atom over the scene's objects (and the floor) that holds, with its confidence."""
    atoms: dict[Atom, float] = {}
    objects = scene.objects
    for label in sorted({o.label for o in objects.values()}):
        if relations.holds("Found", (label,), scene):
            atoms[("Found", (label,))] = max(o.confidence for o in objects.values() if o.label == label)
    for predicate in PREDICATES:
        if predicate == "Found":
            continue
        if relations.arity(predicate) == 1:
            candidates = [(x,) for x in objects]
        else:
            candidates = [(x, y) for x in objects for y in objects if x != y]
            if predicate == "On":
                candidates += [(x, FLOOR) for x in objects]
        for args in candidates:
            if relations.holds(predicate, args, scene):
                atoms[(predicate, args)] = min(objects[a].confidence for a in args if a in objects)
    return PerceivedState(atoms)
