"""The 13 predicates of the paper's language L as 3D qualitative relations between objects,
from their axis-aligned extents in the world frame and the extents' midpoints. (A midpoint, not
the centre of mass of the seen points: pixels crowd on an object's near side, since each covers
less surface there, which pulls the mean of a large object's points towards the camera.)

InFront, Behind, Left and Right are taken from the robot's point of view: depth along the
camera's heading on the floor plane, left across it. Holding needs the gripper's position.
Found takes a class label; Clear, Empty and Free one object; the rest two objects.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from vigil.config import check
from vigil.hal.geometry import Pose
from vigil.hal.language import CONTAINER_CLASSES, FLOOR, LANGUAGE_OBJECTS, MOVABLE_CLASSES, SURFACE_CLASSES

from .localisation import ObjectGeometry

PREDICATES: tuple[str, ...] = ("CloseTo", "Found", "Free", "Holding", "Inside", "On", "InFront", "Left",
                               "Right", "Under", "Behind", "Clear", "Empty")
BINARY: tuple[str, ...] = ("CloseTo", "Inside", "On", "InFront", "Behind", "Left", "Right", "Under")


@dataclass(frozen=True)
class RelationConfig:
    # m between two extents for CloseTo, the one threshold of L's CloseTo: between objects, and
    # between the robot and an object (the world model, from the column over the base's footprint)
    close_distance: float = 0.35
    free_clearance: float = 0.05  # m around a movable object's grasp region that no other movable may enter
    # of an object's height above its bottom: a neighbour no taller stays below where the hand closes
    # (a tool lying by a standing bottle); a flat object's band is thin, so any neighbour counts
    free_band: float = 0.3
    grasp_radius: float = 0.04  # m from the centre, in the floor plane, where the fingers close on an object
    support_margin: float = 0.03  # m by which a centre may lie outside a support's footprint
    on_tolerance: float = 0.05  # m by which a bottom may lie above a support's top
    floor_height: float = 0.04  # m; bottoms lower than this rest on the floor
    inside_height: float = 0.15  # m above a container's bottom that a centre may lie, inside it
    under_tolerance: float = 0.05  # m by which the lower object's top may pass the upper's bottom
    overlap_fraction: float = 0.3  # footprint overlap (of the smaller footprint) for Under/InFront
    front_margin: float = 0.05  # m by which the nearer object's far side may pass the other's near side
    side_margin: float = 0.1  # m across the view between the extents' midpoints for Left/Right
    holding_distance: float = 0.1  # m between an object's extent and the grasp point for Holding
    found_confidence: float = 0.3  # batch confidence for Found
    # batch confidence from which a neighbour keeps an object from being Free: weaker ones are
    # likelier a second, stray box than a second object
    blocker_confidence: float = 0.0
    movables: tuple[str, ...] = MOVABLE_CLASSES
    surfaces: tuple[str, ...] = SURFACE_CLASSES
    containers: tuple[str, ...] = CONTAINER_CLASSES

    def __post_init__(self) -> None:
        for name in ("close_distance", "free_clearance", "grasp_radius", "support_margin", "on_tolerance",
                     "floor_height", "inside_height", "under_tolerance", "front_margin", "side_margin",
                     "holding_distance"):
            value = getattr(self, name)
            check(0.0 <= value <= 5.0, f"{name}: {value} m is outside [0, 5]")
        check(0.0 <= self.free_band <= 1.0, f"free_band: {self.free_band} not in [0, 1]")
        check(0.0 < self.overlap_fraction <= 1.0, f"overlap_fraction: {self.overlap_fraction} not in (0, 1]")
        for name in ("found_confidence", "blocker_confidence"):
            value = getattr(self, name)
            check(0.0 <= value <= 1.0, f"{name}: {value} not in [0, 1]")


@dataclass(frozen=True)
class SceneObject:
    name: str
    label: str
    geometry: ObjectGeometry
    confidence: float = 1.0
    # other objects of the scene that are this one seen again under another label (a detector's
    # second hypothesis for it): they do not count as its neighbours
    same_as: frozenset[str] = frozenset()
    # the lateral interval (m, from the viewpoint) its detection box spans at its depth: what
    # the object covers across the view, the parts hidden behind a nearer object included
    # (None: from the geometry alone)
    box_lateral: tuple[float, float] | None = None
    # nearer objects whose masks this one's borders in the image: it goes on behind them
    occluded_by: frozenset[str] = frozenset()


@dataclass(frozen=True)
class Viewpoint:
    """The robot's point of view: camera position, heading and left on the floor plane."""

    origin: np.ndarray
    forward: np.ndarray
    left: np.ndarray

    @classmethod
    def from_camera(cls, camera: Pose) -> Viewpoint:
        axis = camera.rotation[:, 2].copy()  # optical z
        axis[2] = 0.0
        norm = np.linalg.norm(axis)
        if norm < 1e-6:
            raise ValueError("the camera looks straight up or down: no heading for Left/Right/InFront")
        forward = axis / norm
        return cls(camera.position.copy(), forward, np.array([-forward[1], forward[0], 0.0]))

    def depth(self, point: np.ndarray) -> float:
        return float(np.dot(point - self.origin, self.forward))

    def lateral(self, point: np.ndarray) -> float:
        return float(np.dot(point - self.origin, self.left))

    def lateral_interval(self, geometry: ObjectGeometry) -> tuple[float, float]:
        return self._interval(geometry, self.left)

    def depth_interval(self, geometry: ObjectGeometry) -> tuple[float, float]:
        return self._interval(geometry, self.forward)

    def _interval(self, geometry: ObjectGeometry, axis: np.ndarray) -> tuple[float, float]:
        """The extent of the footprint's corners along `axis`: per floor axis, the nearer and the
        farther side add up (plain floats: this runs for every pair of objects)."""
        (ox, oy), (ax, ay) = self.origin[:2].tolist(), axis[:2].tolist()
        xs = sorted(((float(geometry.low[0]) - ox) * ax, (float(geometry.high[0]) - ox) * ax))
        ys = sorted(((float(geometry.low[1]) - oy) * ay, (float(geometry.high[1]) - oy) * ay))
        return xs[0] + ys[0], xs[1] + ys[1]


