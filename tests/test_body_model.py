"""The self filter's robot model: ray casting of its primitives, forward kinematics of its links
and the pixels it marks as the robot, on constructed geometry."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vigil.hal.body_model import BodyModel, BodyShape, BodyState
from vigil.hal.config import BodyFilterConfig
from vigil.hal.geometry import Pose
from vigil.hal.types import Frame, Intrinsics

pytestmark = pytest.mark.fast

URDF = """<robot name="probe">
  <link name="base_link"/>
  <joint name="swing" type="revolute">
    <parent link="base_link"/><child link="paddle"/><origin xyz="0 0 1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <link name="paddle">
    <visual><origin xyz="0.3 0 0"/><geometry><box size="0.2 0.2 0.2"/></geometry></visual>
  </link>
</robot>
"""
INTRINSICS = Intrinsics.from_fovy(160, 120, np.deg2rad(45.0))
# optical frame 3 m above the paddle's rest position, looking straight down
ABOVE = Pose.from_matrix(np.array([[1.0, 0, 0, 0.3], [0, -1.0, 0, 0], [0, 0, -1.0, 3.0], [0, 0, 0, 1]]))
CENTRE = (60, 80)  # row, column of the pixel on the optical axis


def shape(kind: str, size: tuple[float, ...], origin: Pose | None = None) -> BodyShape:
    return BodyShape("link", kind, size, (origin or Pose()).matrix())


@pytest.mark.parametrize("made, expected", [
    (shape("box", (0.1, 0.1, 0.1)), 0.9),
    (shape("cylinder", (0.1, 0.2)), 0.8),  # along the ray: its end cap
    (shape("cylinder", (0.1, 0.2), Pose.from_xyz_rpy([0, 0, 0], [0, np.pi / 2, 0])), 0.9),  # its side
    (shape("sphere", (0.1,)), 0.9),
])
def test_a_ray_enters_each_primitive_at_its_near_surface(made, expected):
    """Rays from 1 m in front of the shape's centre, straight at it and well beside it."""
    rays = np.array([[0.0, 0.0, 1.0], [0.5, 0.0, 1.0]])
    start = -made.origin[:3, :3].T @ np.array([0.0, 0.0, 1.0])
    entry = made.entry_depth(start, rays @ made.origin[:3, :3])
    assert entry[0] == pytest.approx(expected)
    assert np.isinf(entry[1])


@pytest.fixture
def paddle(tmp_path):
    urdf = tmp_path / "probe.urdf"
    urdf.write_text(URDF)
    joints = {"swing": 0.0}
    model = BodyModel(urdf, BodyFilterConfig(links=("paddle",), margin=0.02),
                      lambda: BodyState(Pose(), joints))
    return model, joints


def test_the_model_depth_is_the_paddles_top_face_where_kinematics_put_it(paddle):
    model, joints = paddle
    depth = model.depth_image(ABOVE, INTRINSICS)
    assert depth[CENTRE] == pytest.approx(3.0 - 1.1)
    assert np.isfinite(depth).sum() == pytest.approx((0.2 * INTRINSICS.fx / 1.9) ** 2, rel=0.15)
    joints["swing"] = np.pi / 2  # the paddle swings to (0, 0.3, 1), away from the optical axis
    assert np.isinf(model.depth_image(ABOVE, INTRINSICS)[CENTRE])


def test_the_mask_keeps_what_lies_in_front_of_the_robot_out(paddle):
    model, _ = paddle
    measured = np.full((INTRINSICS.height, INTRINSICS.width), 3.0, dtype=np.float32)
    measured[np.isfinite(model.depth_image(ABOVE, INTRINSICS))] = 1.9  # the paddle itself
    measured[58:62, 78:82] = 1.8  # something held 10 cm above it
    measured[54:56, 74:76] = 0.0  # no return
    body = model.mask(ABOVE, INTRINSICS, measured)
    assert body[CENTRE[0] + 5, CENTRE[1] + 5] and body[54, 74]
    assert not body[58:62, 78:82].any()
    assert not body[0, 0]  # the floor around
    frame = Frame(np.zeros((*measured.shape, 3), np.uint8), measured, INTRINSICS, 0.0, ABOVE, body=body)
    assert np.array_equal(frame.scene_pixels(), ~body)
    assert dataclasses.replace(frame, body=None).scene_pixels().all()  # no self filter: every pixel


def test_unknown_links_and_missing_joint_values_are_clear_errors(paddle, tmp_path):
    model, _ = paddle
    with pytest.raises(ValueError, match=r"body_filter.links: \['gripper'\] are not links"):
        BodyModel(tmp_path / "probe.urdf", BodyFilterConfig(links=("gripper",)), model.read_state)
    with pytest.raises(ValueError, match=r"no value for joints \['swing'\]"):
        model.link_poses(BodyState(Pose(), {}))
