"""The HAL skills carry out a collect task's actions in simulation, given where things are."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vigil.hal import load_robot_config, make_robot
from vigil.hal.errors import DeviceTimeoutError
from vigil.hal.geometry import Pose, wrap_angle
from vigil.hal.language import FLOOR, ROBOT
from vigil.hal.motions import look_at
from vigil.hal.sim.ground_truth import ground_truth
from vigil.hal.sim.objects import TOOLBOX_HANDLE, TOOLBOX_LID_HALF
from vigil.hal.sim.staging import seed_with
from vigil.monitor.loop import SkillError
from vigil.monitor.planner import Step
from vigil.monitor.skills import HalSkills, OutOfReachError
from vigil.perception.localisation import ObjectGeometry


class GroundTruthGeometry:
    """A world model that knows every object's extent exactly, a toolbox's open lid included
    (stands in for perception)."""

    def __init__(self, world) -> None:
        self.world = world
        self.forgotten: list[str] = []  # what the skills asked to forget (the truth stays known)

    def forget(self, name: str) -> None:
        self.forgotten.append(name)

    def took(self, name: str) -> None:
        pass  # the truth knows what the hand holds

    def perceive(self, attend: tuple[str, ...] = ()) -> frozenset:
        return frozenset()  # the truth needs no second look

    def known(self) -> dict[str, ObjectGeometry]:
        return {name: self.geometry(name) for name in self.world.layout.active_names}

    def geometry(self, name: str) -> ObjectGeometry | None:
        if name == FLOOR:
            return None  # the floor has no extent, as in the monitor's world model
        obj = self.world.get(name)
        low, high = obj.spec.bounds()
        corners = np.array(
            [[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])]
        )
        points = obj.pose.apply(corners)
        if obj.lid is not None:  # the shut lid and its handle on top; open, it turns up about its hinge
            shut = 2 * (TOOLBOX_LID_HALF[2] + TOOLBOX_HANDLE.size[2])
            lid_top = points[:, 2].max() + max(shut, 2 * TOOLBOX_LID_HALF[1] * np.sin(self.world.lid_angle()))
            points = np.vstack([points, [*points[0, :2], lid_top]])
        level = [i for i in range(3) if abs(obj.pose.rotation[2, i]) < 0.7]  # axes lying level
        long_side = obj.pose.rotation[:, max(level, key=lambda i: (high - low)[i])]
        axis = np.r_[long_side[:2], 0.0] / np.linalg.norm(long_side[:2])
        return ObjectGeometry(points.mean(axis=0), points.min(axis=0), points.max(axis=0), axis)


def _step(name: str, *args: str) -> Step:
    return Step((name, ROBOT, *args), frozenset(), frozenset(), frozenset(), frozenset())


CUP_WORLD = {"sim.seed": 11, "sim.layout.require": ["cup"]}


def _skills(robot, world=None) -> HalSkills:
    skills = HalSkills(robot, world or GroundTruthGeometry(robot.world))
    skills.focus = "cup_0"
    return skills


@pytest.fixture
def cup_world():
    """A robot of its own in a world with a cup, for a test that moves it."""
    robot = make_robot(load_robot_config("backend/sim", CUP_WORLD)).connect()
    yield robot
    robot.close()


@pytest.fixture(scope="module")
def shared_cup_world():
    """One robot for all the tests on `still_cup_world`: building one takes seconds."""
    robot = make_robot(load_robot_config("backend/sim", CUP_WORLD)).connect()
    yield robot
    robot.close()


@pytest.fixture
def still_cup_world(shared_cup_world):
    """The world with a cup shared by the tests that stub out every motion (to keep the suite
    fast); no simulated time passes in them, so none sees another's robot moved."""
    start = shared_cup_world.world.time
    yield shared_cup_world
    assert shared_cup_world.world.time == start, "a test on the shared robot moved it"


def test_collect_actions_hand_the_cup_to_the_person(cup_world):
    robot, skills = cup_world, _skills(cup_world)
    support = next(p.support for p in robot.world.layout.movables if p.name == "cup_0")
    for name, *args in [
        ("approach", support),
        ("open_hand",),
        ("grasp_start", "cup_0", support),
        ("grasp_end", "cup_0", support),
    ]:
        skills.execute(_step(name, *args))
    assert ("holding", "robot", "cup_0") in ground_truth(robot.world).relations
    assert ("hand_free", ROBOT) not in skills.robot_state()
    for name, *args in [
        ("rise_arm",),
        ("leave", support),
        ("approach", "person_0"),
        ("hand_over_start", "cup_0", "person_0"),
        ("hand_over_end", "cup_0", "person_0"),
    ]:
        skills.execute(_step(name, *args))
    assert ("holding", "person_0", "cup_0") in ground_truth(robot.world).relations
    assert ("hand_free", ROBOT) in skills.robot_state()


