"""Ground-truth symbolic state of the simulated world: what is on, inside or held."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry import Pose
from ..language import FLOOR, PERSON
from .objects import Region, SimObject
from .world import SimWorld

RESTING_TOLERANCE = 0.03  # m between an object's bottom and a surface for it to rest there


@dataclass(frozen=True)
class GroundTruth:
    """Relations as (predicate, subject, object) triples, plus poses and the held object."""

    relations: frozenset[tuple[str, str, str]]
    poses: dict[str, Pose]
    held: str | None
    lid_angle: float

    def support_of(self, name: str) -> str | None:
        return next((o for p, s, o in self.relations if s == name and p in ("on", "inside")), None)


def _inside(region: Region, local: np.ndarray) -> bool:
    offset = np.abs(local[:2] - np.asarray(region.center_xy))
    return bool(np.all(offset <= np.asarray(region.half_xy) + 0.01))


def _relation(obj: SimObject, furniture: list[SimObject]) -> tuple[str, str] | None:
    low, high = obj.spec.bounds()
    centre = obj.pose.apply((low + high) / 2)
    bottom = float(
        obj.pose.apply(
            np.array(
                [[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])]
            )
        )[:, 2].min()
    )
    for support in furniture:
        local = support.pose.inverse().apply(centre)
        container = support.spec.container
        if (
            container is not None
            and _inside(container, local)
            and container.bottom - 0.01 <= local[2] <= container.top
        ):
            return "inside", support.name
        local_bottom = bottom - support.pose.position[2]
        for surface in support.spec.surfaces:
            if _inside(surface, local) and abs(local_bottom - surface.top) < RESTING_TOLERANCE:
                return "on", support.name
    if bottom < RESTING_TOLERANCE:
        return "on", FLOOR
    return None


def ground_truth(world: SimWorld) -> GroundTruth:
    furniture = [o for o in world.objects.values() if o.spec.kind == "furniture"]
    held = world.grasp.held.name if world.grasp.held is not None else None
    relations: set[tuple[str, str, str]] = set()
    for obj in world.active_movables():
        if obj.name == held:
            relations.add(("holding", "robot", obj.name))
            continue
        if world.person_holds is obj:
            relations.add(("holding", PERSON, obj.name))
            continue
        found = _relation(obj, furniture)
        if found is not None:
            relations.add((found[0], obj.name, found[1]))
    poses = {o.name: o.pose for o in (*furniture, *world.active_movables())}
    return GroundTruth(frozenset(relations), poses, held, world.lid_angle())
