"""Base motions from odometry alone: turn to a heading, drive to a point, stand off an object.
No map: the ways round objects come from the extents the monitor has perceived."""

from __future__ import annotations

import contextlib
import heapq
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from vigil.config import check
from vigil.hal import Robot
from vigil.hal.errors import BlockedError, DeviceTimeoutError, HardwareError
from vigil.hal.geometry import wrap_angle

from .loop import SkillError

Box = tuple[np.ndarray, np.ndarray]  # (low, high) corners in the floor plane


class DroppedError(SkillError):
    """What the hand carried slipped from it while the base moved: the base stopped at once,
    so it lies by the hand."""


@dataclass(frozen=True)
class NavigationConfig:
    speed: float = 0.4  # m/s
    turn_rate: float = 1.0  # rad/s
    gain: float = 2.0  # 1/s, proportional gain on the remaining error
    position_tolerance: float = 0.02  # m
    # m short of the goal from which the base holds its heading: steering on the bearing there
    # spins it on the spot (a centimetre aside is a large bearing) and sweeps its corners about
    steer_until: float = 0.1
    heading_tolerance: float = 0.02  # rad
    control_period: float = 0.05  # s
    timeout: float = 30.0  # s per motion
    sweep_step_deg: float = 5.0  # between the headings at which a turn's swept footprint is checked
    standoff: float = 0.05  # m between the base's front and the object it approaches
    room_centre: tuple[float, float] = (0.0, 0.0)  # m; furniture is approached from the room's side
    room_half_size: float = 3.0  # m from the room's centre to its walls
    wall_clearance: float = 0.1  # m kept between the walls and the base turning on the spot
    base_radius: float = 0.29  # m, the base's footprint swept when it turns on the spot
    entry_distance: float = 0.6  # m out from the stand-off point, driven through square to the face
    detour_back: float = 0.3  # m backed up when blocked, before going round
    detour_offset: float = 0.8  # m to the side of the straight line at the detour's waypoint
    stall_time: float = 3.0  # s without progress after which a motion counts as blocked
    stall_progress: float = 0.02  # m or rad that count as progress
    blocked_arrival: float = 0.1  # m; a base blocked this near its stand-off point counts as there
    round_clearance: float = 0.1  # m kept between the turning base and the extent it goes round
    # m from the base's centre to the farthest point the arm reaches: a side that leaves the
    # focus further than this is tried after every side within reach, avoided ones included
    focus_reach: float = 0.95
    # a base that sets off with something in the hand stops the moment the hand loses it, so
    # that what slipped lies by the hand, not somewhere along the rest of the way
    stop_when_dropped: bool = True

    def __post_init__(self) -> None:
        check(self.speed > 0 and self.turn_rate > 0, "speed and turn_rate must be > 0")
        check(self.control_period > 0 and self.timeout > 0, "control_period and timeout must be > 0")
        check(self.steer_until >= 0, "steer_until must be >= 0")