@dataclass(frozen=True)
class RelationScene:
    """What relations are evaluated on: objects by name, the viewpoint, the gripper (or None)."""

    objects: dict[str, SceneObject]
    viewpoint: Viewpoint
    gripper: np.ndarray | None = None

    def get(self, name: str) -> SceneObject | None:
        return self.objects.get(name)


# -- geometry helpers -----------------------------------------------------------------------------
def _across(x: SceneObject, view: Viewpoint) -> tuple[float, float]:
    """The lateral interval x covers from `view`: its extent's, widened to its box's span."""
    low, high = view.lateral_interval(x.geometry)
    if x.box_lateral is None:
        return low, high
    return min(low, x.box_lateral[0]), max(high, x.box_lateral[1])


# (plain floats below: these run for every pair of objects, where numpy's call overhead on
# 3-vectors cost more than the arithmetic)
def gap(a: ObjectGeometry, b: ObjectGeometry) -> float:
    """Euclidean distance between two axis-aligned extents (0 when they touch or overlap)."""
    pairs = zip(a.low.tolist(), a.high.tolist(), b.low.tolist(), b.high.tolist(), strict=True)
    return math.hypot(*(max(0.0, al - bh, bl - ah) for al, ah, bl, bh in pairs))


def _grasp_region(g: ObjectGeometry, radius: float) -> ObjectGeometry:
    """The extent within `radius` of the centre in the floor plane, at full height."""
    reach = np.array([radius, radius, np.inf])
    low, high = np.maximum(g.low, g.centre - reach), np.minimum(g.high, g.centre + reach)
    return ObjectGeometry(g.centre, low, high, g.axis)


def _footprint_overlap(a: ObjectGeometry, b: ObjectGeometry) -> float:
    """Overlap of the floor-plane footprints as a fraction of the smaller one."""
    (ax0, ay0), (ax1, ay1) = a.low[:2].tolist(), a.high[:2].tolist()
    (bx0, by0), (bx1, by1) = b.low[:2].tolist(), b.high[:2].tolist()
    overlap = max(0.0, min(ax1, bx1) - max(ax0, bx0)) * max(0.0, min(ay1, by1) - max(ay0, by0))
    smaller = min(max(ax1 - ax0, 1e-3) * max(ay1 - ay0, 1e-3), max(bx1 - bx0, 1e-3) * max(by1 - by0, 1e-3))
    return overlap / smaller


def _over(x: ObjectGeometry, y: ObjectGeometry, margin: float) -> bool:
    """x's centre lies within y's footprint, grown by `margin`."""
    (cx, cy), (lx, ly), (hx, hy) = x.centre[:2].tolist(), y.low[:2].tolist(), y.high[:2].tolist()
    return lx - margin <= cx <= hx + margin and ly - margin <= cy <= hy + margin


