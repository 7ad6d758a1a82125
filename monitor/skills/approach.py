"""Base skills: standing off an object (avoiding the sides remembered as bad), leaving it,
looking at it from another side, and standing off again when a pose is out of reach."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from vigil.config import check
from vigil.hal import HardwareError
from vigil.hal.errors import DeviceTimeoutError
from vigil.hal.language import kind_of, type_of
from vigil.hal.motions import look_at

from ..loop import SkillError
from .arm import ArmMotion
from .container_view import ContainerView
from .errors import reported_as
from .geometry import within_footprint
from .grasp_planning import GraspPlanner
from .memory import SkillMemory
from .scene import Scene

T = TypeVar("T")


@dataclass(frozen=True)
class ApproachConfig:
    # m from the base front to an object on the floor: in view, in reach, and 8 cm inside the world
    # model's close_distance: a stop a little short, or an extent seen thinner from near, still counts
    floor_standoff: float = 0.27
    person_standoff: float = 0.3  # m between the base's front and the person (room for the arm)
    covered_standoff: float = 0.15  # m further back from a covering support: room for the pitched hand
    open_at_front: tuple[str, ...] = ("shelf",)  # furniture reached from a long side only
    reposition_steps: tuple[float, ...] = (0.0, 0.15)  # m further back, per re-approach when out of reach
    leave_distance: float = 0.6  # m backed off when leaving an object of unknown extent
    leave_clearance: float = 0.85  # m from the base's centre to what it leaves (beyond CloseTo)
    # directions tried in turn when the way straight out is blocked, degrees from it
    leave_turns_deg: tuple[float, ...] = (0.0, 45.0, -45.0, 90.0, -90.0)
    # m from the base's centre to the floor below where an item slipped from the hand, looked at
    # from there: nearer, the learned detector misses most items lying steeply below the camera
    slip_look_distance: float = 1.0

    def __post_init__(self) -> None:
        check(len(self.leave_turns_deg) > 0, "leave_turns_deg: need a direction (0: straight away)")
        check(self.slip_look_distance > 0, "slip_look_distance must be > 0 (m)")


class Approach:
    """Where the base stands for the other skills, and the sides of objects it remembers."""

    def __init__(self, scene: Scene, memory: SkillMemory, arm: ArmMotion, planner: GraspPlanner,
                 view: ContainerView, config: ApproachConfig) -> None:
        self.scene, self.memory, self.arm, self.planner = scene, memory, arm, planner
        self.view, self.config = view, config
        self.navigator = scene.navigator

    def approach(self, name: str, extra: float = 0.0) -> None:
        """Stand off `name`, level with the object of the task resting on it if there is one;
        for the floor, stand off the object of the task lying on it."""
        focus_name = self.memory.focus
        if type_of(name) == "floor":
            g = self.scene.located(focus_name) if focus_name else None
            if g is None:
                raise SkillError("approaching the floor needs the object of the task located on it")
            avoid = frozenset(self.memory.blocked(focus_name))
            self.navigator.stand_off(g.low, g.high, None, self.config.floor_standoff + extra, avoid=avoid,
                                     obstacles=self.scene.obstacles(focus_name))
            return
        g = self.scene.located(name)
        focus = self.scene.geometry(focus_name) if focus_name else None
        on_it = focus is not None and within_footprint(focus.centre, g)
        person = kind_of(name) == "person"
        standoff = self.config.person_standoff if person else self.navigator.config.standoff
        if on_it and self.planner.covered(focus, name):
            standoff += self.config.covered_standoff
        avoid = self.memory.blocked(name) | self.memory.offered(name)
        self.navigator.stand_off(g.low, g.high, focus.centre if on_it else None, standoff + extra,
                                 long_sides_only=type_of(name) in self.config.open_at_front,
                                 avoid=frozenset(avoid), obstacles=self.scene.obstacles(name))

    def leave(self, name: str) -> None:
        """Move out to `leave_clearance` from the nearest point of `name`'s extent, straight
        away or, when that way is blocked, turned off it by each of `leave_turns_deg`; ways the
        room's walls cut short come last, least cut first (backing off `leave_distance` when
        there is no extent to move away from)."""
        g = self.scene.geometry(name) if type_of(name) != "floor" else None
        robot = self.scene.base_xy()
        nearest = robot if g is None else np.clip(robot, g.low[:2], g.high[:2])
        away = robot - nearest
        if np.linalg.norm(away) < 1e-3:  # no extent, or the robot stands over it
            self.navigator.back_off(self.config.leave_distance)
            return
        heading = float(np.arctan2(away[1], away[0]))
        ways = []  # (how much the walls cut the way short, where it ends)
        for turn in self.config.leave_turns_deg:
            angle = heading + np.radians(turn)
            out = nearest + self.config.leave_clearance * np.array([np.cos(angle), np.sin(angle)])
            inside = self.navigator.in_room(out)
            ways.append((float(np.linalg.norm(inside - out)), inside))
        for _, target in sorted(ways, key=lambda way: way[0]):
            try:
                self.navigator.drive_to(float(target[0]), float(target[1]))
                return
            except DeviceTimeoutError as exc:
                blocked = exc
        raise blocked

    def look_from_another_side(self, name: str) -> None:
        """Stand off `name` at a side it was not looked at from before (nor where the robot
        stands now), facing it; look into a container from the view's `view_distance`."""
        g = self.scene.located(name)
        looked = self.memory.looks(name)
        looked.add(self.scene.side_of(name))
        with reported_as(self.scene.robot, f"look_from_another_side({name})"):
            self.navigator.stand_off(g.low, g.high, None, avoid=frozenset(looked),
                                     obstacles=self.scene.obstacles(name))
            side = self.scene.side_of(name)
            if side in looked:
                raise SkillError(f"no other side of {name} to look from: the others are blocked")
            looked.add(side)
            if kind_of(name) == "container":
                self.view.stand_back_to_look_inside(name)

    def look_where_slipped(self, name: str) -> bool:
        """Stand `slip_look_distance` from the floor below where the hand was when `name` was
        found slipped from it (backing straight off when that spot lies ahead), facing it, the
        empty arm out of the camera's view and the head on the spot; False when `name` did not
        slip."""
        hand = self.scene.world.slipped_from_hand(name)
        if hand is None:
            return False
        spot, robot = np.array([hand[0], hand[1], 0.0]), self.scene.robot
        with reported_as(robot, f"look_where_slipped({name})"):
            self._stand_back_from(spot[:2], self.config.slip_look_distance)
            self.face(spot)
            with contextlib.suppress(DeviceTimeoutError):  # a blocked arm or head looks from where it is
                self.arm.lower()
                look_at(robot, spot)
        return True

    def _stand_back_from(self, spot: np.ndarray, distance: float) -> None:
        """Bring the base's centre `distance` from `spot` (x, y): straight back while the spot
        lies ahead, else by driving to the point that far from it on the base's side."""
        pose = self.scene.base_pose()
        heading = pose.rotation[:2, 0]
        away = pose.position[:2] - spot
        along = float(away @ heading)  # < 0: the spot lies ahead
        if along < 0 and np.linalg.norm(away) < distance:
            self.navigator.back_off(along + float(np.sqrt(along**2 + distance**2 - away @ away)))
            return
        direction = away / max(1e-6, float(np.linalg.norm(away)))
        goal = self.navigator.in_room(spot + distance * direction)
        self.navigator.drive_to(float(goal[0]), float(goal[1]))

    def within_reach(self, plan: Callable[[], T], support: str) -> T:
        """`plan()` (a grasp or release pose search), after standing off `support` again, each
        time a little further back, when what it needs is out of the arm's reach."""
        try:
            return plan()
        except SkillError as exc:
            error = exc
        for extra in self.config.reposition_steps:
            self.approach(support, extra)
            try:
                return plan()
            except SkillError as exc:
                error = exc
        raise error

    def face(self, point: np.ndarray) -> None:
        """Turn the base on the spot towards a point of the floor plane (world frame)."""
        away = np.asarray(point[:2]) - self.scene.base_xy()
        self.navigator.turn_to(float(np.arctan2(away[1], away[0])))

    @contextlib.contextmanager
    def noting_blocked_side(self, name: str) -> Iterator[None]:
        """Remember the side of `name` the base stands at when an arm motion there is blocked."""
        try:
            yield
        except HardwareError:
            if self.scene.geometry(name) is not None:
                self.memory.note_blocked(name, self.scene.side_of(name))
            raise
