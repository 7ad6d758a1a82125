"""The monitor's world model: what perception has seen, kept between views.

Each `perceive()` points the camera at the objects it is asked to attend to, runs the
perception pipeline on a batch of frames, and updates a memory of located objects: an object
seen again is moved to where it is now; an object that should be in view (its remembered
middle projects into the picture and nothing nearer hides it) but is not detected is
forgotten; what the robot holds moves with its hand. The atoms of L are then evaluated over
the memory and named as in the PDDL domain.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, field, replace

import numpy as np

from vigil.config import check
from vigil.hal import Robot
from vigil.hal.errors import DeviceTimeoutError
from vigil.hal.language import FLOOR, PERSON, ROBOT, TOOLBOX, kind_of, type_of
from vigil.hal.motions import look_at
from vigil.hal.types import Frame, Odometry
from vigil.perception.floor_plan import FloorPlanConfig, fit_correction, wall_points
from vigil.perception.localisation import (
    ObjectGeometry,
    below_horizon_deg,
    has_depth,
    in_sight,
    shows_surface_in,
)
from vigil.perception.pipeline import PerceivedObject, PerceivedScene, Perception
from vigil.perception.relations import RelationScene, SceneObject, Viewpoint, gap
from vigil.perception.state import perceived_state

from .association import STILL_KINDS, AssociationConfig, associate
from .planner import Atom

# predicates of L (perception's names) -> PDDL predicates; the robot is the agent of unary ones
BINARY_NAMES = {"On": "on", "Inside": "inside", "InFront": "in_front", "Behind": "behind",
                "Left": "left_of", "Right": "right_of", "Under": "under"}
RESTS = {("item", "surface"), ("item", "container")}  # what On and Inside relate in the domain
UNARY_NAMES = {"Holding": "holding", "Free": "free", "Clear": "clear", "Empty": "empty"}


@dataclass(frozen=True)
class WorldModelConfig:
    batch_frames: int = 10  # frames per perception decision (the paper's batch)
    # m; a toolbox extent taller than this has its lid up: halfway between shut (0.2 m, the lid and
    # its handle) and open as the skill leaves it (0.44 m); depth noise at 3-5 m spreads a shut
    # toolbox's extent over 0.22 m
    lid_open_height: float = 0.3
    lid_view_height: float = 0.35  # m above the toolbox's bottom that must be in view to see its lid shut
    lid_view_bottom: float = 0.1  # m; a toolbox extent starting higher is a view of its top part only
    floor_inference_height: float = 0.3  # m; a free object lower than this lies on the floor
    at_hand_distance: float = 0.05  # m from the grasp point (or the held extent) to a view at the hand
    # m from the grasp point to the extent of an item the hand feels, at most: the hand hides the
    # part it holds, and a view of a long object held off its middle shows its far end only
    felt_distance: float = 0.2
    merge_margin: float = 0.3  # m; views of still furniture this close together are parts of one extent
    # kinds a near view often shows a part of (a person's legs, not the arm held out; an item on
    # the floor by the base, its near end hidden by the base's own front): a view of them cut by
    # the frame's border or with the known extent's near side hidden, and inside the known extent
    # (within `part_margin`), keeps that extent grown by the view; any other view replaces it
    partial_view_kinds: tuple[str, ...] = ("person", "item")
    part_margin: float = 0.05  # m
    # kinds that move only as a whole (a person walks off): a view of one that does not meet its
    # known extent while the depth still ends on a surface inside that extent is not of it (the
    # wall beside a person, a stray box), and the known extent stays
    whole_moving_kinds: tuple[str, ...] = ("person",)
    whole_min_width: float = 0.05  # m; a known extent thinner across (a mask on a wall) is not kept so
    # kinds that stay where they are but change shape (a toolbox's lid): a view of them inside the
    # known extent (within `part_margin`) whose footprint covers less than `part_cover` of the
    # known one shows a part (the held object hides the rest) and keeps that extent
    fixed_kinds: tuple[str, ...] = ("container",)
    part_cover: float = 0.6
    # a view of a fixed kind from beyond `far_view_range` (m) and this many times farther than the
    # view its known extent came from keeps that extent (a learned mask bleeds with range and
    # loses a thin lid); a near view replaces an extent seen from that far even when it looks a
    # part. None: every view counts as near (masks that hold at any range, or the lid shut while
    # the robot was away would never be seen)
    far_view_ratio: float = 1.5
    far_view_range: float | None = None
    # m the base may move and keep a CloseTo it perceived, while what it is close to is still seen
    # where it was then: a view of another part (the person's torso without the arm held out, the
    # far end of a tool by the base) changes the extent, not how near the robot stands
    close_hold_distance: float = 0.05
    person_holding_distance: float = 0.45  # m from the person's seen extent (their arm's reach) to
    # an object in mid-air, resting on nothing and not in the robot's hand, for Holding
    forget_unseen: bool = True
    # degrees below the camera's horizon beyond which the detector is not trusted to see an object
    # (the learned one misses items on the floor seen from above): one remembered that steeply
    # below is not forgotten for being unseen
    max_detection_depression_deg: float = 90.0
    visible_margin: int = 10  # pixels from the border within which an object counts as in view
    occlusion_margin: float = 0.15  # m nearer than an object at which a surface hides it
    max_blind_views: int = 5  # batches in a row without any depth (camera blocked) before that is an error
    association: AssociationConfig = field(default_factory=AssociationConfig)  # views -> remembered objects
    # the room's walls; with some, each batch re-localises the base against them (odometry drifts)
    floor_plan: FloorPlanConfig = field(default_factory=FloorPlanConfig)

    def __post_init__(self) -> None:
        check(self.batch_frames >= 1, f"batch_frames: {self.batch_frames} must be >= 1")
        check(self.far_view_ratio >= 1.0, f"far_view_ratio: {self.far_view_ratio} must be >= 1")
        check(self.far_view_range is None or self.far_view_range >= 0.0,
              f"far_view_range: {self.far_view_range} m must be >= 0, or null for none")
        check(0 < self.max_detection_depression_deg <= 90,
              f"max_detection_depression_deg: {self.max_detection_depression_deg} must be in (0, 90]")


@dataclass
class View:
    """The last batch: its final frame and what perception made of it (for reports)."""

    frame: Frame
    scene: PerceivedScene
    forgotten: list[str] = field(default_factory=list)


def _distance(point: np.ndarray, g: ObjectGeometry) -> float:
    """From `point` to the nearest point of the extent `g` (0 inside it)."""
    return float(np.linalg.norm(point - np.clip(point, g.low, g.high)))


class PerceivedWorld:
    def __init__(self, robot: Robot, perception: Perception, config: WorldModelConfig | None = None,
                 expected: frozenset[str] = frozenset()) -> None:
        """`expected`: the instances the task names, which a weaker view may start (association)."""
        self.robot, self.perception = robot, perception
        self.config = config or WorldModelConfig()
        self.expected = expected
        self.memory: dict[str, ObjectGeometry] = {}
        self.last_view: View | None = None
        self._held: tuple[str, np.ndarray] | None = None  # name, grasp point when last seen held
        self._floor_spot: ObjectGeometry | None = None  # where the held item lay when taken off the floor
        # object -> (base position, its extent) when the robot was last perceived close to it
        self._close_from: dict[str, tuple[np.ndarray, ObjectGeometry]] = {}
        self._slipped: dict[str, np.ndarray] = {}  # item -> where the hand was when it was found slipped
        self._seen_from: dict[str, float] = {}  # fixed object -> range (m) of the view its extent came from
        self._lid_open = False  # what was last seen of the toolbox's lid
        self._blind_views = 0  # batches in a row without any depth

    # -- what the skills ask -----------------------------------------------------------------
    def geometry(self, name: str) -> ObjectGeometry | None:
        self._follow_hand()
        return self.memory.get(name)

    def took(self, name: str) -> None:
        """The hand closed on `name` (the grasp skill): the item it holds from now, moving with
        the hand, whatever a view at the hand labels it, until the hand opens. Taken off the
        floor, the robot stays CloseTo the floor while it stands by the spot, hand closed."""
        self._held = (name, self._gripper_point())
        lay = self.memory.get(name)
        on_floor = lay is not None and lay.low[2] < self.config.floor_inference_height
        self._floor_spot = lay if on_floor else None

    def forget(self, name: str) -> None:
        """Drop `name` from the memory (the hand closed where it was believed to be)."""
        self.memory.pop(name, None)

    def known(self) -> dict[str, ObjectGeometry]:
        self._follow_hand()
        return dict(self.memory)

    def slipped_from_hand(self, name: str) -> np.ndarray | None:
        """Where the hand was (world frame) when `name` was found slipped from it, while `name`
        has not been seen again; None when it did not slip."""
        return None if name in self.memory else self._slipped.get(name)

    # -- what the monitor asks -----------------------------------------------------------------
    def perceive(self, attend: tuple[str, ...] = ()) -> frozenset[Atom]:
        """Look at `attend` (object names, ROBOT for the hand), perceive a batch, update the
        memory and return the atoms of L that hold over it."""
        self._follow_hand()
        self._look(attend)
        frames = [self.robot.camera.read() for _ in range(self.config.batch_frames)]
        sighted = [f for f in frames if has_depth(f)]
        if not sighted:
            return self._blind_view(frames[-1], self._gripper_point())
        self._blind_views = 0
        sighted = self._relocalise(sighted)
        gripper = self._gripper_point()
        scene = self.perception.perceive(sighted, gripper)
        aliases = {n: o.same_as for n, o in scene.scene.objects.items()}
        names = associate(scene.objects, self.memory, self.config.association, self.expected, aliases)
        scene = replace(scene, objects=[replace(o, name=names[o.name]) for o in scene.objects
                                        if o.name in names])
        known = set(self.memory)
        forgotten = self._update(scene, sighted[-1], gripper)
        taken = self._take_forgotten_names({n for n in names.values() if n not in known}, forgotten)
        moved = self._take_missing_task_names()
        renamed = {o: moved.get(n, n) for o, n in taken.items()} | moved
        gone = [n for n in forgotten if n not in {*taken.values(), *moved.values()}]
        scene = replace(scene, objects=[replace(o, name=renamed.get(o.name, o.name)) for o in scene.objects])
        self.last_view = View(sighted[-1], scene, gone)
        return self.atoms(sighted[-1], gripper)

    def sees(self, name: str) -> bool:
        """Perceive a batch where the camera points now; whether it saw `name` (as the memory
        names what it sees)."""
        self.perceive()
        return any(o.name == name for o in self.last_view.scene.objects)

    def _blind_view(self, frame: Frame, gripper: np.ndarray) -> frozenset[Atom]:
        """A batch without depth anywhere (the camera against something nearer than its range):
        nothing is seen and nothing forgotten; many in a row mean a camera that gives no depth."""
        self._blind_views += 1
        if self._blind_views >= self.config.max_blind_views:
            raise ValueError(f"the camera gave no depth in {self._blind_views} views in a row: the world "
                             "model needs an RGB-D camera (check serial.camera.source, or what blocks "
                             "the view)")
        self.last_view = View(frame, self.perception.relate([], frame, gripper))
        return self.atoms(frame, gripper, sighted=False)

    def atoms(self, frame: Frame, gripper: np.ndarray, sighted: bool = True) -> frozenset[Atom]:
        """The atoms of L over the memory; `sighted`: the frame has depth, so it may show the lid shut."""
        hand = self.robot.arm.gripper_state()
        feels = hand.holding
        objects = {n: SceneObject(n, type_of(n), g) for n, g in self.memory.items()}
        # an open or empty hand holds nothing, whatever it is near (nor keeps anything from being Free)
        scene = RelationScene(objects, Viewpoint.from_camera(frame.pose), gripper if feels else None)
        state = perceived_state(scene, self.perception.relations)
        atoms: set[Atom] = {("found", ROBOT, n) for n in [*self.memory, FLOOR]}  # the floor is always there
        for (predicate, args), _ in state.atoms.items():
            if predicate in ("On", "Inside") and (kind_of(args[0]), kind_of(args[1])) not in RESTS:
                continue  # the domain's On and Inside relate things to supports
            if predicate in BINARY_NAMES:
                atoms.add((BINARY_NAMES[predicate], *args))
            elif predicate in UNARY_NAMES:
                atoms.add((UNARY_NAMES[predicate], ROBOT, *args))
        if feels:
            atoms = self._holding_one(atoms, gripper)
        held_by_robot = {a[2] for a in atoms if a[0] == "holding"}
        atoms |= self._on_floor_by_elimination(held_by_robot, atoms)
        atoms |= self._person_holding(held_by_robot, atoms)
        atoms |= {a for a in self._robot_close_to(atoms) if a[2] not in held_by_robot}  # in hand, not near
        if sighted:
            self._see_lid(frame)
        if self._lid_open:
            atoms.add(("lid_open", TOOLBOX))
        if held_by_robot:
            self._held = (next(iter(held_by_robot)), gripper.copy())
        elif not feels:
            atoms = self._forget_slipped(atoms, gripper, hand.closed)
            self._held = self._floor_spot = None
        return frozenset(atoms)

    def relocalise(self) -> None:
        """Correct the base's pose by the walls in view now, between batches (after a search's
        moves); nothing without a floor plan."""
        if self.config.floor_plan.walls:
            self._relocalise([self.robot.camera.read()])

    # -- helpers -----------------------------------------------------------------------------------
    def _relocalise(self, frames: list[Frame]) -> list[Frame]:
        """Correct the base's pose by the walls the last frame shows, and the frames' poses with
        it; the frames as they were when the walls give no trusted correction."""
        plan = self.config.floor_plan
        if not plan.walls:
            return frames
        o = self.robot.base.odometry()
        fix = fit_correction(wall_points(frames[-1], plan), np.array([o.x, o.y]), plan)
        if fix is None:
            return frames
        self.robot.base.relocalise(o.x + fix.shift[0], o.y + fix.shift[1], o.yaw + fix.turn)
        return [replace(f, pose=fix.apply(f.pose)) for f in frames]

    def _gripper_point(self) -> np.ndarray:
        base = self.robot.base.odometry().pose()
        return (base @ self.robot.arm.end_effector_pose()).position

    def _look(self, attend: tuple[str, ...]) -> None:
        points = [self._gripper_point() if n == ROBOT else self.memory[n].middle
                  for n in attend if n == ROBOT or n in self.memory]
        if points:
            with contextlib.suppress(DeviceTimeoutError):  # a blocked head looks from where it is
                look_at(self.robot, np.mean(points, axis=0))

    def _held_name(self) -> str | None:
        """The item last seen held, while the hand still feels something."""
        if self._held is None or not self.robot.arm.gripper_state().holding:
            return None
        return self._held[0]

    def _follow_hand(self) -> None:
        """Move the remembered extent of what the hand holds by the hand's motion since."""
        name = self._held_name()
        if name is None or name not in self.memory:
            return
        then = self._held[1]
        now = self._gripper_point()
        self.memory[name] = self.memory[name].shifted(now - then)
        self._held = (name, now)

    def _update(self, scene: PerceivedScene, frame: Frame, gripper: np.ndarray) -> list[str]:
        """Merge what was seen into the memory; forget what should have been seen and was not.
        What the hand holds is neither moved away from the hand nor forgotten: views of it are
        partial and often occluded by the hand, while the hand feels it."""
        held = self._held_name()
        held_extent = self.memory.get(held) if held is not None else None
        margin = self.config.at_hand_distance
        seen = set()
        for obj in scene.objects:
            in_hand = _distance(gripper, obj.geometry) <= margin
            if obj.name == held and not in_hand:
                continue
            # a box of another class over what the hand holds (a "toolbox" over its end); a view
            # of a fixed kind reaching the hand but larger than what it holds is of that (the
            # toolbox below the hand that holds the tool over it)
            below_held = (kind_of(obj.name) in self.config.fixed_kinds and held_extent is not None
                          and obj.geometry.largest_side > held_extent.largest_side + margin)
            over_held = in_hand and not below_held
            on_held = held_extent is not None and held_extent.contains(obj.geometry, margin)
            if held is not None and obj.name != held and (over_held or on_held):
                continue
            seen.add(obj.name)
            self.memory[obj.name] = self._remembered(self.memory.get(obj.name), obj, frame)
        forgotten = []
        if self.config.forget_unseen:
            unseen = [n for n in self.memory if n not in seen and n != held]
            forgotten = [n for n in unseen if self._expects_to_see(self.memory[n].middle, frame)]
            for name in forgotten:
                del self.memory[name]
        return forgotten

    def _take_forgotten_names(self, started: set[str], forgotten: list[str]) -> dict[str, str]:
        """A view that started a new instance takes the name of one of its class forgotten in the
        same batch (not where it was remembered, so it is the one seen elsewhere: the person
        walked, or the first view of it was wrong); returns new name -> the name it took. By
        name, perception's names are the memory's and nothing is renamed."""
        renamed: dict[str, str] = {}
        if self.config.association.mode == "name":
            return renamed
        for name in sorted(started):
            lost = next((n for n in forgotten if type_of(n) == type_of(name) and n not in renamed.values()),
                        None)
            if lost is not None and name in self.memory:
                self._rename(name, lost)
                renamed[name] = lost
        return renamed

    def _take_missing_task_names(self) -> dict[str, str]:
        """An instance the task names that the memory lost is the remembered instance of its
        class the task does not name, while there is one (the lowest numbered): a view started
        it elsewhere before the named one was forgotten (the person walked, the first view was
        off). Returns old name -> the name it took."""
        renamed: dict[str, str] = {}
        if self.config.association.mode == "name":
            return renamed
        for name in sorted(self.expected - set(self.memory)):
            other = next((n for n in sorted(self.memory) if type_of(n) == type_of(name)
                          and n not in self.expected), None)
            if other is not None:
                self._rename(other, name)
                renamed[other] = name
        return renamed

    def _rename(self, old: str, new: str) -> None:
        """The instance remembered as `old` is `new` from now, in the hand too."""
        self.memory[new] = self.memory.pop(old)
        if old in self._seen_from:
            self._seen_from[new] = self._seen_from.pop(old)
        if self._held is not None and self._held[0] == old:
            self._held = (new, self._held[1])

    def _see_lid(self, frame: Frame) -> None:
        """An open lid shows as a tall toolbox. A short one means a shut lid only when it reaches
        down to the floor and the line of sight reaches the place above it where an open lid
        would stand: a view of part of the toolbox (its top behind the hand), or one blocked by
        the hand, leaves the belief as it was."""
        toolbox, c = self.memory.get(TOOLBOX), self.config
        if toolbox is None:
            return
        if toolbox.size[2] > c.lid_open_height:
            self._lid_open = True
        elif toolbox.low[2] <= c.lid_view_bottom and self._should_see(
                np.r_[toolbox.middle[:2], toolbox.low[2] + c.lid_view_height], frame):
            self._lid_open = False

    def _remembered(self, known: ObjectGeometry | None, seen: PerceivedObject,
                    frame: Frame) -> ObjectGeometry:
        """The extent kept after a view: a person seen elsewhere while the depth still shows
        something where they were stays there; still furniture adds each view near it to its
        extent; so does a partly seen thing a view of a part of it, cut by the frame's border or
        with the known extent's near side out of sight (the held object hides a person's reaching
        arm); a fixed one keeps the extent of its nearest view (`_remembered_fixed`); anything
        else is where it is seen now."""
        kind, c = kind_of(seen.name), self.config
        if kind in c.fixed_kinds:
            return self._remembered_fixed(known, seen, frame)
        if known is None:
            return seen.geometry
        if (kind in c.whole_moving_kinds and min(known.size[:2]) >= c.whole_min_width
                and not known.overlaps(seen.geometry, c.part_margin)
                and shows_surface_in(frame, known, c.visible_margin, c.part_margin)):
            return known
        if kind in STILL_KINDS and known.overlaps(seen.geometry, c.merge_margin):
            return known.merged(seen.geometry)
        if (kind in c.partial_view_kinds and known.overlaps(seen.geometry, c.part_margin)
                and (_cut_by_border(seen.mask, c.visible_margin)
                     or not self._should_see(_near_side(known, frame), frame))):
            return known.merged(seen.geometry)
        return seen.geometry

    def _remembered_fixed(self, known: ObjectGeometry | None, seen: PerceivedObject,
                          frame: Frame) -> ObjectGeometry:
        """A fixed object's extent after a view of it: a far view (beyond `far_view_range` and
        `far_view_ratio` times the range the known extent was seen from) over it keeps it; so
        does one inside it that covers less than `part_cover` of its footprint (the held object
        hides the rest), unless the known extent was seen from afar and this view is a near one;
        any other replaces it."""
        c, g = self.config, seen.geometry
        seen_from = float(np.linalg.norm(g.centre - frame.pose.position))
        known_from = self._seen_from.get(seen.name)
        if known is not None and known.overlaps(g, c.part_margin):
            if known_from is not None and self._farther(seen_from, known_from):
                return known
            from_afar = known_from is not None and self._farther(known_from, seen_from)
            if (not from_afar and known.contains(g, c.part_margin)
                    and g.footprint_area < c.part_cover * known.footprint_area):
                return known
        self._seen_from[seen.name] = seen_from
        return g

    def _farther(self, a: float, b: float) -> bool:
        """A view from `a` m is a far one beside one from `b` m (`far_view_range`, `far_view_ratio`)."""
        c = self.config
        return c.far_view_range is not None and a > max(c.far_view_range, c.far_view_ratio * b)

    def _should_see(self, point: np.ndarray, frame: Frame) -> bool:
        """`point` lies in view and nothing nearer hides it."""
        return in_sight(frame, point, self.config.visible_margin, self.config.occlusion_margin) is True

    def _expects_to_see(self, point: np.ndarray, frame: Frame) -> bool:
        """`point` should be seen and lies no steeper below the camera's horizon than the
        detector sees objects from."""
        steep = below_horizon_deg(frame, point) > self.config.max_detection_depression_deg
        return not steep and self._should_see(point, frame)

    def _holding_one(self, atoms: set[Atom], gripper: np.ndarray) -> set[Atom]:
        """The hand that feels something holds one item: the one it took or was last seen
        holding, while remembered; else, of those perceived at it (or the nearest it may
        feel), the task's item, else the nearest."""
        held = self._held_name()
        if held not in self.memory:
            at_hand = [a[2] for a in atoms if a[0] == "holding" and a[1] == ROBOT] or self._at_hand(gripper)
            if not at_hand:
                return atoms
            held = min(at_hand, key=lambda n: (n not in self.expected, _distance(gripper, self.memory[n])))
        return {a for a in atoms if not (a[0] == "holding" and a[1] == ROBOT)} | {("holding", ROBOT, held)}

    def _at_hand(self, gripper: np.ndarray) -> list[str]:
        """The item whose extent comes nearest the grasp point, within `felt_distance` (a long
        object's centre may lie far from where it is held)."""
        near = sorted((_distance(gripper, g), n) for n, g in self.memory.items() if kind_of(n) == "item")
        return [n for d, n in near[:1] if d <= self.config.felt_distance]

    def _forget_slipped(self, atoms: set[Atom], gripper: np.ndarray, closed: bool) -> set[Atom]:
        """The item last seen held, now out of the empty hand and believed where it was held,
        slipped on the way when the hand is still `closed`, or when that place is in mid-air
        (resting on nothing, held by no one; the hand let go of it) and the last batch did not
        see it there: it is forgotten, so that it is searched for (first below the hand,
        `gripper`), and the atoms about it go. Slipped from a closed hand, what it seems to rest
        on or be held by (the person beside it) is only where the hand held it."""
        name = None if self._held is None else self._held[0]
        supported = _resting(atoms) | {a[2] for a in atoms if a[0] == "holding"}
        seen = self.last_view is not None and any(o.name == name for o in self.last_view.scene.objects)
        if name is None or name not in self.memory or (not closed and (name in supported or seen)):
            return atoms
        del self.memory[name]
        self._slipped[name] = gripper.copy()
        if self.last_view is not None:
            self.last_view.forgotten.append(name)
        return {a for a in atoms if name not in a[1:]}

    def _on_floor_by_elimination(self, held_by_robot: set[str], atoms: set[Atom]) -> set[Atom]:
        """An object low in the room that rests on nothing perceived lies on the floor (its
        bottom is often out of view when it lies near the base)."""
        resting = _resting(atoms) | held_by_robot
        return {("on", n, FLOOR) for n, g in self.memory.items()
                if kind_of(n) == "item" and n not in resting
                and g.low[2] < self.config.floor_inference_height}

    def _person_holding(self, held_by_robot: set[str], atoms: set[Atom]) -> set[Atom]:
        """The person holds an item off the floor, resting on nothing, within their reach, but
        for those the robot holds (one that slipped from a closed hand, `_forget_slipped` drops)."""
        person = self.memory.get(PERSON)
        if person is None:
            return set()
        resting = _resting(atoms)
        return {("holding", PERSON, n) for n, g in self.memory.items()
                if kind_of(n) == "item" and n not in held_by_robot | resting
                and g.low[2] >= self.config.floor_inference_height
                and gap(g, person) <= self.config.person_holding_distance}

    def _robot_close_to(self, atoms: set[Atom]) -> set[Atom]:
        """CloseTo for the robot, by perception's CloseTo threshold: the column over the base's
        footprint against the column over each remembered extent's (heights left out: the base
        stands below a table top it is close to)."""
        o = self.robot.base.odometry()
        c, s = np.cos(o.yaw), np.sin(o.yaw)
        hx, hy = self.robot.base.config.half_size
        corners = np.array([[o.x + c * dx - s * dy, o.y + s * dx + c * dy]
                            for dx in (-hx, hx) for dy in (-hy, hy)])
        footprint = ObjectGeometry(np.array([o.x, o.y, 0.2]), np.r_[corners.min(axis=0), 0.0],
                                   np.r_[corners.max(axis=0), 0.4])

        def near(g: ObjectGeometry) -> bool:
            flat = replace(g, low=np.r_[g.low[:2], 0.0], high=np.r_[g.high[:2], 0.4])
            return self.perception.relations.close(footprint, flat)

        close = {("close_to", ROBOT, name) for name, g in self.memory.items()
                 if kind_of(name) != "robot" and (near(g) or self._still_close(name, g, o))}
        here = np.array([o.x, o.y])
        self._close_from = {a[2]: self._close_from.get(a[2]) or (here, self.memory[a[2]]) for a in close}
        on_floor = {a[1] for a in atoms if a[0] == "on" and a[2] == FLOOR}
        if (any(("close_to", ROBOT, n) in close for n in on_floor)
                or (self._floor_spot is not None and near(self._floor_spot))):
            close.add(("close_to", ROBOT, FLOOR))
        return close

    def _still_close(self, name: str, g: ObjectGeometry, odometry: Odometry) -> bool:
        """The robot was close to `name` and has not moved since by more than
        `close_hold_distance`, and `name` is seen where it was then (its extent meets that one)."""
        since = self._close_from.get(name)
        if since is None:
            return False
        moved = float(np.hypot(odometry.x - since[0][0], odometry.y - since[0][1]))
        return moved <= self.config.close_hold_distance and g.overlaps(since[1])


def _resting(atoms: set[Atom]) -> set[str]:
    """What rests on or inside something, by the atoms."""
    return {a[1] for a in atoms if a[0] in ("on", "inside")}


def _near_side(g: ObjectGeometry, frame: Frame) -> np.ndarray:
    """The point of the extent nearest the camera in the floor plane, at the extent's mid-height."""
    return np.r_[np.clip(frame.pose.position[:2], g.low[:2], g.high[:2]), g.middle[2]]


def _cut_by_border(mask: np.ndarray, margin: int) -> bool:
    """The mask has pixels fewer than `margin` pixels from the image's border."""
    h, w = mask.shape
    inner = np.zeros_like(mask)
    inner[margin:h - margin, margin:w - margin] = True
    return bool((mask & ~inner).any())