# -- the predicates ---------------------------------------------------------------------------------
class Relations:
    """Evaluates ground atoms of L on a `RelationScene`."""

    def __init__(self, config: RelationConfig | None = None) -> None:
        self.config = config or RelationConfig()
        self._binary: dict[str, Callable[[SceneObject, SceneObject, RelationScene], bool]] = {
            "CloseTo": lambda x, y, s: self.close(x.geometry, y.geometry),
            "Inside": lambda x, y, s: self._inside(x, y),
            "On": lambda x, y, s: self._on(x, y),
            "InFront": lambda x, y, s: self._in_front(x, y, s.viewpoint),
            "Behind": lambda x, y, s: self._in_front(y, x, s.viewpoint),
            "Left": lambda x, y, s: self._left(x, y, s.viewpoint),
            "Right": lambda x, y, s: self._left(y, x, s.viewpoint),
            "Under": lambda x, y, s: self._under(x, y),
        }
        self._unary: dict[str, Callable[[SceneObject, RelationScene], bool]] = {
            "Holding": self._holding,
            "Free": self._free,
            "Clear": self._clear,
            "Empty": self._empty,
        }
        assert {*self._binary, *self._unary, "Found"} == set(PREDICATES)

    def close(self, a: ObjectGeometry, b: ObjectGeometry) -> bool:
        """CloseTo between two extents: within `close_distance` of each other."""
        return gap(a, b) <= self.config.close_distance

    @staticmethod
    def arity(predicate: str) -> int:
        if predicate not in PREDICATES:
            raise ValueError(f"unknown predicate {predicate!r}; the predicates of L: {', '.join(PREDICATES)}")
        return 2 if predicate in BINARY else 1

    def holds(self, predicate: str, args: tuple[str, ...], scene: RelationScene) -> bool:
        """Truth of predicate(args) in `scene`; an atom about an object not in it is false."""
        if len(args) != self.arity(predicate):
            raise ValueError(f"{predicate} takes {self.arity(predicate)} argument(s), got {args}")
        if predicate == "Found":
            if args[0] not in LANGUAGE_OBJECTS:
                known = ", ".join(LANGUAGE_OBJECTS)
                raise ValueError(f"unknown class {args[0]!r}; the objects of L: {known}")
            return any(o.label == args[0] and o.confidence >= self.config.found_confidence
                       for o in scene.objects.values())
        if predicate == "On" and args[1] == FLOOR:
            x = scene.get(args[0])
            return bool(x is not None and x.geometry.low[2] <= self.config.floor_height
                        and not self._holding(x, scene)
                        and not any(self._inside(x, c) for c in scene.objects.values() if c is not x))
        objects = [scene.get(a) for a in args]
        if any(o is None for o in objects):
            return False
        if predicate in self._unary:
            return bool(self._unary[predicate](objects[0], scene))
        x, y = objects
        return bool(x.name != y.name and self._binary[predicate](x, y, scene))

    def _inside(self, x: SceneObject, y: SceneObject) -> bool:
        c = self.config
        return (y.label in c.containers and _over(x.geometry, y.geometry, c.support_margin)
                and y.geometry.low[2] - c.on_tolerance <= x.geometry.centre[2]
                <= y.geometry.low[2] + c.inside_height)

    def _on(self, x: SceneObject, y: SceneObject) -> bool:
        c = self.config
        gx, gy = x.geometry, y.geometry
        return (_over(gx, gy, c.support_margin) and not self._inside(x, y) and gx.centre[2] > gy.low[2]
                and c.floor_height < gx.low[2] <= gy.high[2] + c.on_tolerance)

    def _in_front(self, x: SceneObject, y: SceneObject, view: Viewpoint) -> bool:
        """x lies wholly nearer than y (up to a margin) and the two overlap across the view, or y
        goes on behind x (an occlusion boundary between them in the image)."""
        c = self.config
        if view.depth_interval(x.geometry)[1] > view.depth_interval(y.geometry)[0] + c.front_margin:
            return False
        if x.name in y.occluded_by:  # y goes on behind x
            return True
        (xl, xh), (yl, yh) = _across(x, view), _across(y, view)
        overlap = min(xh, yh) - max(xl, yl)
        return overlap >= c.overlap_fraction * max(1e-3, min(xh - xl, yh - yl))

    def _left(self, x: SceneObject, y: SceneObject, view: Viewpoint) -> bool:
        return view.lateral(x.geometry.middle) > view.lateral(y.geometry.middle) + self.config.side_margin

    def _under(self, x: SceneObject, y: SceneObject) -> bool:
        c = self.config
        return (x.geometry.high[2] <= y.geometry.low[2] + c.under_tolerance
                and _footprint_overlap(x.geometry, y.geometry) >= c.overlap_fraction)

    def _holding(self, x: SceneObject, scene: RelationScene) -> bool:
        """The gripper's grasp point lies within `holding_distance` of x's extent."""
        if scene.gripper is None or x.label not in self.config.movables:
            return False
        point = ObjectGeometry(scene.gripper, scene.gripper, scene.gripper)
        return gap(x.geometry, point) <= self.config.holding_distance

    def _free(self, x: SceneObject, scene: RelationScene) -> bool:
        """Nothing else movable near the middle of x, where the hand closes on it (a long tool
        whose end lies by a cup can still be grasped), that rises above x's `free_band`."""
        c = self.config
        grasped = _grasp_region(x.geometry, c.grasp_radius)
        band = x.geometry.low[2] + c.free_band * x.geometry.size[2]
        return (x.label in c.movables and not self._holding(x, scene)
                and all(gap(grasped, o.geometry) >= c.free_clearance for o in scene.objects.values()
                        if o.name != x.name and o.name not in x.same_as and o.label in c.movables
                        and o.confidence >= c.blocker_confidence and o.geometry.high[2] > band))

    def _clear(self, y: SceneObject, scene: RelationScene) -> bool:
        movables = [x for x in scene.objects.values() if x.name != y.name and x.label in self.config.movables]
        return y.label in self.config.surfaces and not any(self._on(x, y) for x in movables)

    def _empty(self, y: SceneObject, scene: RelationScene) -> bool:
        return y.label in self.config.containers and not any(
            self._inside(x, y) for x in scene.objects.values() if x.name != y.name)