def test_actions_without_a_skill_or_a_location_fail_clearly(still_cup_world):
    skills = _skills(still_cup_world)
    with pytest.raises(SkillError, match="no skill carries out 'spin_start'"):
        skills.execute(_step("spin_start", "cup_0"))
    with pytest.raises(SkillError, match="where the lid of toolbox_0 hinges is not known"):
        skills.execute(_step("close_start", "toolbox_0"))
    blind = _skills(still_cup_world, type("Blind", (), {"geometry": staticmethod(lambda name: None)})())
    with pytest.raises(SkillError, match="brush_0 has not been located"):
        blind.execute(_step("approach", "brush_0"))


@pytest.fixture
def hammer_on_the_shelf():
    """A robot in a world with a hammer lying on a shelf's board, and no distractors."""
    config = load_robot_config("backend/sim", {"sim.layout.distractors_max": 0})
    seed = seed_with(config.sim.layout, "hammer", ("shelf_0",), 0)
    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": seed, "sim.layout.distractors_max": 0}))
    robot.connect()
    yield robot
    robot.close()


def test_a_tool_lying_in_the_shelf_is_picked_with_a_pitched_hand(hammer_on_the_shelf):
    robot = hammer_on_the_shelf
    skills = HalSkills(robot, GroundTruthGeometry(robot.world))
    skills.focus = "hammer_0"
    g = skills.scene.geometry("hammer_0")
    assert skills.grasp.planner.kinds(g, "shelf_0") == ("pitched", "top_down")  # lying under the board
    skills.execute(_step("approach", "shelf_0"))
    grasp, before = skills.grasp._grasp_and_approach(g, skills.grasp._grasp_order("hammer_0", "shelf_0")[0])
    approach, planning = grasp.rotation[:, 2], skills.config.grasp_planning
    assert approach[2] == pytest.approx(-np.sin(np.deg2rad(planning.pitched_grasp_deg)), abs=1e-6)
    assert abs(float(grasp.rotation[:, 1] @ g.axis)) < 1e-6  # closing across the handle
    tips = grasp.position + planning.finger_reach * approach
    assert tips[2] >= g.low[2]  # the fingertips stay above the board
    for name in ("open_hand", "grasp_start", "grasp_end"):
        skills.execute(_step(name, *(("hammer_0", "shelf_0") if name != "open_hand" else ())))
    assert ("holding", "robot", "hammer_0") in ground_truth(robot.world).relations


@pytest.mark.parametrize("yaw", [0.0, np.pi])
def test_a_tool_lying_deep_on_the_lower_board_along_the_view_is_picked_pitched_under_the_board_above(yaw):
    config = load_robot_config("backend/sim", {"sim.layout.distractors_max": 0})
    seed = seed_with(config.sim.layout, "screwdriver", ("shelf_0",), 0)
    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": seed, "sim.layout.distractors_max": 0}))
    try:
        robot.connect()
        shelf, tool = robot.world.get("shelf_0"), robot.world.get("screwdriver_0")
        lower_board = shelf.spec.surfaces[0].bottom
        # 20 cm in from the front, off the middle, lying along the view (either way round); the
        # arm swung down from the raised pose had the hand's top meet the board above
        local = Pose.from_xyz_rpy((-0.025, 0.18, lower_board + 0.001 - tool.spec.bounds()[0][2]), (0, 0, yaw))
        tool.set_pose(shelf.pose @ local)
        robot.world.step(60)
        skills = HalSkills(robot, GroundTruthGeometry(robot.world))
        skills.focus = "screwdriver_0"
        assert skills.grasp.planner.covered(skills.scene.geometry("screwdriver_0"), "shelf_0")
        skills.execute(_step("approach", "shelf_0"))
        skills.execute(_step("open_hand"))
        for action in ("grasp_start", "grasp_end"):
            skills.execute(_step(action, "screwdriver_0", "shelf_0"))
        assert ("holding", "robot", "screwdriver_0") in ground_truth(robot.world).relations
    finally:
        robot.close()


