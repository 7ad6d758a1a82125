"""The perceived world model in simulation: atoms of L over what the camera has seen, objects
forgotten when they should be in view and are not, the robot's CloseTo from its footprint."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from vigil.hal import Pose, load_robot_config, make_robot
from vigil.hal.motions import look_at
from vigil.hal.sim.staging import approach_pose
from vigil.hal.types import GripperState
from vigil.monitor.association import AssociationConfig
from vigil.monitor.tasks import PERSON, ROBOT, TOOLBOX
from vigil.monitor.world_model import PerceivedWorld, WorldModelConfig
from vigil.perception.localisation import ObjectGeometry
from vigil.perception.pipeline import Perception, load_perception_config
from vigil.perception.relations import RelationConfig, Relations
from vigil.perception.sim_detector import SimDetector

ITEM = "cup_0"


def _scene():
    config = load_robot_config("backend/sim", {"sim.seed": 4, "sim.layout.require": ["cup"],
                                               "sim.layout.distractors_max": 0})
    robot = make_robot(config).connect()
    world = PerceivedWorld(robot, Perception(SimDetector(), load_perception_config("perception/monitor")))
    return robot, world


@pytest.fixture(scope="module")
def scene():
    robot, world = _scene()
    yield robot, world
    robot.close()


@pytest.fixture
def fresh_scene():
    robot, world = _scene()
    yield robot, world
    robot.close()


def test_atoms_name_the_domain_and_forget_what_is_gone(scene):
    robot, world = scene
    sim = robot.world
    support = next(p.support for p in sim.layout.movables if p.name == ITEM)
    sim.set_base_pose(*approach_pose(sim, ITEM))
    sim.step(5)
    look_at(robot, sim.get(ITEM).pose.position)
    atoms = world.perceive()
    assert ("found", ROBOT, ITEM) in atoms and ("on", ITEM, support) in atoms
    assert ("close_to", ROBOT, support) in atoms and ("found", ROBOT, "floor_0") in atoms
    assert all(not (a[0] == "on" and a[1] == support) for a in atoms)  # furniture rests on nothing in L
    cup = sim.get(ITEM)
    cup.set_pose(Pose(cup.pose.position + [20.0, 0.0, 0.0]))  # gone from the table
    atoms = world.perceive((ITEM,))
    assert ("found", ROBOT, ITEM) not in atoms and ITEM in world.last_view.forgotten
    assert world.geometry(ITEM) is None


def test_close_to_needs_the_base_near_the_extent(scene):
    robot, world = scene
    sim = robot.world
    x, y, yaw = approach_pose(sim, ITEM)
    sim.set_base_pose(x + 1.5 * np.cos(yaw + np.pi), y + 1.5 * np.sin(yaw + np.pi), yaw)
    sim.step(5)
    frame = robot.camera.read()
    atoms = world.atoms(frame, world._gripper_point())
    assert not any(a[0] == "close_to" and a[1] == ROBOT for a in atoms)
    assert ("away", ROBOT) not in atoms  # derived by the monitor's belief, not perceived


def test_the_robots_close_to_takes_perceptions_threshold(fresh_scene):
    robot, world = fresh_scene
    sim = robot.world
    support = next(p.support for p in sim.layout.movables if p.name == ITEM)
    x, y, yaw = approach_pose(sim, ITEM)
    sim.set_base_pose(x, y, yaw)
    sim.step(5)
    look_at(robot, sim.get(ITEM).pose.position)
    assert ("close_to", ROBOT, support) in world.perceive()
    sim.set_base_pose(x + 1.5 * np.cos(yaw + np.pi), y + 1.5 * np.sin(yaw + np.pi), yaw)
    sim.step(5)
    frame = robot.camera.read()
    assert ("close_to", ROBOT, support) not in world.atoms(frame, world._gripper_point())
    world.perception.relations = Relations(RelationConfig(close_distance=3.0))
    assert ("close_to", ROBOT, support) in world.atoms(frame, world._gripper_point())


def test_a_close_to_holds_while_the_base_stays_and_a_view_of_another_part_changes_the_extent(fresh_scene):
    robot, world = fresh_scene
    frame, grip = robot.camera.read(), world._gripper_point()
    o = robot.base.odometry()
    ahead = np.array([np.cos(o.yaw), np.sin(o.yaw), 0.0])
    front = np.array([o.x, o.y, 0.0]) + 0.225 * ahead  # the base's front

    def person(near: float, far: float) -> ObjectGeometry:
        a, b = front + near * ahead, front + far * ahead
        low, high = np.minimum(a, b) - [0.2, 0.2, 0.0], np.maximum(a, b) + [0.2, 0.2, 1.6]
        low[2], high[2] = 0.0, 1.6
        return ObjectGeometry((low + high) / 2, low, high)

    with_arm, torso = person(0.3, 0.9), person(0.67, 0.9)  # the arm held out, then hidden
    world.memory = {PERSON: with_arm}
    assert ("close_to", ROBOT, PERSON) in world.atoms(frame, grip)
    world.memory = {PERSON: torso}  # 0.67 m off: not close by itself, but the robot has not moved
    assert ("close_to", ROBOT, PERSON) in world.atoms(frame, grip)
    world.memory = {PERSON: person(2.0, 2.4)}  # seen elsewhere: they walked off
    assert ("close_to", ROBOT, PERSON) not in world.atoms(frame, grip)
    world.memory = {PERSON: with_arm}
    assert ("close_to", ROBOT, PERSON) in world.atoms(frame, grip)
    robot.world.set_base_pose(o.x - 0.3 * ahead[0], o.y - 0.3 * ahead[1], o.yaw)  # backed off
    robot.world.step(5)
    world.memory = {PERSON: torso}
    assert ("close_to", ROBOT, PERSON) not in world.atoms(frame, grip)


def test_views_of_parts_of_still_furniture_add_up_to_its_extent(fresh_scene):
    robot, world = fresh_scene
    sim = robot.world
    support = next(p.support for p in sim.layout.movables if p.name == ITEM)
    sim.set_base_pose(*approach_pose(sim, ITEM))
    sim.step(5)
    body = sim.get(support)
    low, high = body.spec.bounds()
    views = body.pose.apply(np.array([[0.0, 0.0, high[2]], [0.0, 0.0, high[2] / 3]]))
    extents = []
    for point in views:  # the support's top in view, then its lower part
        look_at(robot, point)
        world.perceive()
        extents.append((world.memory[support].low.copy(), world.memory[support].high.copy()))
    (low_1, high_1), (low_2, high_2) = extents
    assert np.all(low_2 <= low_1 + 1e-9) and np.all(high_2 >= high_1 - 1e-9)  # the first view is kept
    assert np.max((high_2 - low_2) - (high_1 - low_1)) > 0.1  # and the second added to it


def test_what_the_hand_feels_is_the_item_whose_extent_reaches_it(fresh_scene, monkeypatch):
    robot, world = fresh_scene
    grip = world._gripper_point()
    handle_end = grip + np.array([-0.02, -0.01, -0.01])
    hammer = ObjectGeometry(grip + [0.25, 0.0, 0.0], handle_end, grip + [0.3, 0.01, 0.01])  # by the handle
    world.memory = {"hammer_0": hammer, "cup_0": hammer.shifted(np.array([0.0, 0.5, 0.0]))}
    frame = robot.camera.read()
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.03, True, True))
    atoms = world.atoms(frame, grip)
    assert ("holding", ROBOT, "hammer_0") in atoms and ("holding", ROBOT, "cup_0") not in atoms
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.16, False, False))
    assert not any(a[0] == "holding" for a in world.atoms(frame, grip))


def test_a_felt_item_seen_by_its_far_end_only_is_held_a_farther_one_is_not(fresh_scene, monkeypatch):
    robot, world = fresh_scene
    grip = world._gripper_point()
    far_end = ObjectGeometry(grip + [0.1, 0.15, 0.0], grip + [0.09, 0.14, -0.005], grip + [0.13, 0.2, 0.005])
    frame = robot.camera.read()
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.06, True, True))
    world.memory = {"spanner_0": far_end, "cup_0": far_end.shifted(np.array([0.0, 0.15, 0.0]))}
    atoms = world.atoms(frame, grip)
    assert ("holding", ROBOT, "spanner_0") in atoms and ("holding", ROBOT, "cup_0") not in atoms
    world.memory = {"cup_0": far_end.shifted(np.array([0.0, 0.15, 0.0]))}  # 0.3 m off: not what it holds
    assert not any(a[0] == "holding" for a in world.atoms(frame, grip))


def test_a_held_item_stays_held_and_at_the_hand_whatever_a_view_makes_of_it(fresh_scene, monkeypatch):
    from types import SimpleNamespace

    robot, world = fresh_scene
    grip = world._gripper_point()
    spanner = ObjectGeometry(grip, grip - 0.02, grip + 0.02)
    world.memory = {"spanner_0": spanner}
    frame = robot.camera.read()
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.01, True, True))
    assert ("holding", ROBOT, "spanner_0") in world.atoms(frame, grip)
    far = spanner.shifted(np.array([1.5, 0.0, -0.5]))  # a view that put it across the room
    view = SimpleNamespace(objects=[SimpleNamespace(name="spanner_0", geometry=far)])
    world._update(view, frame, grip)
    assert np.allclose(world.memory["spanner_0"].centre, spanner.centre)
    world.memory["spanner_0"] = far  # however it got there, the hand still feels what it took
    assert ("holding", ROBOT, "spanner_0") in world.atoms(frame, grip)
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.16, False, False))
    assert ("holding", ROBOT, "spanner_0") not in world.atoms(frame, grip)


def test_a_lid_seen_open_stays_open_until_the_view_above_the_toolbox_shows_it_shut():
    config = load_robot_config("backend/sim", {"sim.seed": 4, "sim.layout.toolbox_lid_open": True,
                                               "sim.layout.distractors_max": 0})
    robot = make_robot(config).connect()
    try:
        world = PerceivedWorld(robot, Perception(SimDetector(), load_perception_config("perception/monitor")))
        toolbox = robot.world.get("toolbox_0").pose
        stand = toolbox.position[:2] + toolbox.rotation[:2, 0] * 2.5  # in front of it, across the room
        robot.world.set_base_pose(*stand, float(np.arctan2(*-toolbox.rotation[1::-1, 0])))
        robot.world.step(5)
        look_at(robot, toolbox.position)
        assert ("lid_open", "toolbox_0") in world.perceive()
        frame, grip = robot.camera.read(), world._gripper_point()
        seen = world.memory["toolbox_0"]
        short = ObjectGeometry(seen.centre, seen.low, np.r_[seen.high[:2], seen.low[2] + 0.1])
        world.memory["toolbox_0"] = short  # a view of its lower part only
        hidden = replace(frame, depth=np.full_like(frame.depth, 0.3))  # the carried object fills the view
        assert ("lid_open", "toolbox_0") in world.atoms(hidden, grip)
        blind = replace(frame, depth=np.zeros_like(frame.depth))  # a camera without depth sees no lid shut
        assert ("lid_open", "toolbox_0") in world._blind_view(blind, grip)
        top = ObjectGeometry(seen.centre, np.r_[seen.low[:2], seen.high[2] - 0.1], seen.high)
        world.memory["toolbox_0"] = top  # a view of its top part only, the rest behind the hand
        assert ("lid_open", "toolbox_0") in world.atoms(frame, grip)
        world.memory["toolbox_0"] = short
        assert ("lid_open", "toolbox_0") not in world.atoms(frame, grip)  # the view above shows no lid
        noisy = ObjectGeometry(seen.centre, np.r_[seen.low[:2], -0.013], np.r_[seen.high[:2], 0.216])
        world.memory["toolbox_0"] = noisy  # a shut toolbox seen from 4.7 m through depth noise
        assert ("lid_open", "toolbox_0") not in world.atoms(frame, grip)
    finally:
        robot.close()


def test_a_blocked_camera_sees_nothing_and_forgets_nothing_until_it_stays_blocked(fresh_scene, monkeypatch):
    robot, world = fresh_scene
    sim = robot.world
    sim.set_base_pose(*approach_pose(sim, ITEM))
    sim.step(5)
    look_at(robot, sim.get(ITEM).pose.position)
    seen = world.perceive()
    assert ("found", ROBOT, ITEM) in seen
    read = robot.camera.read
    monkeypatch.setattr(robot.camera, "read", lambda: replace(read(), depth=np.zeros_like(read().depth)))
    for _ in range(world.config.max_blind_views - 1):
        assert ("found", ROBOT, ITEM) in world.perceive((ITEM,)) and not world.last_view.forgotten
    with pytest.raises(ValueError, match="no depth in 5 views in a row"):
        world.perceive((ITEM,))


def test_a_near_view_of_part_of_a_person_keeps_their_extent_a_whole_or_other_one_replaces_it(fresh_scene):
    from types import SimpleNamespace

    from vigil.hal.types import Frame, Intrinsics

    robot, world = fresh_scene
    frame = robot.camera.read()
    grip = world._gripper_point()
    whole = ObjectGeometry(np.array([1.0, 0.0, 0.8]), np.array([0.8, -0.2, 0.0]), np.array([1.3, 0.2, 1.7]))
    legs = ObjectGeometry(np.array([1.2, 0.0, 0.4]), np.array([1.15, -0.2, 0.0]), np.array([1.3, 0.2, 0.8]))
    cut, inside = np.zeros(frame.depth.shape, dtype=bool), np.zeros(frame.depth.shape, dtype=bool)
    cut[:80, 100:140] = True  # reaches the top of the frame
    inside[60:120, 100:140] = True
    # a camera 1 m up at the origin looking along +x (optical x right, y down, z forward)
    ahead = Pose.from_matrix(np.array([[0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, 1.0], [0, 0, 0, 1]], float))
    intrinsics = Intrinsics.from_fovy(320, 240, 0.8)
    empty = Frame(frame.rgb, np.zeros((240, 320), np.float32), intrinsics, 0.0, ahead)
    hidden = replace(empty, depth=np.full((240, 320), 0.4, np.float32))  # something held 0.4 m ahead

    def see(geometry: ObjectGeometry, mask: np.ndarray, view=frame) -> ObjectGeometry:
        world.memory = {"person_0": whole}
        seen = SimpleNamespace(name="person_0", geometry=geometry, mask=mask)
        world._update(SimpleNamespace(objects=[seen]), view, grip)
        return world.memory["person_0"]

    kept = see(legs, cut)
    assert np.allclose(kept.low, whole.low) and np.allclose(kept.high, whole.high)
    # in view, the near side of what was known is gone: they are what is seen (an arm drawn back)
    assert np.allclose(see(legs, inside, empty).low, legs.low)
    # the near side hidden by what the hand holds: the far part seen says nothing of the rest
    assert np.allclose(see(legs, inside, hidden).low, whole.low)
    walked = legs.shifted(np.array([1.5, 0.0, 0.0]))
    assert np.allclose(see(walked, cut).low, walked.low)  # a part seen elsewhere: they walked off
    stepped = legs.shifted(np.array([0.0, 0.15, 0.0]))
    grown = see(stepped, cut)  # a part beyond the extent: they stepped, or it shows more of them
    assert grown.high[1] == pytest.approx(stepped.high[1]) and np.allclose(grown.low, whole.low)
    world.memory = {"person_0": legs}  # two parts seen in turn with the near side hidden add up
    seen = SimpleNamespace(name="person_0", geometry=legs.shifted(np.array([-0.1, 0.1, 0.0])), mask=inside)
    world._update(SimpleNamespace(objects=[seen]), hidden, grip)
    assert world.memory["person_0"].size[0] == pytest.approx(legs.size[0] + 0.1)


def test_a_person_seen_elsewhere_while_the_depth_still_shows_them_where_they_were_stays_there(fresh_scene):
    from types import SimpleNamespace

    from vigil.hal.types import Frame, Intrinsics

    robot, world = fresh_scene
    frame, grip = robot.camera.read(), world._gripper_point()
    standing = ObjectGeometry(np.array([1.2, 0.0, 0.8]), np.array([1.0, -0.2, 0.0]),
                              np.array([1.4, 0.2, 1.6]))
    on_the_wall = ObjectGeometry(np.array([3.0, 0.6, 0.3]), np.array([2.98, 0.45, 0.15]),
                                 np.array([3.02, 0.75, 0.45]))
    mask = np.zeros(frame.depth.shape, dtype=bool)
    mask[100:120, 60:80] = True
    # a camera 1 m up at the origin looking along +x (optical x right, y down, z forward)
    ahead = Pose.from_matrix(np.array([[0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, 1.0], [0, 0, 0, 1]], float))
    intrinsics = Intrinsics.from_fovy(320, 240, 0.8)

    def see(depth: float, known: ObjectGeometry = standing, seen: ObjectGeometry = on_the_wall):
        world.memory = {PERSON: known}
        view = Frame(frame.rgb, np.full((240, 320), depth, np.float32), intrinsics, 0.0, ahead)
        person = SimpleNamespace(name=PERSON, geometry=seen, mask=mask)
        world._update(SimpleNamespace(objects=[person]), view, grip)
        return world.memory[PERSON]

    assert see(1.1) is standing  # the depth ends on them where they stood: the view is not of them
    assert see(3.0) is on_the_wall  # the depth runs past where they stood: they are where seen now
    # a mask on the wall taken for them before: the wall is always there, and they are seen elsewhere
    assert see(3.0, known=on_the_wall, seen=standing) is standing


def test_a_view_of_the_far_end_of_an_item_whose_near_end_the_base_hides_keeps_its_extent(fresh_scene):
    from types import SimpleNamespace

    from vigil.hal.types import Frame, Intrinsics

    robot, world = fresh_scene
    frame, grip = robot.camera.read(), world._gripper_point()
    high = np.array([0.75, 0.03, 0.04])
    whole = ObjectGeometry(np.array([0.6, 0.0, 0.02]), np.array([0.45, -0.03, 0.0]), high)
    far_end = ObjectGeometry(np.array([0.7, 0.0, 0.02]), np.array([0.65, -0.03, 0.0]), high)
    mask = np.zeros(frame.depth.shape, dtype=bool)
    mask[100:120, 150:170] = True  # well inside the frame
    # a camera 1.2 m up at the origin looking down at the item (optical x right, y down, z forward)
    down = Pose.from_matrix(np.array([[0, -0.894, 0.447, 0], [-1, 0, 0, 0], [0, -0.447, -0.894, 1.2],
                                      [0, 0, 0, 1]], float))
    intrinsics = Intrinsics.from_fovy(320, 240, 0.8)
    open_floor = Frame(frame.rgb, np.zeros((240, 320), np.float32), intrinsics, 0.0, down)
    base_front = replace(open_floor, depth=np.full((240, 320), 0.5, np.float32))  # nearer than the floor

    def see(view: Frame) -> ObjectGeometry:
        world.memory = {"hammer_0": whole}
        seen = SimpleNamespace(name="hammer_0", geometry=far_end, mask=mask)
        world._update(SimpleNamespace(objects=[seen]), view, grip)
        return world.memory["hammer_0"]

    assert np.allclose(see(base_front).low, whole.low)  # the near end hidden: a part of the tool was seen
    assert np.allclose(see(open_floor).low, far_end.low)  # all in view: it is what is seen


def test_a_view_of_a_small_part_of_the_toolbox_keeps_its_extent_and_its_lid_open(fresh_scene):
    from types import SimpleNamespace

    robot, world = fresh_scene
    frame, grip = robot.camera.read(), world._gripper_point()
    opened = ObjectGeometry(np.array([2.0, 0.0, 0.22]), np.array([1.78, -0.18, 0.0]),
                            np.array([2.22, 0.18, 0.44]))
    strip = ObjectGeometry(np.array([2.0, -0.12, 0.09]), np.array([1.78, -0.18, 0.0]),
                           np.array([2.22, -0.06, 0.18]))  # the near edge only, the rest behind the hand
    shut = ObjectGeometry(np.array([2.0, 0.0, 0.09]), np.array([1.78, -0.13, 0.0]),
                          np.array([2.22, 0.13, 0.18]))

    def see(geometry: ObjectGeometry) -> ObjectGeometry:
        world.memory = {"toolbox_0": opened}
        seen = SimpleNamespace(name="toolbox_0", geometry=geometry, mask=np.zeros(frame.depth.shape, bool))
        world._update(SimpleNamespace(objects=[seen]), frame, grip)
        return world.memory["toolbox_0"]

    assert np.allclose(see(strip).high, opened.high)
    assert np.allclose(see(shut).high, shut.high)  # the whole box in view, short: that is what it is
    moved = strip.shifted(np.array([1.0, 0.0, 0.0]))
    assert np.allclose(see(moved).low, moved.low)  # a part seen elsewhere is no part of this extent


def test_a_far_view_of_the_toolbox_keeps_a_nearer_views_extent_and_a_much_nearer_view_mends_it(fresh_scene):
    from types import SimpleNamespace

    robot, world = fresh_scene
    frame, grip = robot.camera.read(), world._gripper_point()
    near, mid, far = (replace(frame, pose=Pose([x, 0.0, 1.0], frame.pose.quaternion)) for x in (1.0, 0.0, -2))
    opened = ObjectGeometry(np.array([2.0, 0.0, 0.22]), np.array([1.78, -0.18, 0.0]),
                            np.array([2.22, 0.18, 0.44]))
    bled = ObjectGeometry(np.array([2.1, 0.15, 0.21]), np.array([1.77, -0.27, 0.0]),
                          np.array([2.43, 0.57, 0.42]))  # from 4 m: the mask bleeds onto the floor behind
    shut = ObjectGeometry(np.array([2.0, 0.0, 0.09]), np.array([1.78, -0.13, 0.0]),
                          np.array([2.22, 0.13, 0.18]))

    def see(geometry: ObjectGeometry, view) -> ObjectGeometry:
        seen = SimpleNamespace(name="toolbox_0", geometry=geometry, mask=np.zeros(frame.depth.shape, bool))
        world._update(SimpleNamespace(objects=[seen]), view, grip)
        return world.memory["toolbox_0"]

    world.memory = {}
    assert np.allclose(see(opened, near).low, opened.low)
    assert np.allclose(see(shut, far).high, shut.high)  # by default every view counts as near
    world.config = replace(world.config, far_view_range=2.5)  # as perception from pixels runs
    world.memory, world._seen_from = {}, {}
    assert np.allclose(see(opened, near).low, opened.low)
    assert np.allclose(see(bled, far).high, opened.high)  # the nearer view's extent stays
    assert np.allclose(see(shut, far).high, opened.high)  # a lid lost from afar: still open
    assert np.allclose(see(shut, mid).high, shut.high)  # from 2.2 m: seen shut
    assert np.allclose(see(opened, near).high, opened.high)
    strip = ObjectGeometry(np.array([2.0, -0.12, 0.09]), np.array([1.78, -0.18, 0.0]),
                           np.array([2.22, -0.06, 0.18]))  # the held tool hides the rest
    closer = replace(frame, pose=Pose([1.4, 0.0, 1.0], frame.pose.quaternion))
    assert np.allclose(see(strip, closer).high, opened.high)  # a part from nearer: still a part
    world.memory = {}
    assert np.allclose(see(bled, far).high, bled.high)  # the only view so far
    assert np.allclose(see(opened, near).high, opened.high)  # far nearer: not a part of the bled extent


def test_a_forgotten_item_is_no_longer_found_until_seen_again(fresh_scene):
    robot, world = fresh_scene
    grip = world._gripper_point()
    world.memory = {ITEM: ObjectGeometry(grip + 1.0, grip + 0.95, grip + 1.05)}
    frame = robot.camera.read()
    assert ("found", ROBOT, ITEM) in world.atoms(frame, grip)
    world.forget(ITEM)
    world.forget(ITEM)  # forgetting twice is no error
    assert ("found", ROBOT, ITEM) not in world.atoms(frame, grip)


def test_an_item_that_slipped_from_the_hand_is_forgotten_where_it_was_held_not_where_it_lies(fresh_scene,
                                                                                               monkeypatch):
    robot, world = fresh_scene
    frame = robot.camera.read()
    held_at = np.array([1.0, 0.5, 1.0])  # the carry pose, in mid-air
    cup = ObjectGeometry(held_at, held_at - 0.03, held_at + 0.03)
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.03, True, True))
    world.memory = {ITEM: cup}
    assert ("holding", ROBOT, ITEM) in world.atoms(frame, held_at)
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.16, False, False))  # it slipped
    assert world.slipped_from_hand(ITEM) is None  # still held
    hand_now = held_at + [0.4, 0.0, 0.0]  # the base drove on before the hand was found empty
    atoms = world.atoms(frame, hand_now)
    assert ITEM not in world.memory and not any(ITEM in a for a in atoms)  # to be searched for
    assert np.allclose(world.slipped_from_hand(ITEM), hand_now)  # first below where the hand is now
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.03, True, True))
    world.memory = {ITEM: cup}
    assert world.slipped_from_hand(ITEM) is None  # seen again
    world.atoms(frame, held_at)
    lying = cup.shifted(np.array([0.3, 0.0, -0.97]))  # seen on the floor after it fell
    world.memory = {ITEM: lying}
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.16, False, False))
    assert ("on", ITEM, "floor_0") in world.atoms(frame, held_at) and ITEM in world.memory


def test_an_item_that_slipped_beside_the_person_is_not_taken_as_handed_over(fresh_scene, monkeypatch):
    robot, world = fresh_scene
    frame = robot.camera.read()
    held_at = np.array([1.0, 0.5, 1.0])
    cup = ObjectGeometry(held_at, held_at - 0.03, held_at + 0.03)
    standing = np.array([1.3, 0.5, 0.85])  # the person, within reach of the cup
    person = ObjectGeometry(standing, standing - [0.15, 0.2, 0.85], standing + [0.15, 0.2, 0.85])
    for released, handed in ((False, False), (True, True)):
        monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.03, True, True))
        world.memory = {ITEM: cup, PERSON: person}
        assert ("holding", ROBOT, ITEM) in world.atoms(frame, held_at)
        empty = GripperState(0.16, False, False) if released else GripperState(0.0, True, False)
        monkeypatch.setattr(robot.arm, "gripper_state", lambda empty=empty: empty)
        atoms = world.atoms(frame, held_at)
        assert (("holding", PERSON, ITEM) in atoms) == handed  # let go of by the hand-over, or slipped
        assert (ITEM in world.memory) == handed


def test_an_item_let_go_of_and_seen_in_mid_air_is_not_forgotten_as_slipped(fresh_scene, monkeypatch):
    from types import SimpleNamespace

    from vigil.monitor.world_model import View

    robot, world = fresh_scene
    frame = robot.camera.read()
    held_at = np.array([1.0, 0.5, 1.0])
    cup = ObjectGeometry(held_at, held_at - 0.03, held_at + 0.03)
    for seen, kept in ((False, False), (True, True)):
        monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.03, True, True))
        world.memory = {ITEM: cup}
        world.atoms(frame, held_at)
        monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.16, False, False))  # let go
        # the batch after the hand-over saw it where it was let go (in the person's hand, their
        # extent short of it): it is there, not lost
        world.last_view = View(frame, SimpleNamespace(objects=[SimpleNamespace(name=ITEM)] if seen else []))
        world.atoms(frame, held_at)
        assert (ITEM in world.memory) == kept and (world.slipped_from_hand(ITEM) is None) == kept


def test_an_item_that_slipped_from_a_closed_hand_over_furniture_is_forgotten_as_slipped(fresh_scene,
                                                                                       monkeypatch):
    robot, world = fresh_scene
    frame = robot.camera.read()
    held_at = np.array([1.0, 0.5, 0.78])  # carried over the table, just above its top
    cup = ObjectGeometry(held_at, held_at - 0.03, held_at + 0.03)
    top = np.array([1.0, 0.5, 0.375])
    table = ObjectGeometry(top, top - [0.4, 0.3, 0.375], top + [0.4, 0.3, 0.375])
    for released, kept in ((False, False), (True, True)):
        monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.03, True, True))
        world.memory = {ITEM: cup, "table_0": table}
        world.atoms(frame, held_at)
        empty = GripperState(0.16, False, False) if released else GripperState(0.0, True, False)
        monkeypatch.setattr(robot.arm, "gripper_state", lambda empty=empty: empty)
        atoms = world.atoms(frame, held_at)
        assert (("on", ITEM, "table_0") in atoms) == kept  # put down there, or slipped over it
        assert (world.slipped_from_hand(ITEM) is None) == kept


def test_a_new_view_takes_the_name_of_its_class_forgotten_in_the_same_batch():
    here = ObjectGeometry(np.array([1.0, 1.0, 0.9]), np.array([0.8, 0.8, 0.0]), np.array([1.2, 1.2, 1.8]))
    nearest = WorldModelConfig(association=AssociationConfig(mode="nearest"))
    world = PerceivedWorld(None, None, nearest)  # the person walked: seen as a new one, the old one forgotten
    world.memory = {"person_1": here, "cup_0": here}
    assert world._take_forgotten_names({"person_1"}, ["person_0", "cup_1"]) == {"person_1": "person_0"}
    assert set(world.memory) == {"person_0", "cup_0"} and world.memory["person_0"] is here
    by_name = PerceivedWorld(None, None, WorldModelConfig())
    by_name.memory = {"person_1": here}
    assert by_name._take_forgotten_names({"person_1"}, ["person_0"]) == {}


def test_the_held_item_keeps_up_with_either_renaming():
    centre = np.array([1.0, 1.0, 0.9])
    here = ObjectGeometry(centre, centre - 0.05, centre + 0.05)
    nearest = WorldModelConfig(association=AssociationConfig(mode="nearest"))
    world = PerceivedWorld(None, None, nearest, frozenset({"cup_0"}))
    world.memory, world._held = {"cup_2": here}, ("cup_2", here.centre)
    assert world._take_forgotten_names({"cup_2"}, ["cup_1"]) == {"cup_2": "cup_1"}
    assert world._held[0] == "cup_1"
    assert world._take_missing_task_names() == {"cup_1": "cup_0"}
    assert world._held[0] == "cup_0" and set(world.memory) == {"cup_0"}


def test_relocalising_between_batches_takes_a_wrong_pose_back_to_the_true_one_by_the_walls(fresh_scene):
    from vigil.perception.floor_plan import FloorPlanConfig

    robot, world = fresh_scene
    half = robot.world.config.sim.layout.room_size / 2
    true = robot.world.base_pose()
    corner = max(((sx * half, sy * half) for sx in (-1, 1) for sy in (-1, 1)),
                 key=lambda c: np.hypot(c[0] - true.position[0], c[1] - true.position[1]))
    look_at(robot, np.array([*corner, 1.0]))  # two walls in view

    def error() -> tuple[float, float]:
        o, t = robot.base.odometry(), robot.world.base_pose()
        yaw = np.arctan2(t.rotation[1, 0], t.rotation[0, 0])
        return float(np.hypot(o.x - t.position[0], o.y - t.position[1])), float(abs(o.yaw - yaw))

    o = robot.base.odometry()
    robot.base.relocalise(o.x + 0.15, o.y - 0.1, o.yaw + 0.05)  # odometry gone wrong
    world.relocalise()  # no floor plan: nothing to correct by
    assert error() == pytest.approx((np.hypot(0.15, 0.1), 0.05), abs=0.01)
    world.config = replace(world.config, floor_plan=FloorPlanConfig.square_room(2 * half))
    world.relocalise()
    shift, turn = error()
    assert shift < 0.05 and turn < 0.01


def test_sees_what_the_batch_shows_not_what_the_memory_holds_from_before(fresh_scene):
    robot, world = fresh_scene
    sim = robot.world
    sim.set_base_pose(*approach_pose(sim, ITEM))
    sim.step(5)
    look_at(robot, sim.get(ITEM).pose.position)
    assert world.sees(ITEM)
    look_at(robot, sim.get(ITEM).pose.position + np.array([0.0, 0.0, 3.0]))  # at the ceiling
    assert not world.sees(ITEM) and ITEM in world.memory  # remembered, not seen in this batch


def test_the_hand_holds_what_it_took_whatever_class_a_view_at_the_hand_gives_it(fresh_scene, monkeypatch):
    from types import SimpleNamespace

    robot, world = fresh_scene
    grip = world._gripper_point()
    spanner = ObjectGeometry(grip, grip - 0.02, grip + 0.02)
    world.memory = {"spanner_0": spanner}
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.01, True, True))
    world.took("spanner_0")
    brush = SimpleNamespace(name="brush_0", geometry=spanner)  # a brush's box over the held spanner
    world._update(SimpleNamespace(objects=[brush]), robot.camera.read(), grip)
    assert "brush_0" not in world.memory
    floor = np.r_[grip[:2], 0.0]
    box = ObjectGeometry(floor + [0, 0, 0.2], floor - [0.2, 0.2, 0.0], floor + [0.2, 0.2, 0.4])
    world.memory[TOOLBOX] = box
    over = SimpleNamespace(name=TOOLBOX, geometry=spanner)  # a toolbox's box over the held spanner
    world._update(SimpleNamespace(objects=[over]), robot.camera.read(), grip)
    assert world.memory[TOOLBOX] is box  # the toolbox stays where it was seen
    world.memory["spanner_0"] = ObjectGeometry(grip, grip - [0.15, 0.02, 0.02], grip + [0.15, 0.02, 0.02])
    end = grip + [0.12, 0.0, 0.0]
    head = SimpleNamespace(name=TOOLBOX, geometry=ObjectGeometry(end, end - 0.02, end + 0.02))
    world._update(SimpleNamespace(objects=[head]), robot.camera.read(), grip)
    assert world.memory[TOOLBOX] is box  # nor a box over the held tool's far end, away from the hand
    below = box.shifted(np.array([0.0, 0.0, grip[2] - box.high[2]]))  # the tool held over the toolbox
    world._update(SimpleNamespace(objects=[SimpleNamespace(name=TOOLBOX, geometry=below)]),
                  robot.camera.read(), grip)
    assert world.memory[TOOLBOX] is not box  # a view reaching the hand, larger than what it holds
    world.memory["brush_0"] = spanner  # however it got there, the hand holds one item: the one it took
    held = {a[2] for a in world.atoms(robot.camera.read(), grip) if a[:2] == ("holding", ROBOT)}
    assert held == {"spanner_0"}


def test_a_task_named_instance_the_memory_lost_is_the_one_of_its_class_seen_elsewhere(fresh_scene):
    robot, _ = fresh_scene
    config = WorldModelConfig(association=AssociationConfig(mode="nearest"))
    world = PerceivedWorld(robot, Perception(SimDetector(), load_perception_config("perception/monitor")),
                           config, frozenset({"person_0", "cup_0"}))
    middle = np.array([2.0, 2.0, 0.8])
    elsewhere = ObjectGeometry(middle, middle - [0.2, 0.2, 0.8], middle + [0.2, 0.2, 0.9])
    world.memory = {"person_1": elsewhere, "person_2": elsewhere.shifted(np.array([0.0, 2.0, 0.0])),
                    "cup_3": elsewhere}
    assert world._take_missing_task_names() == {"person_1": "person_0", "cup_3": "cup_0"}
    assert set(world.memory) == {"person_0", "person_2", "cup_0"}
    assert world._take_missing_task_names() == {}  # nothing named is missing now


def test_an_unseen_object_below_the_camera_steeper_than_the_detector_sees_is_kept(fresh_scene):
    robot, world = fresh_scene
    sim = robot.world
    sim.get(ITEM).set_pose(Pose(sim.get(ITEM).pose.position + [20.0, 0.0, 0.0]))  # nowhere near
    base = robot.base.odometry()
    ahead = np.array([np.cos(base.yaw), np.sin(base.yaw), 0.0])

    def kept(distance: float, config: WorldModelConfig) -> bool:
        point = np.array([base.x, base.y, 0.03]) + distance * ahead  # on the floor, in front of the base
        world.config, world.memory = config, {ITEM: ObjectGeometry(point, point - 0.03, point + 0.03)}
        look_at(robot, point)
        world.perceive()
        return ITEM in world.memory

    steep = WorldModelConfig(max_detection_depression_deg=52.0)
    assert kept(0.6, steep)  # 60 degrees below the horizon: the learned detector misses it there
    assert not kept(1.6, steep)  # 35 degrees: it would have been seen
    assert not kept(0.6, WorldModelConfig())  # a detector trusted at every angle forgets it


def test_a_robot_that_took_an_item_off_the_floor_stays_close_to_the_floor_until_the_hand_opens(fresh_scene,
                                                                                                monkeypatch):
    robot, world = fresh_scene
    base = robot.base.odometry()
    spot = np.array([base.x, base.y, 0.03]) + 0.5 * np.array([np.cos(base.yaw), np.sin(base.yaw), 0.0])
    world.memory = {ITEM: ObjectGeometry(spot, spot - 0.03, spot + 0.03)}
    frame, hand = robot.camera.read(), spot + [0.0, 0.0, 0.9]
    assert ("close_to", ROBOT, "floor_0") in world.atoms(frame, hand)  # by the cup lying there
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.03, True, True))
    world.took(ITEM)
    world.memory[ITEM] = ObjectGeometry(hand, hand - 0.03, hand + 0.03)  # lifted: on nothing now
    atoms = world.atoms(frame, hand)
    assert ("holding", ROBOT, ITEM) in atoms and ("close_to", ROBOT, "floor_0") in atoms
    monkeypatch.setattr(robot.arm, "gripper_state", lambda: GripperState(0.16, False, False))
    world.memory = {}
    world.atoms(frame, hand)  # the hand opened
    assert ("close_to", ROBOT, "floor_0") not in world.atoms(frame, hand)
