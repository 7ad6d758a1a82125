"""Skills: every plan action carried out over `hal.Robot` alone, so they run on either
backend. Object positions come from the monitor's world model (what perception last saw)."""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from vigil.config import check
from vigil.envs.actions import SearchAction, apply_search_action
from vigil.envs.config import ActionSteps
from vigil.hal import HardwareError, Pose, Robot
from vigil.hal.errors import BlockedError, DeviceLostError, DeviceTimeoutError, UnreachablePoseError
from vigil.hal.geometry import slerp
from vigil.hal.language import kind_of, type_of
from vigil.hal.motions import look_at, pitched_grasp_pose, side_grasp_pose, top_down_grasp_pose
from vigil.perception.localisation import ObjectGeometry, in_sight

from .lid import LidConfig, LidGeometry, OpenedLid, shut_lid
from .loop import SkillError
from .navigation import NavigationConfig, Navigator
from .planner import Atom, Step
from .tasks import ROBOT


class OutOfReachError(SkillError):
    """No pose a skill needs is within the arm's reach, from any stand it tried."""


SEARCH_ACTIONS = {a.name.lower(): a for a in SearchAction}
HALF_TURN = Pose.from_xyz_rpy((0.0, 0.0, 0.0), (0.0, 0.0, np.pi))  # about the hand's approach axis


class WorldModel(Protocol):
    def geometry(self, name: str) -> ObjectGeometry | None:
        """Where `name` was last perceived (world frame), or None."""

    def forget(self, name: str) -> None:
        """Drop where `name` was perceived: the hand found it is not there."""

    def known(self) -> dict[str, ObjectGeometry]:
        """Everything perceived so far, by name (world frame)."""

    def perceive(self, attend: tuple[str, ...] = ()) -> frozenset[Atom]:
        """Look at `attend` and update what is perceived (a skill that needs a nearer view)."""


@dataclass(frozen=True)
class SkillConfig:
    carry_position: tuple[float, float, float] = (0.35, 0.0, 1.0)  # m, base frame: a raised holding hand
    carry_tolerance: float = 0.05  # m from carry_position within which a holding arm counts as raised
    carry_joint_tolerance: float = 0.05  # rad from carry_joints within which an empty arm counts as raised
    carry_joints: tuple[float, ...] = (0.0, -0.2, 1.6, 0.0, 1.2, 0.0)  # raised empty arm; reach checks' seed
    clear_view_joints: tuple[float, ...] = (0.35, -2.1, 2.0, 0.0, 0.8, 0.0)  # empty arm folded back out of
    # the view of a camera tilted right down (the home pose shows below it)
    approach_height: float = 0.10  # m above a release point before moving onto it
    approach_heights: tuple[float, ...] = (0.10, 0.06, 0.03)  # m above a top-down grasp, tried in order
    side_approach_distances: tuple[float, ...] = (0.15, 0.10, 0.06)  # m back from a side grasp
    handover_step_back: float = 0.4  # m the base backs off after a hand-over
    retract: float = 0.15  # m the hand draws back along its approach after letting go
    reach_tolerance: float = 0.01  # m between the grasp centre and its world target
    reach_corrections: int = 4  # re-commands when the base moved under the arm
    slide_step: float = 0.03  # m between the waypoints of a straight-line hand motion
    # rad; a shoulder or elbow joint turning further than this between two waypoints of a
    # straight-line motion means the arm would swing round into another posture (sweeping
    # whatever is near, a toolbox's open lid): lowering into a container stops there, planning
    # counts the line out of reach (the wrist's joints may turn far near its singularity,
    # moving the hand little)
    slide_joint_jump: float = 1.0
    side_entry_back: float = 0.15  # m behind the side grasp's start, passed through on the way
    side_grasp_height: float = 0.08  # m; objects at least this tall are grasped from the side
    side_grasp_min_bottom: float = 0.3  # m; lower objects (on the floor) are grasped from above,
    # higher ones from the side (standing) or pitched from the front (lying)
    overhang_clearance: float = 0.2  # m; a support rising this far above a lying object covers it
    pitched_grasp_deg: float = 50.0  # below the horizontal: the hand's approach to a lying object
    along_view_deg: float = 45.0  # a flat object's axis this near the view's is grasped pitched
    fingertip_clearance: float = 0.005  # m kept between a pitched hand's fingertips and the support
    finger_reach: float = 0.05  # m from the grasp centre to the fingertips
    palm_offset: float = 0.05  # m from the grasp centre back to the palm's face
    palm_clearance: float = 0.025  # m kept between the palm and a wide object grasped from the side
    covered_standoff: float = 0.15  # m further back from a covering support: room for the pitched hand
    entry_margin: float = 0.05  # m outside a covering support's extent where the hand lines up
    entry_min_reach: float = 0.4  # m from the base's centre, at least, to where the hand lines up
    lift: float = 0.10  # m (the lift action)
    lift_clearance: float = 0.04  # m lifted off the support at the end of a grasp
    withdraw: float = 0.2  # m the object is drawn back towards the base after a grasp
    blocked_back_off: float = 0.3  # m the base backs off when something blocks the arm, before trying again
    reposition_steps: tuple[float, ...] = (0.0, 0.15)  # m further back, per re-approach when out of reach
    release_clearance: float = 0.02  # m between an object's bottom and its support when released
    # the release point seen anew when lowering (the held object in full view now) more than
    # this far aside (m) or turned (degrees) from the hand over it: it is held over it first
    rehover_distance: float = 0.02
    rehover_deg: float = 10.0
    release_inset: float = 0.08  # m inside a surface's edge where what is placed on it is let go
    container_rim_height: float = 0.18  # m above a container's bottom (the toolbox's walls)
    # m beyond a container's middle, away from the base, where what is put in it is let go: the near
    # part of its bottom is hidden behind the near wall from where the robot stands
    container_far_offset: float = 0.04
    # m from the base's centre to a container's middle, at least, when checking what was let go in
    # it: nearer, its bottom lies below the camera's view; much further, the near wall hides it
    container_view_distance: float = 0.45
    # looking into a container: points over its bottom, `interior_inset` m inside its extent on an
    # `interior_grid` square grid; seeing fewer than `interior_seen_fraction` of those in view (not
    # within `interior_border` pixels of the frame's edge, nor hidden by anything more than
    # `interior_occlusion` m nearer) means something stands between, e.g. a lid opened towards the robot
    interior_inset: float = 0.05
    interior_grid: int = 4
    interior_seen_fraction: float = 0.5
    interior_border: int = 5
    interior_occlusion: float = 0.05
    handover_height: float = 1.05  # m, the person's hand
    handover_reach: float = 0.55  # m from the base's centre towards the person, at most
    handover_clearance: float = 0.05  # m kept between the offered object and the person's extent
    # m from the base front to an object on the floor: in view, in reach, and 8 cm inside the world
    # model's close_distance: a stop a little short, or an extent seen thinner from near, still counts
    floor_standoff: float = 0.27
    person_standoff: float = 0.3  # m between the base's front and the person (room for the arm)
    open_at_front: tuple[str, ...] = ("shelf",)  # furniture reached from a long side only
    leave_distance: float = 0.6  # m backed off when leaving an object of unknown extent
    leave_clearance: float = 0.85  # m from the base's centre to what it leaves (beyond CloseTo)
    # directions tried in turn when the way straight out is blocked, degrees from it
    leave_turns_deg: tuple[float, ...] = (0.0, 45.0, -45.0, 90.0, -90.0)
    open_fraction: float = 0.8  # of the gripper's opening above which the hand counts as open
    navigation: NavigationConfig = field(default_factory=NavigationConfig)
    search_steps: ActionSteps = field(default_factory=ActionSteps)
    lid: LidConfig = field(default_factory=LidConfig)

    def __post_init__(self) -> None:
        check(len(self.carry_joints) == 6, "carry_joints: need 6 values")
        check(len(self.leave_turns_deg) > 0, "leave_turns_deg: need a direction (0: straight away)")
        check(len(self.clear_view_joints) == 6, "clear_view_joints: need 6 values")