class Navigator:
    def __init__(self, robot: Robot, config: NavigationConfig | None = None) -> None:
        self.robot = robot
        self.config = config or NavigationConfig()
        self.half_size = robot.base.config.half_size  # m from the base's centre to its front and side

    def _loop(self, step, what: str) -> None:
        """Call `step()` every control period until it returns True; stop the base after. A
        base that makes no progress for `stall_time` is blocked (BlockedError)."""
        c = self.config
        now = self.robot.clock.now()
        deadline, last_move, last_pose = now + c.timeout, now, self._pose()
        carrying = c.stop_when_dropped and self._holding()
        try:
            while not step():
                if carrying and not self._holding():
                    raise DroppedError(f"the hand lost what it carried: {what} not reached")
                now = self.robot.clock.now()
                if now > deadline:
                    raise BlockedError("base", f"{what} not reached within {c.timeout:.0f} s")
                pose = self._pose()
                if np.max(np.abs(pose - last_pose)) > c.stall_progress:
                    last_move, last_pose = now, pose
                elif now - last_move > c.stall_time:
                    raise BlockedError("base", f"blocked on the way: {what} not reached")
                self.robot.sleep(c.control_period)
        finally:
            self.robot.base.stop()

    def _holding(self) -> bool:
        return self.robot.arm.gripper_state().holding

    def _pose(self) -> np.ndarray:
        o = self.robot.base.odometry()
        return np.array([o.x, o.y, o.yaw])

    def turn_to(self, heading: float) -> None:
        c = self.config

        def step() -> bool:
            error = wrap_angle(heading - self.robot.base.odometry().yaw)
            if abs(error) < c.heading_tolerance:
                return True
            self.robot.base.set_velocity(0.0, float(np.clip(c.gain * error, -c.turn_rate, c.turn_rate)))
            return False

        self._loop(step, "heading")

    def drive_to(self, x: float, y: float) -> None:
        """Drive to the point; when something blocks the way, back up and go round it by a
        waypoint to one side of the straight line, then the other."""
        try:
            self._drive_straight(x, y)
            return
        except DeviceTimeoutError as blocked:
            error = blocked
        for side in (1.0, -1.0):
            o = self.robot.base.odometry()
            self.back_off(self.config.detour_back)
            line = np.array([x - o.x, y - o.y])
            normal = np.array([-line[1], line[0]]) / max(1e-6, float(np.linalg.norm(line)))
            detour = np.array([o.x, o.y]) + 0.5 * line + side * self.config.detour_offset * normal
            waypoint = self.in_room(detour)
            try:
                self._drive_straight(*waypoint)
                self._drive_straight(x, y)
                return
            except DeviceTimeoutError as blocked:
                error = blocked
        raise error

    def _drive_straight(self, x: float, y: float) -> None:
        """Face the point, then drive to it, steering on the way but for the last `steer_until`."""
        c = self.config
        odometry = self.robot.base.odometry()
        if np.hypot(x - odometry.x, y - odometry.y) < c.position_tolerance:
            return
        self.turn_to(float(np.arctan2(y - odometry.y, x - odometry.x)))

        def step() -> bool:
            o = self.robot.base.odometry()
            dx, dy = x - o.x, y - o.y
            ahead = dx * np.cos(o.yaw) + dy * np.sin(o.yaw)
            if ahead < c.position_tolerance:
                return True
            bearing = wrap_angle(float(np.arctan2(dy, dx)) - o.yaw) if ahead > c.steer_until else 0.0
            self.robot.base.set_velocity(
                float(min(c.speed, c.gain * ahead)),
                float(np.clip(c.gain * bearing, -c.turn_rate, c.turn_rate)),
            )
            return False

        self._loop(step, "position")

    def stand_off(self, low: np.ndarray, high: np.ndarray, focus: np.ndarray | None = None,
                  standoff: float | None = None, long_sides_only: bool = False,
                  avoid: frozenset[tuple[int, float]] = frozenset(),
                  obstacles: Sequence[Box] = ()) -> None:
        """Stop in front of a side of an object's extent (low, high), level with `focus` (a point
        on it to reach, e.g. an item on a table), facing the object: sides facing the room
        before those facing a wall, nearest `focus` first; only at a long side for furniture
        open at its front only. When the way to one side is blocked, the next side is tried;
        sides in `avoid` (axis, sign), where work was blocked before, come last but for those
        that leave `focus` out of the arm's reach. The way there goes round the object and the
        `obstacles` (extents low, high) between."""
        centre = (low[:2] + high[:2]) / 2
        focus_xy = centre if focus is None else np.asarray(focus[:2], dtype=np.float64)
        room = np.asarray(self.config.room_centre, dtype=np.float64)
        faces = []
        short_axis = int(np.argmin(high[:2] - low[:2]))  # the long sides face along it
        for axis in (short_axis,) if long_sides_only else (0, 1):
            for sign, bound in ((-1.0, low[axis]), (1.0, high[axis])):
                away = sign * (room[axis] - bound) <= 0  # facing a wall, not the room: the last resort
                faces.append((away, abs(focus_xy[axis] - bound), axis, sign, bound))
        faces.sort(key=lambda f: ((f[2], f[3]) in avoid, *f))
        error = HardwareError("base", "no side of the object leaves room to stand")
        extents = [(low, high), *obstacles]
        sides = self._standing_points(faces, focus_xy, low, high, standoff)
        # sides that leave the focus out of the arm's reach last, then those to avoid; before them,
        # those with a way in round what is perceived first
        def too_far(goal: np.ndarray) -> bool:
            return focus is not None and float(np.linalg.norm(goal - focus_xy)) > self.config.focus_reach

        sides.sort(key=lambda side: (too_far(side[0]), (side[1], side[2]) in avoid,
                                     self._way_in(*side, extents) is None))
        for goal, axis, sign in sides:
            try:
                self._stand_at(goal, axis, sign, extents)
                return
            except DeviceTimeoutError as blocked:  # someone or something stands there: try the next face
                error = blocked
        raise error

    def _stand_at(self, goal: np.ndarray, axis: int, sign: float, extents: Sequence[Box]) -> None:
        """Drive to `goal` by the way in round the `extents` (low, high), straight when there is
        none, and face the object."""
        way = self._way_in(goal, axis, sign, extents)
        with contextlib.suppress(DeviceTimeoutError):  # something stands there: go straight for the goal
            for point in self._way_in(goal, axis, sign, []) if way is None else way:
                self.drive_to(float(point[0]), float(point[1]))
        try:
            self.drive_to(float(goal[0]), float(goal[1]))
        except DeviceTimeoutError:
            o = self.robot.base.odometry()
            if np.hypot(goal[0] - o.x, goal[1] - o.y) > self.config.blocked_arrival:
                raise
        facing = np.zeros(2)
        facing[axis] = -sign
        self.turn_to(float(np.arctan2(facing[1], facing[0])))

    def _way_in(self, goal: np.ndarray, axis: int, sign: float,
                extents: Sequence[Box]) -> list[np.ndarray] | None:
        """Waypoints from here towards `goal` round the `extents`, coming in square to the face
        from the room's side of it (None: no way round them)."""
        o = self.robot.base.odometry()
        here = np.array([o.x, o.y])
        entry = goal.copy()
        entry[axis] += sign * self.config.entry_distance
        square = sign * (here[axis] - entry[axis]) < 0  # the robot is nearer the face than the entry point
        way = self.way_round(here, entry[:2] if square else goal[:2], extents)
        return None if way is None else [*way, *([entry] if square else [])]

    def _standing_points(self, faces: list, focus_xy: np.ndarray, low: np.ndarray, high: np.ndarray,
                         standoff: float | None) -> list[tuple[np.ndarray, int, float]]:
        """Where to stop in front of each face (in the order given), slid along the face away
        from a wall the turning base would touch; faces whose point leaves the base clear of
        the walls come first."""
        c = self.config
        gap = c.standoff if standoff is None else standoff
        points = []
        for *_, axis, sign, bound in faces:
            goal = np.array(focus_xy, dtype=np.float64)
            goal[axis] = bound + sign * (gap + self.half_size[0])
            other = 1 - axis
            goal[other] = np.clip(goal[other], low[other], high[other])
            inside = self.in_room(goal)
            goal[other] = inside[other]
            if abs(inside[axis] - goal[axis]) > c.base_radius:
                continue  # no room to stand there: against a wall
            points.append((inside[axis] != goal[axis], goal, axis, sign))
        return [(goal, axis, sign) for _, goal, axis, sign in sorted(points, key=lambda p: p[0])]

    def way_round(self, start: np.ndarray, end: np.ndarray,
                  extents: Sequence[Box]) -> list[np.ndarray] | None:
        """Waypoints from `start` to `end` (x, y) that keep the base clear of the extents (low,
        high): none when the straight way is clear, else the shortest way by corners of the
        extents widened for the turning base, in the room; None when there is no such way.
        Next to an extent, at either end, the way keeps clear of the extent itself: the base
        drives away from it or up to it, not through it."""
        c = self.config
        h = self.half_size[0]
        raw = [(np.asarray(low[:2], dtype=np.float64), np.asarray(high[:2], dtype=np.float64))
               for low, high in extents]
        widened = [(low - h, high + h) for low, high in raw]
        margin = c.base_radius + c.round_clearance - h  # from a body out to its corners for the turning base
        corners = [p for low, high in widened for p in _corners(low - margin, high + margin)]
        corners = [p for p in corners
                   if np.allclose(self.in_room(p), p) and not any(_inside(p, *b) for b in widened)]
        points = [np.asarray(start[:2], dtype=np.float64), *corners, np.asarray(end[:2], dtype=np.float64)]
        last = len(points) - 1
        boxes = list(zip(widened, raw, strict=True))
        at_start = [_nearness(points[0], *box) for box in boxes]
        at_end = [_nearness(points[last], *box) for box in boxes]

        def clear(i: int, j: int) -> bool:
            for k, box in enumerate(boxes):
                near = max(at_start[k] if i == 0 else 0, at_end[k] if j == last else 0)
                if near < 2 and _crosses(points[i], points[j], *box[near]):
                    return False
            return True

        if clear(0, last):
            return []
        return _shortest_way(points, clear)

    def side_of(self, low: np.ndarray, high: np.ndarray) -> tuple[int, float]:
        """The side (axis, sign) of the extent (low, high) the base stands at."""
        o = self.robot.base.odometry()
        robot = np.array([o.x, o.y])
        out = robot - np.clip(robot, low[:2], high[:2])
        axis = int(np.argmax(np.abs(out)))
        return axis, 1.0 if out[axis] >= 0 else -1.0

    def step_is_clear(self, distance: float, turn: float, extents: Sequence[Box], clearance: float) -> bool:
        """A step from where the base stands keeps its footprint `clearance` clear of the
        extents (low, high) all the way: driving `distance` m straight on (negative: back),
        then turning `turn` rad on the spot (positive: left)."""
        c, o = self.config, self.robot.base.odometry()
        here, heading = np.array([o.x, o.y]), np.array([np.cos(o.yaw), np.sin(o.yaw)])
        boxes = [(np.asarray(low[:2]) - clearance, np.asarray(high[:2]) + clearance) for low, high in extents]
        half = self.half_size
        moves = max(1, int(np.ceil(abs(distance) / half[1])))
        turns = max(1, int(np.ceil(abs(turn) / np.radians(c.sweep_step_deg))))
        poses = [(here + t * distance * heading, o.yaw) for t in np.linspace(0.0, 1.0, moves + 1)[1:]]
        poses += [(here + distance * heading, o.yaw + t * turn) for t in np.linspace(0.0, 1.0, turns + 1)[1:]]
        return not any(_footprint_meets(centre, yaw, half, *box) for centre, yaw in poses for box in boxes)

    def in_room(self, point: np.ndarray) -> np.ndarray:
        """`point` moved inside the room, far enough from the walls for the base to turn there."""
        c = self.config
        room = np.asarray(c.room_centre, dtype=np.float64)
        limit = c.room_half_size - c.base_radius - c.wall_clearance
        return np.clip(point, room - limit, room + limit)

    def back_off(self, distance: float) -> None:
        speed = self.config.speed / 2
        self.robot.base.drive(-speed, 0.0, distance / speed)