@pytest.mark.parametrize("item, inset, lying_aslant", [("cup", 0.05, False), ("spanner", 0.05, False),
                                                        ("spray_bottle", 0.03, True)])
def test_an_object_on_the_floor_under_a_shelf_board_is_picked_from_the_open_side(item, inset, lying_aslant):
    config = load_robot_config("backend/sim", {"sim.layout.distractors_max": 0})
    seed = seed_with(config.sim.layout, item, ("shelf_0",), 0)
    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": seed, "sim.layout.distractors_max": 0}))
    name = f"{item}_0"
    try:
        robot.connect()
        shelf, obj = robot.world.get("shelf_0"), robot.world.get(name)
        under = shelf.pose.apply(np.array([[shelf.spec.bounds()[1][0] - inset, 0.0, 0.0]]))[0]  # cm in
        if lying_aslant:  # on its side, 37 degrees off the shelf's front: the palm meets its side
            yaw = np.arctan2(shelf.pose.rotation[1, 0], shelf.pose.rotation[0, 0]) + np.deg2rad(37.0)
            turn = Pose.from_xyz_rpy((*under[:2], 0.05), (0.0, 0.0, float(yaw)))
            obj.set_pose(turn @ Pose.from_xyz_rpy((0.0, 0.0, 0.0), (np.pi / 2, 0.0, 0.0)))
        else:
            obj.set_pose(Pose(np.r_[under[:2], 0.005 - obj.spec.bounds()[0][2]], obj.pose.quaternion))
        robot.world.step(120)
        skills = HalSkills(robot, GroundTruthGeometry(robot.world))
        skills.focus = name
        g = skills.scene.geometry(name)
        assert ground_truth(robot.world).support_of(name) == FLOOR and skills.grasp.planner.covered(g, FLOOR)
        assert skills.grasp._grasp_order(name, FLOOR)[0] == "pitched"
        for action, *args in [("approach", FLOOR), ("open_hand",), ("grasp_start", name, FLOOR),
                              ("grasp_end", name, FLOOR)]:
            skills.execute(_step(action, *args))
        assert ("holding", "robot", name) in ground_truth(robot.world).relations
    finally:
        robot.close()


def _blocked_half_way_down(skills, monkeypatch) -> None:
    """Moves of the hand straight down stop half-way, as when what it holds meets something."""
    slide = skills.arm.slide_to

    def half_way(pose, max_jump=None):
        start = skills.arm.current_grasp().position
        if pose.position[2] < start[2] - 0.05:
            slide(Pose((start + pose.position) / 2, pose.quaternion), max_jump)
            raise DeviceTimeoutError("arm", "joint target not reached within 10.00 s")
        slide(pose, max_jump)

    monkeypatch.setattr(skills.arm, "slide_to", half_way)


@pytest.mark.parametrize("tool, blocked", [("hammer", False), ("screwdriver", False), ("spanner", True)])
def test_a_tool_from_the_table_is_dropped_into_the_open_toolbox_where_the_camera_sees_it(tool, blocked,
                                                                                         monkeypatch):
    layout = {"sim.layout.distractors_max": 0, "sim.layout.toolbox_lid_open": True}
    seed = seed_with(load_robot_config("backend/sim", layout).sim.layout, tool, ("table_0",), 0)
    robot = make_robot(load_robot_config("backend/sim", {**layout, "sim.seed": seed})).connect()
    item = f"{tool}_0"
    try:
        skills = HalSkills(robot, GroundTruthGeometry(robot.world))
        skills.focus = item
        for name, *args in [("approach", "table_0"), ("open_hand",), ("grasp_start", item, "table_0"),
                            ("grasp_end", item, "table_0"), ("leave", "table_0"), ("approach", "toolbox_0"),
                            ("dispose_start", item, "toolbox_0"), ("dispose_end", item, "toolbox_0")]:
            if name == "dispose_end" and blocked:  # let go where the hand stops, over the opening
                _blocked_half_way_down(skills, monkeypatch)
            skills.execute(_step(name, *args))
        robot.world.step(60)  # let it settle
        assert ("inside", item, "toolbox_0") in ground_truth(robot.world).relations
        assert ("hand_free", ROBOT) in skills.robot_state()
        look_at(robot, robot.world.get(item).pose.position)  # where it is checked from: in view
        frame = robot.camera.read()
        shown = [i for i, n in frame.names.items() if n == item]
        assert np.isin(frame.segmentation, shown).sum() >= 30
    finally:
        robot.close()


