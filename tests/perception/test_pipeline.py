"""The pipeline on frames rendered from the SAPIEN world, with the simulator's detector."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.hal import load_robot_config, make_robot
from vigil.hal.sim.ground_truth import ground_truth
from vigil.hal.sim.robot_model import HEAD_JOINTS
from vigil.hal.sim.staging import approach_pose, look_at
from vigil.perception.pipeline import Perception, box_lateral, load_perception_config
from vigil.perception.relations import Viewpoint
from vigil.perception.sim_detector import SimDetector


@pytest.fixture(scope="module")
def frames():
    config = load_robot_config("backend/sim", {"sim.seed": 3, "sim.layout.require": ["cup"]})
    robot = make_robot(config).connect()
    world = robot.world
    world.reset(100)
    x, y, yaw = approach_pose(world, "cup_0")
    world.set_base_pose(x - 0.9 * np.cos(yaw), y - 0.9 * np.sin(yaw), yaw)
    world.robot.teleport(HEAD_JOINTS, look_at(world, world.objects["cup_0"].pose.position))
    world.step(1)
    batch = [robot.camera.read() for _ in range(10)]
    support = ground_truth(world).support_of("cup_0")
    robot.close()
    return batch, support


def test_detector_interface_on_a_rendered_frame(frames):
    batch, _ = frames
    detector = SimDetector()
    per_frame = [detector.detect(frame) for frame in batch]
    assert "cup" in {d.label for detections in per_frame for d in detections}
    for d in per_frame[0]:
        x0, y0, x1, y1 = d.box
        assert 0 <= x0 < x1 <= 320 and 0 <= y0 < y1 <= 240 and 0.0 <= d.score <= 1.0


def test_cup_is_found_on_its_support(frames):
    batch, support = frames
    perceived = Perception(SimDetector(), load_perception_config()).perceive(batch)
    cup = next(o for o in perceived.objects if o.label == "cup")
    assert perceived.state.holds("Found", "cup")
    furniture = support.rsplit("_", 1)[0]
    holder = next(o for o in perceived.objects if o.label == furniture)
    assert perceived.state.holds("On", cup.name, holder.name)
    assert 0.3 < perceived.state.confidence("Found", "cup") <= 1.0


def test_a_frame_without_depth_is_refused(frames):
    import dataclasses

    batch, _ = frames
    flat = dataclasses.replace(batch[0], depth=np.zeros_like(batch[0].depth))
    with pytest.raises(ValueError, match="no valid depth"):
        Perception(SimDetector()).perceive([flat])


def test_the_box_spans_across_the_view_what_its_object_covers(frames):
    batch, _ = frames
    perception = Perception(SimDetector(), load_perception_config())
    cup = next(o for o in perception.locate(batch, perception.detect(batch)) if o.label == "cup")
    view = Viewpoint.from_camera(batch[-1].pose)
    low, high = box_lateral(cup, batch[-1], view)
    x0, _, x1, _ = cup.detection.box
    depth = float(np.median(batch[-1].depth[cup.mask & (batch[-1].depth > 0)]))
    assert high - low == pytest.approx((x1 - x0) * depth / batch[-1].intrinsics.fx, rel=0.02)
    assert low <= view.lateral(cup.geometry.middle) <= high


class _FurnitureAsCup(SimDetector):
    """Reports every piece of furniture as a cup too: a box over a table labelled 'cup'."""

    def detect(self, frame):
        import dataclasses

        found = super().detect(frame)
        return found + [dataclasses.replace(d, label="cup") for d in found if d.label in ("table", "shelf")]


class _CupAsPerson(SimDetector):
    """Reports the cup as a person too: a person's box over the item in the robot's hand."""

    def detect(self, frame):
        import dataclasses

        found = super().detect(frame)
        return found + [dataclasses.replace(d, label="person") for d in found if d.label == "cup"]


def test_a_view_smaller_than_its_class_can_be_is_dropped(frames):
    import dataclasses

    batch, _ = frames
    config = load_perception_config()
    unlimited = Perception(_CupAsPerson(), config)
    assert any(o.label == "person" and float(np.max(o.geometry.size)) < 0.2
               for o in unlimited.locate(batch, unlimited.detect(batch)))  # the cup, as a person
    limited = Perception(_CupAsPerson(), dataclasses.replace(config, localisation=dataclasses.replace(
        config.localisation, min_size={"person": 0.25})))
    located = limited.locate(batch, limited.detect(batch))
    assert all(float(np.max(o.geometry.size)) >= 0.25 for o in located if o.label == "person")
    assert any(o.label == "cup" for o in located)


def test_a_view_larger_than_its_class_can_be_is_dropped(frames):
    import dataclasses

    batch, _ = frames
    config = load_perception_config()
    unlimited = Perception(_FurnitureAsCup(), config)
    cups = [o for o in unlimited.locate(batch, unlimited.detect(batch)) if o.label == "cup"]
    assert max(float(np.max(o.geometry.size)) for o in cups) > 0.5  # the furniture's box, as a cup
    limited_config = dataclasses.replace(config, localisation=dataclasses.replace(
        config.localisation, max_size={"cup": 0.16}))
    limited = Perception(_FurnitureAsCup(), limited_config)
    kept = [o for o in limited.locate(batch, limited.detect(batch)) if o.label == "cup"]
    assert len(kept) == 1 and float(np.max(kept[0].geometry.size)) <= 0.16  # the real cup only