def _crosses(start: np.ndarray, end: np.ndarray, low: np.ndarray, high: np.ndarray) -> bool:
    """The segment from `start` to `end` (x, y) passes through the open box (low, high)."""
    t0, t1 = 0.0, 1.0
    d = np.asarray(end, dtype=np.float64) - start
    for axis in (0, 1):
        if abs(d[axis]) < 1e-12:
            if not low[axis] < start[axis] < high[axis]:
                return False
            continue
        a, b = sorted(((low[axis] - start[axis]) / d[axis], (high[axis] - start[axis]) / d[axis]))
        t0, t1 = max(t0, a), min(t1, b)
    return t0 < t1


def _footprint_meets(centre: np.ndarray, yaw: float, half: tuple[float, float],
                     low: np.ndarray, high: np.ndarray) -> bool:
    """A rectangle (half length, half width) at `centre`, turned by `yaw`, overlaps the box
    (low, high): no separating axis among the box's and the rectangle's."""
    along, across = np.array([np.cos(yaw), np.sin(yaw)]), np.array([-np.sin(yaw), np.cos(yaw)])
    corners = np.array([centre + a * half[0] * along + b * half[1] * across
                        for a in (-1, 1) for b in (-1, 1)])
    box = np.array(_corners(low, high))
    for axis in (np.array([1.0, 0.0]), np.array([0.0, 1.0]), along, across):
        a, b = corners @ axis, box @ axis
        if a.max() <= b.min() or b.max() <= a.min():
            return False
    return True