class SeenTurned(GroundTruthGeometry):
    """The truth, but the objects in `turned` seen with their long axis a quarter turn off (a
    view of a held tool the hand half hides)."""

    def __init__(self, world) -> None:
        super().__init__(world)
        self.turned: set[str] = set()

    def geometry(self, name: str) -> ObjectGeometry | None:
        g = super().geometry(name)
        if name not in self.turned or g is None:
            return g
        return dataclasses.replace(g, axis=np.array([-g.axis[1], g.axis[0], 0.0]))


def test_a_release_point_turned_since_the_hover_is_hovered_over_before_the_hand_goes_down(monkeypatch):
    layout = {"sim.layout.distractors_max": 0, "sim.layout.toolbox_lid_open": True}
    seed = seed_with(load_robot_config("backend/sim", layout).sim.layout, "hammer", ("table_0",), 0)
    robot = make_robot(load_robot_config("backend/sim", {**layout, "sim.seed": seed})).connect()
    try:
        world = SeenTurned(robot.world)
        skills = HalSkills(robot, world)
        skills.focus = "hammer_0"
        for name, *args in [("approach", "table_0"), ("open_hand",), ("grasp_start", "hammer_0", "table_0"),
                            ("grasp_end", "hammer_0", "table_0"), ("leave", "table_0"),
                            ("approach", "toolbox_0")]:
            skills.execute(_step(name, *args))
        world.turned.add("hammer_0")
        skills.execute(_step("dispose_start", "hammer_0", "toolbox_0"))
        world.turned.clear()  # over the toolbox, the hammer is seen whole
        slide, turns = skills.arm.slide_to, []

        def recorded(pose, max_jump=None, turn=False):
            turns.append(float(np.degrees(skills.arm.current_grasp().distance_to(pose)[1])))
            slide(pose, max_jump, turn)

        monkeypatch.setattr(skills.arm, "slide_to", recorded)
        skills.execute(_step("dispose_end", "hammer_0", "toolbox_0"))
        robot.world.step(60)
        assert turns and turns[0] <= skills.config.place.rehover_deg  # the hand went down already turned
        assert ("inside", "hammer_0", "toolbox_0") in ground_truth(robot.world).relations
    finally:
        robot.close()


def test_a_leave_blocked_straight_out_goes_out_at_an_angle_and_fails_when_boxed_in(still_cup_world,
                                                                                  monkeypatch):
    skills = _skills(still_cup_world)
    tried = []

    def drive_to(x: float, y: float) -> None:
        tried.append(np.array([x, y]))
        if len(tried) < 3 or boxed_in:
            raise DeviceTimeoutError("base", "blocked on the way: position not reached")

    monkeypatch.setattr(skills.navigator, "drive_to", drive_to)
    monkeypatch.setattr(skills.navigator, "in_room", lambda point: point)
    boxed_in = False
    skills.execute(_step("leave", "table_0"))
    g = skills.scene.geometry("table_0")
    here = skills.scene.base_pose().position[:2]
    nearest = np.clip(here, g.low[:2], g.high[:2])
    out = np.arctan2(*(here - nearest)[::-1])
    turns = [np.degrees(wrap_angle(np.arctan2(*(t - nearest)[::-1]) - out)) for t in tried]
    assert np.allclose(turns, [0.0, 45.0, -45.0], atol=1e-6)
    assert np.allclose([np.linalg.norm(t - nearest) for t in tried], skills.config.approach.leave_clearance)
    tried.clear()
    boxed_in = True
    with pytest.raises(SkillError, match="blocked on the way"):
        skills.execute(_step("leave", "table_0"))
    assert len(tried) == len(skills.config.approach.leave_turns_deg)