class HalSkills:
    def __init__(self, robot: Robot, world: WorldModel, config: SkillConfig | None = None) -> None:
        self.robot, self.world = robot, world
        self.config = config or SkillConfig()
        self.navigator = Navigator(robot, self.config.navigation)
        self._blocked_sides: dict[str, set[tuple[int, float]]] = {}  # where arm work got stuck, per object
        self._looked_from: dict[str, set[tuple[int, float]]] = {}  # sides looked from, per object
        self._offered_from: dict[str, set[tuple[int, float]]] = {}  # sides of a person held out to
        self._failed_grasps: dict[str, set[str]] = {}  # grasp kinds tried in vain, per item
        self._lids: dict[str, OpenedLid] = {}  # each lid opened here: how, how far, from where
        self.focus: str | None = None  # the task's item, set by whoever runs the task
        self._handlers: dict[str, Callable[..., None]] = {
            "approach": self._approach,
            "leave": self._leave,
            "rise_arm": self._rise_arm,
            "lower_arm": self._lower_arm,
            "open_hand": self._open_hand,
            "close_hand": self._close_hand,
            "grasp_start": self._reach_and_close,
            "grasp_from_inside_start": self._reach_and_close,
            "grasp_end": self._lift_and_carry,
            "grasp_from_inside_end": self._lift_and_carry,
            "lift_start": self._lift,
            "place_start": self._hover_over,
            "put_inside_start": self._hover_over,
            "dispose_start": self._hover_over,
            "place_end": self._lower_and_release,
            "put_inside_end": self._lower_and_release,
            "dispose_end": self._lower_and_release,
            "hand_over_start": self._offer,
            "hand_over_end": self._release_and_retract,
            "open_start": self._open_lid,
            "open_end": self._let_go_of_lid,
            "close_start": self._close_lid,
            "close_end": self._let_go_of_lid,
        }

    # -- the Skills protocol -------------------------------------------------------------
    def execute(self, step: Step) -> None:
        name, args = step.name, step.action[1:]
        try:
            if name in SEARCH_ACTIONS:
                apply_search_action(self.robot, SEARCH_ACTIONS[name], self.config.search_steps)
            elif name in self._handlers:
                self._handlers[name](*args[1:])
            elif name.endswith("_end"):
                return  # the end of a durable action with no motion of its own
            else:
                raise SkillError(f"no skill carries out {name!r} in this version")
        except DeviceLostError:
            self._halt_on_loss()
            raise
        except HardwareError as exc:
            raise SkillError(f"{name}({', '.join(args)}): {exc}") from exc

    def robot_state(self) -> frozenset[Atom]:
        gripper = self.robot.arm.gripper_state()
        atoms: set[Atom] = set()
        if not gripper.holding:
            atoms.add(("hand_free", ROBOT))
        wide = gripper.opening >= self.config.open_fraction * self.robot.arm.gripper_config.max_opening
        if wide and not gripper.holding:
            atoms.add(("hand_open", ROBOT))
        if self._arm_raised(gripper.holding):
            atoms.add(("arm_raised", ROBOT))
        return frozenset(atoms)

    def stop(self) -> None:
        self.robot.estop()

    def _halt_on_loss(self) -> None:
        """A device's link is lost: e-stop the whole robot, as far as it can be stopped, before
        the DeviceLostError goes on up (not as a SkillError: recovery would drive it again)."""
        with contextlib.suppress(HardwareError):
            self.robot.estop()

    def go_to(self, x: float, y: float) -> None:
        try:
            self.navigator.drive_to(x, y)
        except DeviceLostError:
            self._halt_on_loss()
            raise
        except HardwareError as exc:
            raise SkillError(f"go_to({x:.2f}, {y:.2f}): {exc}") from exc

    def look_from_another_side(self, name: str) -> None:
        """Stand off `name` at a side it was not looked at from before (nor where the robot
        stands now), facing it; look into a container from `container_view_distance`."""
        g = self._geometry(name)
        looked = self._looked_from.setdefault(name, set())
        looked.add(self._side_of(name))
        try:
            self.navigator.stand_off(g.low, g.high, None, avoid=frozenset(looked),
                                     obstacles=self.obstacles(name))
            side = self._side_of(name)
            if side in looked:
                raise SkillError(f"no other side of {name} to look from: the others are blocked")
            looked.add(side)
            if kind_of(name) == "container":
                self._stand_back_to_look_inside(name)
        except DeviceLostError:
            self._halt_on_loss()
            raise
        except HardwareError as exc:
            raise SkillError(f"look_from_another_side({name}): {exc}") from exc

    def _arm_raised(self, holding: bool) -> bool:
        """An empty arm in the raised joint pose, or a holding hand up at the carry position."""
        c = self.config
        if holding:
            hand = self.robot.arm.end_effector_pose().position
            return bool(np.linalg.norm(hand - np.asarray(self.config.carry_position)) < c.carry_tolerance)
        joints = self.robot.arm.joint_positions()
        return bool(np.max(np.abs(joints - np.asarray(c.carry_joints))) < c.carry_joint_tolerance)

    # -- helpers ---------------------------------------------------------------------------
    def _geometry(self, name: str) -> ObjectGeometry:
        geometry = self.world.geometry(name)
        if geometry is None:
            raise SkillError(f"{name} has not been located: search for it first")
        return geometry

    def _side_of(self, name: str) -> tuple[int, float]:
        """The side (axis, sign) of located `name`'s extent the base stands at."""
        g = self._geometry(name)
        return self.navigator.side_of(g.low, g.high)

    def obstacles(self, target: str = "") -> list[tuple[np.ndarray, np.ndarray]]:
        """Extents (low, high) of what the base goes round on its way to `target`: the furniture,
        fixtures and people perceived so far (items are on them or small)."""
        return [(g.low, g.high) for name, g in self.world.known().items()
                if name != target and kind_of(name) != "item" and type_of(name) != "floor"]

    def _base_pose(self) -> Pose:
        return self.robot.base.odometry().pose()

    def _move_grasp_to(self, world_pose: Pose, max_jump: float | None = None) -> None:
        """Move the grasp centre to `world_pose`, correcting for the base turning under the
        arm's motion (closed on odometry); refused when the shoulder or elbow would turn more
        than `max_jump`."""
        for _ in range(self.config.reach_corrections + 1):
            q = self._nearest_solution(self._base_pose().inverse() @ world_pose)
            if max_jump is not None:
                jump = _posture_change(q, self.robot.arm.joint_positions())
                if jump > max_jump:
                    raise UnreachablePoseError("arm", f"following the line would swing the arm by "
                                                      f"{jump:.1f} rad")
            try:
                self.robot.arm.move_joints(q)
            except DeviceTimeoutError:
                # within reach_tolerance it has arrived, held back only by what it touches (the
                # palm pressing on what it comes to grasp); further off it is blocked
                if self._grasp_error(world_pose) >= self.config.reach_tolerance:
                    raise
                return
            if self._grasp_error(world_pose) < self.config.reach_tolerance:
                return

    def _grasp_error(self, world_pose: Pose) -> float:
        """How far (m) the grasp centre is from `world_pose`'s position."""
        return float(np.linalg.norm(self._current_grasp().position - world_pose.position))

    def _nearest_solution(self, pose: Pose) -> np.ndarray:
        """Joints for `pose` (base frame) or, for an empty hand, for its twin turned half a turn
        about the approach axis (the two-finger hand is symmetric, what it holds is not),
        whichever is nearer the arm's joints now: a flipped wrist would sweep the hand through
        the workspace."""
        now = self.robot.arm.joint_positions()
        twins = (pose,) if self.robot.arm.gripper_state().holding else (pose, pose @ HALF_TURN)
        solutions = []
        for twin in twins:
            try:
                solutions.append(self.robot.arm.inverse_kinematics(twin, now))
            except UnreachablePoseError as exc:
                error = exc
        if not solutions:
            raise error
        return min(solutions, key=lambda q: float(np.max(np.abs(q - now))))

    def _slide_to(self, world_pose: Pose, max_jump: float | None = None, turn: bool = False) -> None:
        """Move the grasp centre to `world_pose` along a straight line (short joint moves), so
        the hand does not swing through what it is about to grasp or release; with `max_jump`,
        refused where the shoulder or elbow would turn further than that for one waypoint; with
        `turn`, the hand turns on the way from how it is held now."""
        for pose in self._waypoints(self._current_grasp(), world_pose, turn):
            self._move_grasp_to(pose, max_jump)

    @staticmethod
    def _above(world_pose: Pose, height: float) -> Pose:
        return Pose(world_pose.position + [0.0, 0.0, height], world_pose.quaternion)

    def _face(self, point: np.ndarray) -> None:
        """Turn the base on the spot towards a point of the floor plane (world frame)."""
        away = np.asarray(point[:2]) - self._base_pose().position[:2]
        self.navigator.turn_to(float(np.arctan2(away[1], away[0])))

    def _raised_grasp(self) -> Pose:
        """The grasp centre's world pose with the arm raised (`carry_joints`)."""
        return self._base_pose() @ self.robot.arm.forward_kinematics(np.asarray(self.config.carry_joints))

    def _current_grasp(self) -> Pose:
        return self._base_pose() @ self.robot.arm.end_effector_pose()

    # -- skills ------------------------------------------------------------------------------
    def _approach(self, name: str, extra: float = 0.0) -> None:
        """Stand off `name`, level with the object of the task resting on it if there is one;
        for the floor, stand off the object of the task lying on it."""
        if type_of(name) == "floor":
            g = self._geometry(self.focus) if self.focus else None
            if g is None:
                raise SkillError("approaching the floor needs the object of the task located on it")
            avoid = frozenset(self._blocked_sides.get(self.focus, set()))
            self.navigator.stand_off(g.low, g.high, None, self.config.floor_standoff + extra, avoid=avoid,
                                     obstacles=self.obstacles(self.focus))
            return
        g = self._geometry(name)
        focus = self.world.geometry(self.focus) if self.focus else None
        on_it = focus is not None and _within_footprint(focus.centre, g)
        person = kind_of(name) == "person"
        standoff = self.config.person_standoff if person else self.navigator.config.standoff
        if on_it and self._covered(focus, name):
            standoff += self.config.covered_standoff
        avoid = self._blocked_sides.get(name, set()) | self._offered_from.get(name, set())
        self.navigator.stand_off(g.low, g.high, focus.centre if on_it else None, standoff + extra,
                                 long_sides_only=type_of(name) in self.config.open_at_front,
                                 avoid=frozenset(avoid), obstacles=self.obstacles(name))

    def _leave(self, name: str) -> None:
        """Move out to `leave_clearance` from the nearest point of `name`'s extent, straight
        away or, when that way is blocked, turned off it by each of `leave_turns_deg`; ways the
        room's walls cut short come last, least cut first (backing off `leave_distance` when
        there is no extent to move away from)."""
        g = self.world.geometry(name) if type_of(name) != "floor" else None
        robot = self._base_pose().position[:2]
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

    def _rise_arm(self) -> None:
        """Raise the arm: an empty hand to the raised joint pose (elbow up, clear of the
        workspace); a holding hand up in front of the camera."""
        self._backing_off_if_blocked(self._raise)

    def _raise(self) -> None:
        if not self.robot.arm.gripper_state().holding:
            self.robot.arm.move_joints(self.config.carry_joints)
            return
        self._move_grasp_to(self._base_pose() @ self._carry_pose())

    def _backing_off_if_blocked(self, motion) -> None:
        """Run an arm motion; when something (a person beside the robot) blocks the arm, back
        the base off `blocked_back_off` and run it once more. Any other failure (a lost device
        above all) is raised as it is: the base does not move."""
        try:
            motion()
        except BlockedError:
            self.navigator.back_off(self.config.blocked_back_off)
            motion()

    def _carry_pose(self) -> Pose:
        """The carry position (base frame), the hand turned about the vertical to point
        forward: what it holds stays as upright as it was."""
        hand = self.robot.arm.end_effector_pose()
        ahead = hand.rotation[:2, 2]
        turn = -float(np.arctan2(ahead[1], ahead[0])) if np.linalg.norm(ahead) > 0.3 else 0.0
        about_vertical = Pose.from_xyz_rpy(self.config.carry_position, (0.0, 0.0, turn))
        return about_vertical @ Pose(np.zeros(3), hand.quaternion)

    def _lower_arm(self) -> None:
        self.robot.arm.move_joints(self.robot.arm.config.home)

    def _open_hand(self) -> None:
        self.robot.arm.open_gripper()

    def _close_hand(self) -> None:
        self.robot.arm.close_gripper()

    def _reachable(self, world_pose: Pose) -> bool:
        return self._reachable_line(world_pose, world_pose)

    def _reachable_line(self, start: Pose, end: Pose, turn: bool = False) -> bool:
        """The arm can slide the grasp centre from `start` to `end` (world poses, `end`'s
        orientation or, with `turn`, turning from `start`'s), each waypoint solved from the
        last, the first from the raised pose, without swinging round into another posture."""
        base = self._base_pose().inverse()
        seed, first = np.asarray(self.config.carry_joints), True
        for pose in self._waypoints(start, end, turn):
            try:
                q = self.robot.arm.inverse_kinematics(base @ pose, seed)
            except UnreachablePoseError:
                return False
            if not first and _posture_change(q, seed) > self.config.slide_joint_jump:
                return False
            seed, first = q, False
        return True

    def _waypoints(self, start: Pose, end: Pose, turn: bool = False) -> list[Pose]:
        """Poses `slide_step` apart on the straight line from `start` (excluded unless it is
        `end`) to `end`, in `end`'s orientation or, with `turn`, turning from `start`'s to it."""
        steps = max(1, int(np.ceil(np.linalg.norm(end.position - start.position) / self.config.slide_step)))
        fractions = np.linspace(0.0, 1.0, steps + 1)[1:]
        return [Pose(start.position + f * (end.position - start.position),
                     slerp(start.quaternion, end.quaternion, f) if turn else end.quaternion)
                for f in fractions]

    def _grasp_kinds(self, g: ObjectGeometry, support: str) -> tuple[str, ...]:
        """The grasps that suit the extent `g`, best first: from the side, half-way up, for
        raised objects taller than `side_grasp_height`; pitched from the front for flat ones
        lying along the view on furniture and any under a board (a shelf's above, or
        furniture's over the floor: a straight arm over a table, or a vertical hand under a
        board, would hit it), then from above, under the board as far as its room allows; else
        from above."""
        if self._upright(g):
            return ("side",)
        if self._pitched(g, support):
            return ("pitched", "top_down")
        return ("top_down",)

    def _grasp_order(self, item: str, support: str) -> list[str]:
        """The grasps of `item`, best first, those not yet tried in vain before the others
        (all again, best first, once all were)."""
        kinds = self._grasp_kinds(self._geometry(item), support)
        failed = self._failed_grasps.setdefault(item, set())
        if failed >= set(kinds):
            failed.clear()
        return sorted(kinds, key=lambda kind: kind in failed)

    def _grasp_and_approach(self, g: ObjectGeometry, kind: str) -> tuple[Pose, Pose]:
        """A grasp of `kind` of the extent `g` and a pose to come onto it from, both within reach."""
        grasps = {"side": self._side_grasp, "pitched": self._pitched_grasp, "top_down": self._top_down_grasp}
        return grasps[kind](g)

    def _pitched(self, g: ObjectGeometry, support: str) -> bool:
        """Grasped pitched from the front: lying on furniture, under a covering support or
        flat (a taller object's rim would meet the palm) and along the view (a pitched hand
        cannot close across an object lying across it: that one is taken from above)."""
        flat = bool(g.size[2] < self.config.side_grasp_height)
        covered = self._covered(g, support)
        if self._upright(g) or not (self._raised(g) or covered) or not (flat or covered):
            return False
        along = np.cos(np.deg2rad(self.config.along_view_deg))
        return covered or g.axis is None or abs(float(g.axis[:2] @ self._toward(g))) >= along

    def _covered(self, g: ObjectGeometry, support: str) -> bool:
        """Something rises well above the object: there is no room over it for a vertical hand."""
        return self._cover(g, support) is not None

    def _cover(self, g: ObjectGeometry, support: str) -> ObjectGeometry | None:
        """The extent rising well above the object over it: its support's (a shelf with a
        board above) or, on the floor, that of the furniture it lies under; None in the open."""
        if type_of(support) != "floor":
            over = [self.world.geometry(support)]
        else:
            over = [f for name, f in self.world.known().items()
                    if kind_of(name) == "surface" and type_of(name) != "floor"
                    and _within_footprint(g.middle, f)]
        return next((f for f in over if f is not None
                     and f.high[2] > g.high[2] + self.config.overhang_clearance), None)

    def _entry(self, g: ObjectGeometry, support: str, above: Pose, kind: str) -> Pose | None:
        """Where the hand lines up before coming in along its approach axis: behind the side
        grasp's start on an open support; outside the support, level with the grasp's start,
        for a pitched grasp or under a covering support; None for a grasp from above in the open."""
        cover = self._cover(g, support)
        if kind == "side" and cover is None:
            return Pose(above.position - self.config.side_entry_back * above.rotation[:, 2], above.quaternion)
        if kind == "top_down" and cover is None:
            return None
        back = -self._toward(g)
        out_of = cover or self._geometry(support)
        distance = _way_out(out_of, above.position[:2], back, self.config.entry_margin)
        ahead = float((self._base_pose().position[:2] - above.position[:2]) @ back)  # from the base
        distance = min(distance, max(0.0, ahead - self.config.entry_min_reach))  # not over the base
        return Pose(above.position + distance * np.r_[back, 0.0], above.quaternion)

    def _standing(self, g: ObjectGeometry) -> bool:
        """Tall enough and standing, not lying on its side."""
        return bool(g.size[2] >= self.config.side_grasp_height and g.size[2] >= 0.8 * max(g.size[:2]))

    def _upright(self, g: ObjectGeometry) -> bool:
        """Standing and raised (a horizontal hand cannot come down to the floor): grasped from
        the side."""
        return self._standing(g) and self._raised(g)

    def _raised(self, g: ObjectGeometry) -> bool:
        """Off the floor, on furniture."""
        return bool(g.low[2] >= self.config.side_grasp_min_bottom)

    def _side_grasp(self, g: ObjectGeometry) -> tuple[Pose, Pose]:
        """Half-way up the object, at its estimated centre, or short of it when the object is
        so wide that the palm would meet it first."""
        centre, toward, half_depth = self._seen_centre(g)
        short = max(0.0, half_depth + self.config.palm_clearance - self.config.palm_offset)
        grasp = side_grasp_pose(np.r_[centre - short * toward, 0.0], float(g.low[2] + g.size[2] / 2), toward)
        return self._come_in_along(grasp, "side grasp", g)

    def _come_in_along(self, grasp: Pose, kind: str, g: ObjectGeometry) -> tuple[Pose, Pose]:
        """`grasp` and a pose back along its approach axis to come onto it from, both within reach."""
        if self._reachable(grasp):
            for back in self.config.side_approach_distances:
                before = Pose(grasp.position - back * grasp.rotation[:, 2], grasp.quaternion)
                if self._reachable(before):
                    return grasp, before
        raise OutOfReachError(f"no {kind} of the object at {np.round(g.middle, 2).tolist()} is within reach")

    def _toward(self, g: ObjectGeometry) -> np.ndarray:
        """The horizontal unit direction from the base to the object."""
        toward = g.middle[:2] - self._base_pose().position[:2]
        return toward / max(1e-6, float(np.linalg.norm(toward)))

    def _seen_centre(self, g: ObjectGeometry) -> tuple[np.ndarray, np.ndarray, float]:
        """The centre (x, y) of a round object seen from the base, the direction towards it
        and its half depth along that direction: the camera sees only the near side, so the
        seen extent is deepened to the object's width across the view."""
        toward = self._toward(g)
        across = np.array([-toward[1], toward[0]])
        corners = np.array([[x, y] for x in (g.low[0], g.high[0]) for y in (g.low[1], g.high[1])])
        depth, width = np.ptp(corners @ toward), np.ptp(corners @ across)
        return g.middle[:2] + toward * max(0.0, width - depth) / 2, toward, max(depth, width) / 2

    def _pitched_grasp(self, g: ObjectGeometry) -> tuple[Pose, Pose]:
        """At the middle of a lying object, the hand pitched down from the front, closing
        across the object's long side, its fingertips clear of the support."""
        pitch = np.deg2rad(self.config.pitched_grasp_deg)
        if g.axis is not None:
            along = g.axis
        else:
            along = np.array([1.0, 0.0]) if g.size[0] >= g.size[1] else np.array([0.0, 1.0])
        tips = self.config.fingertip_clearance + self.config.finger_reach * np.sin(pitch)  # tips below centre
        centre = np.r_[g.middle[:2], g.low[2] + max(g.size[2] / 2, tips)]
        grasp = pitched_grasp_pose(centre, self._toward(g), along, pitch)
        return self._come_in_along(grasp, "pitched grasp", g)

    def _top_down_grasp(self, g: ObjectGeometry) -> tuple[Pose, Pose]:
        """As high on the object as the arm allows, approached from as high as it allows."""
        if g.axis is not None:  # close across the object's long side
            closing = np.array([-g.axis[1], g.axis[0]])
        else:
            closing = np.array([1.0, 0.0]) if g.size[0] <= g.size[1] else np.array([0.0, 1.0])
        centre = np.r_[self._seen_centre(g)[0], g.centre[2]] if self._standing(g) else g.centre
        top = top_down_grasp_pose(centre, float(g.low[2]), float(g.high[2]), closing)
        lowest = float(g.low[2] + g.size[2] / 2)
        for drop in np.arange(0.0, max(0.0, float(top.position[2]) - lowest) + 1e-6, 0.02):
            grasp = self._above(top, -float(drop))
            if not self._reachable(grasp):
                continue
            for height in self.config.approach_heights:
                above = self._above(grasp, height)
                if self._reachable(above):
                    return grasp, above
        where = np.round(g.centre, 2).tolist()
        raise OutOfReachError(f"no top-down grasp of the object at {where} is within reach")

    def _within_reach(self, plan, support: str):
        """`plan()` (a grasp or release pose search), after standing off `support` again, each
        time a little further back, when what it needs is out of the arm's reach."""
        try:
            return plan()
        except SkillError as exc:
            error = exc
        for extra in self.config.reposition_steps:
            self._approach(support, extra)
            try:
                return plan()
            except SkillError as exc:
                error = exc
        raise error

    def _reach_and_close(self, item: str, support: str) -> None:
        """Reach the first grasp of `item` in `_grasp_order` that has a pose within reach and
        close the hand on it; a grasp with none counts as tried in vain."""
        order = self._grasp_order(item, support)
        for kind in order:
            try:
                self._grasp_with(item, support, kind)
                return
            except OutOfReachError as exc:
                self._failed_grasps[item].add(kind)
                unreachable = exc
        raise unreachable

    def _grasp_with(self, item: str, support: str, kind: str) -> None:
        """Reach the grasp of `kind` and close the hand. A hand blocked on the way in draws
        back and tries the same grasp once more after standing off the support again, level
        with the object (which may have been pushed). A grasp blocked twice or closed on
        nothing is not the first tried next time: the next best one is, from another side of
        the support (of the item, on the floor) where there is one; closed on nothing, the
        item is forgotten where it was believed to lie."""
        try:
            above = self._reach(item, support, kind)
        except DeviceLostError:  # a device is gone: nothing to retry
            raise
        except HardwareError:
            self._approach(support)
            try:
                with self._noting_blocked_side(item if type_of(support) == "floor" else support):
                    above = self._reach(item, support, kind)
            except DeviceLostError:  # a device is gone: nothing to retry
                raise
            except HardwareError as exc:
                self._failed_grasps[item].add(kind)
                raise SkillError(f"the hand was blocked reaching {item}: {exc}") from exc
        if not self.robot.arm.close_gripper().holding:
            self._failed_grasps[item].add(kind)
            self._retreat(above)
            self.world.forget(item)  # to be looked for again, not grasped at the same spot
            raise SkillError(f"the gripper closed on nothing at {item}")

    def _reach(self, item: str, support: str, kind: str) -> Pose:
        """Bring the open hand onto the grasp of `kind` of `item`; returns the pose it came in
        from. Blocked on the way, it draws back there before raising the hardware error."""
        grasp, above = self._within_reach(
            lambda: self._grasp_and_approach(self._geometry(item), kind), support)
        g = self._geometry(item)
        self.robot.arm.open_gripper()
        try:
            entry = self._entry(g, support, above, kind)
            # on the floor under furniture, a joint move to the entry swings the arm into the cover
            under = entry is not None and type_of(support) == "floor" and self._covered(g, support)
            if under and self._reachable_line(self._raised_grasp(), entry, turn=True):
                self._rise_arm()  # then down in front of the cover, turning the hand on the way
                self._slide_to(entry, turn=True)
                self._slide_to(above)
            elif entry is not None and self._reachable(entry):  # line up further out, then come in
                self._move_grasp_to(entry)
                self._slide_to(above)
            else:
                if entry is None:
                    self._rise_arm()  # reach from above the workspace, elbow up, not sweeping through it
                self._move_grasp_to(above)
            self._slide_to(grasp)
        except DeviceLostError:  # a device is gone: nothing to retry
            raise
        except HardwareError:
            self._retreat(above)
            raise
        return above

    def _retreat(self, pose: Pose) -> None:
        """Open the hand and draw it back to `pose`, as far as the arm gets."""
        self.robot.arm.open_gripper()
        try:
            self._slide_to(pose)
        except DeviceLostError:  # a device is gone: nothing to retry
            raise
        except HardwareError:
            self._lower_arm()

    def _lift(self, item: str, *rest: str) -> None:
        self._slide_to(self._above(self._current_grasp(), self.config.lift))

    def _lift_and_carry(self, item: str, support: str | None = None, *rest: str) -> None:
        """Lift the object clear of its support, draw it out (the base backs out from under a
        covering support: drawn in by the arm, the forearm would rise into the board above)
        and bring it up in front of the camera."""
        self._backing_off_if_blocked(
            lambda: self._slide_to(self._above(self._current_grasp(), self.config.lift_clearance)))
        g = self._geometry(item)
        cover = self._cover(g, support) if support is not None else None
        if cover is not None:
            heading = self.robot.base.odometry().yaw
            back = -np.array([np.cos(heading), np.sin(heading)])
            reach = float(np.max(np.abs(g.size[:2] / 2 * back)) * 2)  # the object's depth: far side clears
            self.navigator.back_off(_way_out(cover, g.middle[:2], back, self.config.entry_margin + reach))
            self._rise_arm()
            return
        self._backing_off_if_blocked(self._withdraw)
        self._rise_arm()

    def _withdraw(self) -> None:
        """Draw the lifted hand back towards the base, up to `withdraw`."""
        grasp = self._current_grasp()
        back = self._base_pose().position - grasp.position
        back[2] = 0.0
        distance = min(self.config.withdraw, max(0.0, float(np.linalg.norm(back)) - 0.3))
        if distance > 0:
            withdrawn = Pose(grasp.position + distance * back / np.linalg.norm(back), grasp.quaternion)
            if self._reachable(withdrawn):
                self._slide_to(withdrawn)

    def _release_pose(self, item: str, support: str) -> Pose:
        """Where the grasp centre lets go: on a surface, its point nearest the base, well on
        it, the object's bottom just above the top; in a container, the object's middle over
        the container's (`container_far_offset` beyond it), its long side turned along the
        container's and its bottom just above the rim (what is disposed of drops in whole, not
        onto the rim)."""
        target, carried = self._geometry(support), self._geometry(item)
        grasp = self._current_grasp()
        drop = float(grasp.position[2] - carried.low[2])  # grasp centre above the object's bottom
        if kind_of(support) != "container":
            inset = self.config.release_inset
            point = np.clip(self._base_pose().position[:2], target.low[:2] + inset, target.high[:2] - inset)
            return Pose([*point, target.high[2] + drop + self.config.release_clearance], grasp.quaternion)
        turn = Pose.from_xyz_rpy((0.0, 0.0, 0.0), (0.0, 0.0, _alignment(carried, target)))
        offset = turn.apply(grasp.position - carried.middle)  # from the object's middle, turned with it
        away = target.middle[:2] - self._base_pose().position[:2]
        away *= self.config.container_far_offset / max(1e-6, float(np.linalg.norm(away)))
        point = target.middle[:2] + away + offset[:2]
        top = target.low[2] + self.config.container_rim_height
        return Pose([*point, top + drop + self.config.release_clearance], (turn @ grasp).quaternion)

    def _hover_pose(self, item: str, support: str) -> Pose:
        """Above the release point, the object's bottom clear of the support's whole extent
        (a toolbox's open lid included); re-approaches the support when out of reach."""
        def plan() -> Pose:
            release = self._release_pose(item, support)
            clear = float(self._geometry(support).high[2] - self._geometry(item).low[2]
                          + self._current_grasp().position[2] - release.position[2])
            c = self.config
            hover = self._above(release, max(c.approach_height, clear + c.release_clearance))
            if not self._reachable_line(hover, release):
                raise SkillError(f"cannot reach over {support} with this grasp")
            return hover
        return self._within_reach(plan, support)

    def _hover_over(self, item: str, support: str) -> None:
        """Hold the object over where it is let go, first moving to another side of `support`
        when work from this one was blocked before (an open lid in the way)."""
        if self._side_of(support) in self._blocked_sides.get(support, ()):
            self._approach(support)
        with self._noting_blocked_side(support):
            self._face(self._release_pose(item, support).position[:2])  # it may lie to the side
            self._move_grasp_to(self._hover_pose(item, support))

    def _lower_and_release(self, item: str, support: str) -> None:
        """Lower the object straight down onto or into `support` (not swinging into it) and let
        go; blocked on the way down with the hand over a container's opening, or where the arm
        would swing round (through a toolbox's open lid), it lets go there: the object drops in.
        A release point moved or turned since the hover (a fuller view of what is held) is
        hovered over first: the hand turns above the support, not in it."""
        try:
            with self._noting_blocked_side(support):
                release = self._release_pose(item, support)
                if not self._held_over(release):
                    self._move_grasp_to(self._hover_pose(item, support))
                    release = self._release_pose(item, support)  # the base may have moved
                self._slide_to(release, self.config.slide_joint_jump)
        except DeviceLostError:  # a device is gone: nothing to retry
            raise
        except HardwareError:
            if kind_of(support) != "container" or not self._over_opening(support):
                raise
        self._release()
        self._slide_to(self._above(self._current_grasp(), self.config.approach_height))
        if kind_of(support) == "container":
            self._stand_back_to_look_inside(support)
            if self._interior_hidden(support):  # the lid stands here: work and look from another side
                self._blocked_sides.setdefault(support, set()).add(self._side_of(support))
                self._looked_from.pop(support, None)  # what is inside changed: every side is worth a look
                with contextlib.suppress(SkillError):  # what was let go is in; a view of it is recovery's
                    self.look_from_another_side(support)

    def _held_over(self, release: Pose) -> bool:
        """The hand is above `release`, turned as it is let go there (within `rehover_*`)."""
        grasp, c = self._current_grasp(), self.config
        aside = float(np.linalg.norm(grasp.position[:2] - release.position[:2]))
        return aside <= c.rehover_distance and np.degrees(grasp.distance_to(release)[1]) <= c.rehover_deg

    def _bottom(self, container: str) -> tuple[np.ndarray, np.ndarray]:
        """The (x, y) bounds of the container's bottom: `interior_inset` inside its extent."""
        g, inset = self._geometry(container), self.config.interior_inset
        return g.low[:2] + inset, g.high[:2] - inset

    def _over_opening(self, container: str) -> bool:
        """The grasp centre is over the container's bottom."""
        low, high = self._bottom(container)
        point = self._current_grasp().position[:2]
        return bool(np.all(point >= low) and np.all(point <= high))

    def _stand_back_to_look_inside(self, container: str) -> None:
        """Back off to `container_view_distance` and fold the empty arm out of the view, so that
        the camera sees the container's bottom (the hand above it hides it). The fold passes
        through the home pose; a fold that something blocks leaves the arm where it stopped (what
        was let go is already in)."""
        middle = self._geometry(container).middle[:2]
        here = self._base_pose().position[:2]
        back = self.config.container_view_distance - float(np.linalg.norm(middle - here))
        if back > 0:
            self.navigator.back_off(back)
        with contextlib.suppress(DeviceTimeoutError):
            self._lower_arm()
            self.robot.arm.move_joints(self.config.clear_view_joints)

    def _interior_hidden(self, container: str) -> bool:
        """From where the robot stands, too little of the container's bottom in view is seen."""
        g, c = self._geometry(container), self.config
        low, high = self._bottom(container)
        xs, ys = (np.linspace(low[i], high[i], c.interior_grid) for i in (0, 1))
        points = np.array([(x, y, g.low[2]) for x in xs for y in ys])
        with contextlib.suppress(DeviceTimeoutError):
            look_at(self.robot, points.mean(axis=0))
        frame = self.robot.camera.read()
        sight = [in_sight(frame, p, c.interior_border, c.interior_occlusion) for p in points]
        in_view = [seen for seen in sight if seen is not None]
        return bool(in_view) and sum(in_view) < c.interior_seen_fraction * len(in_view)

    @contextlib.contextmanager
    def _noting_blocked_side(self, name: str):
        """Remember the side of `name` the base stands at when an arm motion there is blocked."""
        try:
            yield
        except HardwareError:
            if self.world.geometry(name) is not None:
                self._blocked_sides.setdefault(name, set()).add(self._side_of(name))
            raise

    def _offer(self, item: str, person: str) -> None:
        """Hold the object out towards the person, at arm's length or short of their extent.
        The side of the person it is held out from is remembered: approached again (the person
        did not take it), the robot goes to another side."""
        offer = self._within_reach(lambda: self._offer_pose(person), person)
        self._offered_from.setdefault(person, set()).add(self._side_of(person))
        self._move_grasp_to(offer)

    def _offer_pose(self, person: str) -> Pose:
        g = self._geometry(person)
        self._face(g.middle[:2])
        base = self._base_pose().position[:2]
        toward = g.middle[:2] - base
        toward /= max(1e-6, float(np.linalg.norm(toward)))
        inside = np.clip(base + 5.0 * toward, g.low[:2], g.high[:2])  # where the ray meets the extent
        to_extent = float(np.linalg.norm(np.clip(base, g.low[:2], g.high[:2]) - base))
        to_extent = min(to_extent, float(np.linalg.norm(inside - base)))
        longest = min(self.config.handover_reach, max(0.0, to_extent - self.config.handover_clearance))
        grasp = self._current_grasp()
        for reach in np.arange(longest, 0.25, -0.05):  # as far out as the arm gets with this grasp
            point = base + toward * reach
            offer = Pose([point[0], point[1], self.config.handover_height], grasp.quaternion)
            if self._reachable(offer):
                return offer
        raise SkillError(f"cannot hold the object out towards {person} with this grasp")

    def _release(self, *args: str) -> None:
        """Open the hand; fingers that something stops short of fully open have still let go."""
        try:
            self.robot.arm.open_gripper()
        except DeviceTimeoutError:
            if self.robot.arm.gripper_state().holding:
                raise

    def _release_and_retract(self, *args: str) -> None:
        """Let go, then draw the hand back and down so the camera sees what it left behind."""
        self._release()
        grasp = self._current_grasp()
        back = Pose(grasp.position - self.config.retract * grasp.rotation[:, 2], grasp.quaternion)
        if self._reachable(back):
            self._slide_to(back)
        self._lower_arm()  # out of the camera's view (the carry pose holds the hand in front of it)
        self.navigator.back_off(self.config.handover_step_back)  # room to see the person whole

    def _open_lid(self, container: str) -> None:
        """Take the handle of the shut lid and swing the lid open round its hinge, as far as the
        arm reaches up to `lid.open_deg` (at least `lid.min_open_deg`). The handle is on one long
        side, the hinge along the other: standing at a long side, the hand feels for it about
        where the extent puts it at the near edge, then at the far one; failing both, it tries
        from the other long side."""
        c = self.config.lid
        for side in self._long_sides(container):
            self._stand_for_lid(container, side)
            self.world.perceive((container,))  # from near, the whole lid in view
            g, here, at = self._geometry(container), self._base_pose().position[:2], self._side_of(container)
            for far in (False, True):
                for lid in (shut_lid(g, here, c, far).shifted(offset) for offset in c.feel_offsets):
                    if self._take_handle(lid, 0.0):
                        self._swing_open(container, lid, at)
                        return
        raise SkillError(f"the hand found no lid handle on either long side of {container}")

    def _swing_open(self, container: str, lid: LidGeometry, side: tuple[int, float]) -> None:
        """Carry the held handle round the hinge as far as the arm reaches, up to `open_deg`.
        Short of `min_open_deg`, the hand lets go and the side is tried last next time."""
        c = self.config.lid
        reached = 0.0
        for angle in [*np.arange(c.step_deg, c.open_deg, c.step_deg), c.open_deg]:
            try:
                self._move_grasp_to(self._lid_grasp(lid, lid.handle_at(np.radians(angle))))
            except DeviceLostError:  # a device is gone: nothing to retry
                raise
            except HardwareError:
                break
            reached = float(angle)
        if reached < c.min_open_deg:
            self._let_go_of_lid(container)
            self._blocked_sides.setdefault(container, set()).add(side)
            raise SkillError(f"the lid of {container} opened only {reached:.0f} degrees: the arm reaches "
                             f"no further from here")
        self._lids[container] = OpenedLid(lid, reached, side)

    def _close_lid(self, container: str) -> None:
        """Take the handle of the lid this robot opened, from where it opened it (feeling for it
        about where it was let go), and swing the lid shut."""
        opened = self._lids.get(container)
        if opened is None:
            raise SkillError(f"where the lid of {container} hinges is not known: it was not opened here")
        self._stand_for_lid(container, opened.side)
        for angle in (opened.angle_deg + feel for feel in self.config.lid.feel_deg):
            if self._take_handle(opened.lid, angle):
                for point in opened.lid.arc(angle, 0.0, self.config.lid.step_deg)[1:]:
                    self._move_grasp_to(self._lid_grasp(opened.lid, point))
                return
        raise SkillError(f"the hand closed on nothing where the handle of {container}'s lid should be")

    def _long_sides(self, container: str) -> list[tuple[int, float]]:
        """The container's long sides (axis, sign): the one a lid was opened from before first,
        those where the arm got stuck last."""
        g = self._geometry(container)
        axis = int(np.argmin(g.size[:2]))
        opened = self._lids[container].side if container in self._lids else None
        stuck = self._blocked_sides.get(container, set())
        return sorted([(axis, -1.0), (axis, 1.0)], key=lambda side: (side in stuck, side != opened))

    def _stand_for_lid(self, container: str, side: tuple[int, float]) -> None:
        """Stand off `side` of the container, level with its middle, with room to swing the lid."""
        g = self._geometry(container)
        other = frozenset({(side[0], -side[1])})
        self.navigator.stand_off(g.low, g.high, None, self.config.lid.standoff, long_sides_only=True,
                                 avoid=other, obstacles=self.obstacles(container))

    def _take_handle(self, lid: LidGeometry, angle_deg: float) -> bool:
        """Close the open hand on the handle, coming down onto it from above; True when it
        holds. Closed on nothing, the hand opens and draws back up."""
        grasp = self._lid_grasp(lid, lid.handle_at(np.radians(angle_deg)))
        above = self._above(grasp, self.config.lid.approach_height)
        self.robot.arm.open_gripper()
        self._move_grasp_to(above)
        self._slide_to(grasp)
        if self.robot.arm.close_gripper().holding:
            return True
        self._retreat(above)
        return False

    def _lid_grasp(self, lid: LidGeometry, point: np.ndarray) -> Pose:
        """A vertical hand on the handle at `point`, closing across it."""
        half = self.config.lid.handle_height / 2
        return top_down_grasp_pose(point, float(point[2]) - half, float(point[2]) + half, lid.toward[:2])

    def _let_go_of_lid(self, container: str) -> None:
        """Let go of the handle, draw the hand up and stand back to see the container whole."""
        self.robot.arm.open_gripper()
        up = self._above(self._current_grasp(), self.config.lid.approach_height)
        if self._reachable(up):
            self._slide_to(up)
        self._stand_back_to_look_inside(container)


