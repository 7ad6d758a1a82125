"""The simulated world: resets, ground-truth relations, segmentation labels, drops."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.hal import load_robot_config, make_robot
from vigil.hal.language import LANGUAGE_OBJECTS
from vigil.hal.motions import pick_from_above
from vigil.hal.sim.ground_truth import ground_truth
from vigil.hal.sim.robot_model import from_sapien
from vigil.hal.sim.staging import approach_pose, top_down_grasp


@pytest.fixture(scope="module")
def robot():
    config = load_robot_config("backend/sim", {"sim.seed": 3, "sim.layout.require": ["cup"]})
    made = make_robot(config).connect()
    yield made
    made.close()


def test_reset_reproduces_object_poses(robot):
    world = robot.world
    world.reset(21)
    first = {n: p.position.copy() for n, p in ground_truth(world).poses.items()}
    world.reset(4)
    world.reset(21)
    second = {n: p.position for n, p in ground_truth(world).poses.items()}
    assert first.keys() == second.keys()
    for name in first:
        assert np.allclose(first[name], second[name], atol=2e-3), name


def test_every_placed_object_rests_on_or_inside_its_support(robot):
    for seed in range(6):
        layout = robot.world.reset(seed)
        truth = ground_truth(robot.world)
        for placement in layout.movables:
            relation = "inside" if placement.region < 0 else "on"
            assert (relation, placement.name, placement.support) in truth.relations, (seed, placement)


def test_segmentation_labels_are_classes_of_the_language(robot):
    robot.world.reset(2)
    labels = set()
    for pan in np.linspace(-2.6, 2.6, 7):
        robot.pan_tilt.set_angles(pan, -0.3)
        labels |= set(robot.camera.read().labels.values())
    assert labels - {"robot", "wall"} <= set(LANGUAGE_OBJECTS)
    assert {"floor", "table", "shelf"} <= labels


def test_released_object_drops_to_a_support(robot):
    world = robot.world
    world.reset(11)
    world.set_base_pose(*approach_pose(world, "cup_0"))
    base_pose = robot.base.odometry().pose()
    grasp = base_pose.inverse() @ top_down_grasp(world, "cup_0")
    assert pick_from_above(robot, grasp, base_pose, lift=0.15).holding
    assert ("holding", "robot", "cup_0") in ground_truth(robot.world).relations
    robot.world.grasp.release()
    robot.sleep(1.5)
    truth = ground_truth(robot.world)
    assert truth.held is None
    assert truth.support_of("cup_0") is not None


def test_unknown_object_names_the_valid_ones(robot):
    with pytest.raises(ValueError, match="unknown object 'unicorn_0'; objects in this world: table_0"):
        robot.world.get("unicorn_0")


def _footprint_inside(world, name: str, support: str) -> bool:
    obj, furniture = world.get(name), world.objects[support]
    low, high = obj.spec.bounds()
    corners = [obj.pose.apply(np.array([x, y, 0.0])) for x in (low[0], high[0]) for y in (low[1], high[1])]
    local = np.array([furniture.pose.inverse().apply(c) for c in corners])[:, :2]
    s_low, s_high = furniture.spec.bounds()
    return bool(np.all(local > s_low[:2]) and np.all(local < s_high[:2]))


def _clearance(world, name: str, layout) -> float:
    """The smallest gap between the (x, y) extents of `name` and any other movable."""
    def extent(n):
        obj = world.get(n)
        low, high = obj.spec.bounds()
        corners = obj.pose.apply(
            np.array([[x, y, 0.0] for x in (low[0], high[0]) for y in (low[1], high[1])]))
        return corners[:, :2].min(axis=0), corners[:, :2].max(axis=0)

    low, high = extent(name)
    gaps = []
    for p in layout.movables:
        if p.name != name:
            o_low, o_high = extent(p.name)
            gaps.append(float(np.max(np.maximum(o_low - high, low - o_high))))
    return min(gaps)


def test_a_pushed_object_moves_and_stays_whole_on_its_support(robot):
    from vigil.hal.sim.faults import push_aside

    world = robot.world
    rng = np.random.default_rng(0)
    moved = 0
    for seed in range(4):
        layout = world.reset(seed)
        for placement in [p for p in layout.movables if p.region >= 0]:
            start = world.get(placement.name).pose.position.copy()
            shift = push_aside(world, placement.name, 0.12, rng)
            assert _footprint_inside(world, placement.name, placement.support), (seed, placement)
            if np.linalg.norm(shift) > 0:
                moved += 1
                assert np.linalg.norm(world.get(placement.name).pose.position[:2] - start[:2]) > 0.08
                assert _clearance(world, placement.name, layout) > 0.07, (seed, placement)
        robot.sleep(0.5)
        truth = ground_truth(world)
        for placement in [p for p in layout.movables if p.region >= 0]:
            assert ("on", placement.name, placement.support) in truth.relations, (seed, placement)
    assert moved >= 8


def _robot_contacts(world, name: str) -> list[tuple[str, str]]:
    pairs = []
    for contact in world.scene.get_contacts():
        a, b = (body.entity.name for body in contact.bodies)
        if name in (a, b) and any(np.linalg.norm(p.impulse) > 0 for p in contact.points):
            pairs.append((a, b))
    robot_links = {link.name for link in world.robot.articulation.get_links()}
    return [p for p in pairs if robot_links & set(p)]


def test_a_held_object_pressed_into_the_hand_does_not_push_the_robot(robot):
    from vigil.hal.geometry import Pose

    world = robot.world
    world.reset(11)
    world.set_base_pose(*approach_pose(world, "cup_0"))
    hand = from_sapien(world.robot.links["hand_link"].entity_pose)
    cup = world.get("cup_0")
    world.grasp.attach(cup, cup.pose @ Pose((0.0, 0.0, 0.06)))  # held 6 cm back: into the palm
    world.step(30)
    assert _robot_contacts(world, "cup_0") == []
    after = from_sapien(world.robot.links["hand_link"].entity_pose)
    assert np.linalg.norm(after.position - hand.position) < 0.01  # the arm held its pose
    pressed = cup.pose
    world.grasp.release()
    cup.set_pose(pressed)
    world.step(1)
    assert _robot_contacts(world, "cup_0") != []  # solid to the robot again once let go


def test_a_hand_closed_on_the_lid_handle_turns_the_lid_and_leaves_it_where_it_lets_go():
    from vigil.hal.geometry import Pose
    from vigil.hal.motions import top_down_grasp_pose
    from vigil.hal.sim.objects import TOOLBOX_HINGE

    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": 6231})).connect()
    try:
        world = robot.world
        toolbox = world.objects["toolbox_0"].pose
        side = toolbox.rotation[:2, 1]  # the handle is on the lid's -y edge, the hinge along +y
        world.set_base_pose(*(toolbox.position[:2] - 0.5 * side), float(np.arctan2(side[1], side[0])))
        hinge = toolbox.apply(np.array(TOOLBOX_HINGE))

        def hand_to(point: np.ndarray) -> None:
            pose = top_down_grasp_pose(point, point[2] - 0.01, point[2] + 0.01, toolbox.rotation[:, 1])
            robot.arm.move_joints(robot.arm.inverse_kinematics(world.base_pose().inverse() @ pose,
                                                               robot.arm.joint_positions()))

        handle = world.lid.handle_pose().position
        hand_to(handle + [0.0, 0.0, 0.12])  # above it, the pads clear of it
        assert not robot.arm.close_gripper().holding  # nothing between the pads
        robot.arm.open_gripper()
        hand_to(handle)
        assert robot.arm.close_gripper().holding
        for deg in (30, 60, 90):  # round the hinge's axis (x of the toolbox), the handle rising
            turn = Pose.from_xyz_rpy((0, 0, 0), (-np.radians(deg), 0, 0)).rotation
            hand_to(hinge + toolbox.rotation @ turn @ toolbox.rotation.T @ (handle - hinge))
            assert np.degrees(world.lid_angle()) == pytest.approx(deg, abs=2.0)
        robot.arm.open_gripper()
        world.step(50)
        assert not robot.arm.gripper_state().holding
        assert np.degrees(world.lid_angle()) == pytest.approx(90.0, abs=2.0)
    finally:
        robot.close()


def test_the_minimal_shader_renders_the_same_depth_and_segmentation_as_the_default():
    frames = {}
    for shader in ("default", "minimal"):
        overrides = {"sim.seed": 3, "sim.shader": shader, "camera.width": 84, "camera.height": 84}
        with make_robot(load_robot_config("backend/sim", overrides)) as made:
            made.world.reset(2)
            made.pan_tilt.set_angles(0.4, -0.3)
            frames[shader] = made.camera.read()
    default, minimal = frames["default"], frames["minimal"]
    same = default.segmentation == minimal.segmentation
    assert same.mean() > 0.99
    assert set(minimal.labels.values()) == set(default.labels.values())
    both = same & (default.depth > 0) & (minimal.depth > 0)
    assert np.abs(default.depth[both] - minimal.depth[both]).max() < 0.002  # mm steps
    assert minimal.rgb.std() > 10  # lit, not blank