def test_a_leave_whose_way_straight_out_the_walls_cut_short_goes_out_another_way(still_cup_world,
                                                                                  monkeypatch):
    skills = _skills(still_cup_world)
    tried = []
    monkeypatch.setattr(skills.navigator, "drive_to", lambda x, y: tried.append(np.array([x, y])))
    g = skills.scene.geometry("table_0")
    here = skills.scene.base_pose().position[:2]
    nearest = np.clip(here, g.low[:2], g.high[:2])
    out = (here - nearest) / np.linalg.norm(here - nearest)
    straight = nearest + skills.config.approach.leave_clearance * out

    def in_room(point: np.ndarray) -> np.ndarray:  # a wall halfway out, straight ahead only
        return (point + nearest) / 2 if np.allclose(point, straight) else point

    monkeypatch.setattr(skills.navigator, "in_room", in_room)
    skills.execute(_step("leave", "table_0"))
    assert len(tried) == 1
    assert not np.allclose(tried[0], straight)
    assert np.isclose(np.linalg.norm(tried[0] - nearest), skills.config.approach.leave_clearance)


def test_looking_from_another_side_goes_to_a_side_not_looked_from_and_fails_when_none_is_left(
        cup_world, monkeypatch):
    skills = _skills(cup_world)
    g = skills.scene.geometry("table_0")
    before = skills.navigator.side_of(g.low, g.high)
    skills.look_from_another_side("table_0")
    assert skills.navigator.side_of(g.low, g.high) != before
    here = skills.scene.base_pose()
    to_table = np.clip(here.position[:2], g.low[:2], g.high[:2]) - here.position[:2]
    assert float(here.rotation[:2, 0] @ to_table) > 0.9 * np.linalg.norm(to_table)  # facing it
    monkeypatch.setattr(skills.navigator, "stand_off", lambda *args, **kwargs: None)  # stays put
    with pytest.raises(SkillError, match="no other side of table_0"):
        skills.look_from_another_side("table_0")


class RaisedGeometry(GroundTruthGeometry):
    """Ground truth with one object remembered `lift` higher than it lies: a grasp there
    closes on air (stands in for a localisation error)."""

    def __init__(self, world, name: str, lift: float) -> None:
        super().__init__(world)
        self.name, self.lift = name, lift

    def geometry(self, name: str) -> ObjectGeometry | None:
        g = super().geometry(name)
        return g.shifted(np.array([0.0, 0.0, self.lift])) if name == self.name and self.lift else g


def test_a_grasp_tried_in_vain_gives_way_to_the_next_kind_next_time(hammer_on_the_shelf):
    robot = hammer_on_the_shelf
    world = RaisedGeometry(robot.world, "hammer_0", 0.08)
    skills = HalSkills(robot, world)
    skills.focus = "hammer_0"
    skills.execute(_step("approach", "shelf_0"))
    kinds = []
    for _ in range(3):
        kinds.append(skills.grasp._grasp_order("hammer_0", "shelf_0")[0])
        with pytest.raises(SkillError, match="closed on nothing|blocked"):
            skills.execute(_step("grasp_start", "hammer_0", "shelf_0"))
    # under the board: pitched first, then from above; each tried in vain, the best again
    assert kinds == ["pitched", "top_down", "pitched"]
    assert world.forgotten[0] == "hammer_0"  # closed on nothing: to be searched for again
    assert ("holding", "robot", "hammer_0") not in ground_truth(robot.world).relations


def test_a_grasp_with_no_pose_within_reach_gives_way_to_the_next_kind_at_once(
        hammer_on_the_shelf, monkeypatch):
    robot = hammer_on_the_shelf
    skills = HalSkills(robot, GroundTruthGeometry(robot.world))
    skills.focus = "hammer_0"
    skills.execute(_step("approach", "shelf_0"))
    skills.memory.note_failed_grasp("hammer_0", "pitched")  # tried in vain before: from above comes first
    tried = []
    reachable = skills.grasp._grasp_and_approach

    def grasp_and_approach(g, kind):
        tried.append(kind)
        if kind == "top_down":  # stands in for a hand that cannot come down under the board
            raise OutOfReachError("no top-down grasp of the object is within reach")
        return reachable(g, kind)

    monkeypatch.setattr(skills.grasp, "_grasp_and_approach", grasp_and_approach)
    for name in ("open_hand", "grasp_start"):
        skills.execute(_step(name, *(("hammer_0", "shelf_0") if name != "open_hand" else ())))
    assert tried[0] == "top_down" and tried[-1] == "pitched"
    assert skills.memory.failed_grasps["hammer_0"] == {"pitched", "top_down"}
    assert robot.arm.gripper_state().holding