def _inside(point: np.ndarray, low: np.ndarray, high: np.ndarray) -> bool:
    """`point` (x, y) lies in the open box (low, high)."""
    return bool(np.all(np.asarray(point[:2]) > low) and np.all(np.asarray(point[:2]) < high))


def _nearness(point: np.ndarray, widened: Box, raw: Box) -> int:
    """0: `point` is clear of the widened extent; 1: in it, but clear of the extent itself
    (the base beside it); 2: in the extent itself (its perceived extent overlaps the base)."""
    return 2 if _inside(point, *raw) else 1 if _inside(point, *widened) else 0


def _corners(low: np.ndarray, high: np.ndarray) -> list[np.ndarray]:
    return [np.array(p) for p in ((low[0], low[1]), (high[0], low[1]), (high[0], high[1]), (low[0], high[1]))]


def _shortest_way(points: list[np.ndarray], clear: Callable[[int, int], bool]) -> list[np.ndarray] | None:
    """The points on the shortest way from the first of `points` to the last whose legs (i, j)
    are all `clear`, without either end (Dijkstra over the visibility graph); None when there
    is no such way."""
    goal = len(points) - 1
    distance, previous, done = {0: 0.0}, {}, set()
    frontier = [(0.0, 0)]
    while frontier:
        d, i = heapq.heappop(frontier)
        if i in done:
            continue
        if i == goal:
            way = []
            while i in previous:
                i = previous[i]
                way.append(points[i])
            return way[::-1][1:]
        done.add(i)
        for j in range(1, len(points)):
            if j in done or not clear(i, j):
                continue
            dj = d + float(np.linalg.norm(points[j] - points[i]))
            if dj < distance.get(j, np.inf):
                distance[j], previous[j] = dj, i
                heapq.heappush(frontier, (dj, j))
    return None