def _posture_change(q: np.ndarray, now: np.ndarray) -> float:
    """How far (rad) the shoulder's and elbow's joints, which place the wrist, turn from `now` to `q`."""
    return float(np.max(np.abs(np.asarray(q)[:3] - np.asarray(now)[:3])))


def _alignment(item: ObjectGeometry, container: ObjectGeometry) -> float:
    """The turn about the vertical (rad, within a quarter turn) that lays the item's long
    axis along the longer side of the container's extent (0 without an axis)."""
    if item.axis is None:
        return 0.0
    along_x = container.size[0] >= container.size[1]
    turn = (0.0 if along_x else np.pi / 2) - float(np.arctan2(item.axis[1], item.axis[0]))
    return float((turn + np.pi / 2) % np.pi - np.pi / 2)


def _within_footprint(point: np.ndarray, extent: ObjectGeometry) -> bool:
    """`point` lies over the extent's footprint (its x, y within the extent's)."""
    return bool(np.all(point[:2] >= extent.low[:2]) and np.all(point[:2] <= extent.high[:2]))


def _way_out(extent: ObjectGeometry, point: np.ndarray, direction: np.ndarray, margin: float) -> float:
    """How far from `point` along the horizontal unit `direction` the extent, grown by
    `margin`, ends (0 when the point lies outside it already)."""
    low, high = extent.low[:2] - margin, extent.high[:2] + margin
    exits = [((high if d > 0 else low)[k] - point[k]) / d for k, d in enumerate(direction) if abs(d) > 1e-6]
    return max(0.0, min(exits)) if exits else 0.0