def test_a_lid_pushed_back_over_the_toolbox_hides_its_bottom_from_the_hinge_side_not_the_front():
    robot = make_robot(load_robot_config(
        "backend/sim", {"sim.layout.toolbox_lid_open": True, "sim.layout.distractors_max": 0})).connect()
    try:
        skills = HalSkills(robot, GroundTruthGeometry(robot.world))
        robot.world.set_lid(1.5)  # short of upright: where an arm reaching over it leaves it
        box = robot.world.get("toolbox_0").pose
        back = box.rotation[:2, 1]  # the hinge runs along the lid's back edge, local +y
        robot.arm.move_joints(skills.config.container_view.clear_view_joints)
        seen_from = {}
        for side, sign in (("hinge", 1.0), ("front", -1.0)):
            x, y = box.position[:2] + sign * skills.config.container_view.view_distance * back
            robot.world.set_base_pose(x, y, float(np.arctan2(-sign * back[1], -sign * back[0])))
            robot.world.step(5)
            seen_from[side] = not skills.container_view.interior_hidden("toolbox_0")
        assert seen_from == {"hinge": False, "front": True}
    finally:
        robot.close()


@pytest.mark.parametrize("support", ["table_0", "floor_0"])
def test_a_grasp_blocked_twice_is_tried_next_from_another_side(support, monkeypatch):
    config = load_robot_config("backend/sim", {"sim.layout.distractors_max": 0})
    seed = seed_with(config.sim.layout, "spanner", ("table_0",), 0)
    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": seed, "sim.layout.distractors_max": 0}))
    try:
        robot.connect()
        if support == "floor_0":  # dropped in the open, a metre ahead of the robot
            spanner, base = robot.world.get("spanner_0"), robot.world.base_pose()
            spot = base.position + 1.0 * base.rotation[:, 0]
            lying = np.r_[spot[:2], 0.02 - spanner.spec.bounds()[0][2]]
            spanner.set_pose(Pose(lying, spanner.pose.quaternion))
            robot.world.step(30)
        skills = HalSkills(robot, GroundTruthGeometry(robot.world))
        skills.focus = "spanner_0"
        site = skills.scene.geometry("spanner_0" if support == "floor_0" else support)
        skills.execute(_step("approach", support))
        first = skills.navigator.side_of(site.low, site.high)

        def blocked(*args):
            raise DeviceTimeoutError("arm", "joint target not reached within 10.00 s")

        monkeypatch.setattr(skills.grasp, "_reach", blocked)
        with pytest.raises(SkillError, match="hand was blocked"):
            skills.execute(_step("grasp_start", "spanner_0", support))
        skills.execute(_step("approach", support))
        assert skills.navigator.side_of(site.low, site.high) != first
    finally:
        robot.close()


@pytest.mark.parametrize("let_go", [True, False])
def test_fingers_stopped_short_of_open_still_release_unless_the_hand_holds_on(still_cup_world, monkeypatch,
                                                                             let_go):
    robot, skills = still_cup_world, _skills(still_cup_world)
    state, opened = robot.arm.gripper_state(), []

    def stopped_short(wait: bool = True):
        opened.append(wait)
        raise DeviceTimeoutError("arm", "gripper target not reached within 3.00 s")

    monkeypatch.setattr(robot.arm, "open_gripper", stopped_short)
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: dataclasses.replace(state, holding=not let_go))
    if let_go:
        skills.arm.release()  # the timeout stays here: the hand has let go
    else:
        with pytest.raises(DeviceTimeoutError, match="gripper target"):
            skills.arm.release()
    assert opened == [True]  # commanded open once, not retried
    assert (("hand_free", ROBOT) in skills.robot_state()) == let_go  # what the monitor reads next


@pytest.mark.parametrize("from_hinge_side", [False, True])
def test_the_lid_is_swung_open_by_its_handle_and_shut_again(from_hinge_side):
    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": 11})).connect()
    try:
        skills = HalSkills(robot, GroundTruthGeometry(robot.world))
        assert robot.world.lid_angle() == pytest.approx(0.0, abs=1e-3)
        toolbox = robot.world.objects["toolbox_0"].pose
        g = skills.scene.located("toolbox_0")
        axis = int(np.argmin(g.size[:2]))
        hinge_side = 1.0 if toolbox.rotation[axis, 1] > 0 else -1.0  # the hinge is along the lid's +y edge
        side = (axis, hinge_side if from_hinge_side else -hinge_side)
        skills.lid._long_sides = lambda container: [side]  # the only side it may stand at
        for name in ("approach", "open_start", "open_end"):
            skills.execute(_step(name, "toolbox_0"))
        assert np.degrees(robot.world.lid_angle()) > (75.0 if from_hinge_side else 95.0)
        assert ("hand_free", ROBOT) in skills.robot_state()
        for name in ("close_start", "close_end"):
            skills.execute(_step(name, "toolbox_0"))
        assert np.degrees(robot.world.lid_angle()) < 3.0
        assert ("hand_free", ROBOT) in skills.robot_state()
    finally:
        robot.close()


def test_a_lid_the_arm_swings_too_little_is_let_go_and_its_side_tried_last():
    from vigil.monitor.lid import LidConfig
    from vigil.monitor.skills import SkillConfig

    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": 11})).connect()
    try:
        config = SkillConfig(lid=LidConfig(open_deg=180.0, min_open_deg=175.0))  # beyond the arm's reach
        skills = HalSkills(robot, GroundTruthGeometry(robot.world), config)
        skills.execute(_step("approach", "toolbox_0"))
        with pytest.raises(SkillError, match="opened only"):
            skills.execute(_step("open_start", "toolbox_0"))
        assert ("hand_free", ROBOT) in skills.robot_state()  # let go, free for what comes next
        assert skills.lid._long_sides("toolbox_0")[-1] == skills.scene.side_of("toolbox_0")
    finally:
        robot.close()


def test_a_straight_line_that_would_swing_the_arm_round_is_refused_before_it_moves(cup_world, monkeypatch):
    from vigil.hal.errors import UnreachablePoseError

    robot, skills = cup_world, _skills(cup_world)
    robot.arm.move_joints(skills.config.arm.carry_joints)
    start = robot.arm.joint_positions()
    solve, height = robot.arm.inverse_kinematics, robot.arm.end_effector_pose().position[2]

    def other_branch(pose, seed):  # half-way down, the solver lands on the shoulder's other side
        q = solve(pose, seed)
        q[0] -= 2.0 if pose.position[2] < height - 0.04 else 0.0
        return q

    monkeypatch.setattr(robot.arm, "inverse_kinematics", other_branch)
    hand = skills.arm.current_grasp()
    goal = Pose(hand.position + [0.0, 0.0, -0.06], hand.quaternion)
    assert not skills.arm.reachable_line(hand, goal)
    with pytest.raises(UnreachablePoseError, match="swing the arm by 2.0 rad"):
        skills.arm.slide_to(goal, skills.config.arm.slide_joint_jump)
    assert robot.arm.end_effector_pose().position[2] > height - 0.045  # it stopped before the swing
    assert abs(robot.arm.joint_positions()[0] - start[0]) < 0.3


class WidenedToolbox(GroundTruthGeometry):
    """The truth, but the toolbox's extent reaches `by` m too far out on one side (axis, sign):
    the noisy depth at a near edge does that."""

    def __init__(self, world, side: tuple[int, float], by: float) -> None:
        super().__init__(world)
        self.side, self.by = side, by

    def geometry(self, name: str) -> ObjectGeometry | None:
        g = super().geometry(name)
        if name != "toolbox_0":
            return g
        axis, sign = self.side
        low, high = g.low.copy(), g.high.copy()
        (low if sign < 0 else high)[axis] += sign * self.by
        return ObjectGeometry((low + high) / 2, low, high, g.axis)


def test_a_handle_further_in_than_the_extent_puts_it_is_felt_for_until_the_hand_holds_it():
    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": 11})).connect()
    try:
        toolbox = robot.world.objects["toolbox_0"].pose
        g = GroundTruthGeometry(robot.world).geometry("toolbox_0")
        axis = int(np.argmin(g.size[:2]))
        hinge_side = 1.0 if toolbox.rotation[axis, 1] > 0 else -1.0
        side = (axis, -hinge_side)  # the handle's side, where the base stands
        skills = HalSkills(robot, WidenedToolbox(robot.world, side, 0.035))
        skills.lid._long_sides = lambda container: [side]
        for name in ("approach", "open_start", "open_end"):
            skills.execute(_step(name, "toolbox_0"))
        assert np.degrees(robot.world.lid_angle()) > 75.0
    finally:
        robot.close()
