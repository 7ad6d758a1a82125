"""Where a shut lid's handle and hinge are, from a container's extent, and the handle's way round."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.monitor.lid import LidConfig, footprint, shut_lid
from vigil.perception.localisation import ObjectGeometry

pytestmark = pytest.mark.fast


def _box(length: float, width: float, height: float, yaw_deg: float) -> ObjectGeometry:
    """The axis-aligned extent of a box turned by `yaw_deg`, with its long axis."""
    yaw = np.radians(yaw_deg)
    along, across = np.array([np.cos(yaw), np.sin(yaw)]), np.array([-np.sin(yaw), np.cos(yaw)])
    corners = [sx * length / 2 * along + sy * width / 2 * across for sx in (-1, 1) for sy in (-1, 1)]
    points = np.array([[*c, z] for c in corners for z in (0.0, height)]) + [1.0, 2.0, 0.0]
    return ObjectGeometry(points.mean(axis=0), points.min(axis=0), points.max(axis=0), np.r_[along, 0.0])


@pytest.mark.parametrize("yaw_deg", [0.0, 5.0, -7.0, 90.0, 93.0])
def test_the_footprint_of_a_turned_box_is_recovered_from_its_extent_and_axis(yaw_deg):
    middle, along, width = footprint(_box(0.44, 0.26, 0.216, yaw_deg), axis_trust_deg=15.0)
    assert width == pytest.approx(0.26, abs=1e-6)
    assert middle == pytest.approx([1.0, 2.0])
    assert abs(along @ [np.cos(np.radians(yaw_deg)), np.sin(np.radians(yaw_deg))]) == pytest.approx(1.0)


def test_the_handle_is_on_the_side_facing_the_robot_and_turns_up_round_the_hinge():
    c = LidConfig()
    g = _box(0.44, 0.26, 0.216, 5.0)
    robot = np.array([1.0, 1.0])  # on the -y side
    lid = shut_lid(g, robot, c)
    assert lid.toward[1] < -0.99  # from the hinge towards the robot
    assert lid.handle[1] < g.middle[1] < lid.hinge[1]
    assert lid.handle[2] == pytest.approx(0.216 - c.handle_height / 2)
    radius = np.linalg.norm(lid.handle - lid.hinge)
    out, up = (lid.handle - lid.hinge)[:2] @ lid.toward[:2], lid.handle[2] - lid.hinge[2]
    upright = lid.handle_at(np.pi / 2)  # a quarter turn: over the hinge, as high as the handle was out
    assert upright[:2] == pytest.approx(lid.hinge[:2] - up * lid.toward[:2], abs=1e-9)
    assert upright[2] == pytest.approx(lid.hinge[2] + out)
    arc = lid.arc(0.0, 105.0, 10.0)
    assert len(arc) == 12 and arc[0] == pytest.approx(lid.handle)
    assert arc[-1] == pytest.approx(lid.handle_at(np.radians(105)))
    assert all(np.linalg.norm(p - lid.hinge) == pytest.approx(radius) for p in arc)
    assert shut_lid(g, np.array([1.0, 3.0]), c).toward[1] > 0.99  # seen from the other side


def test_a_principal_axis_far_from_the_extent_s_long_side_is_not_trusted():
    g = _box(0.44, 0.26, 0.216, 0.0)
    skewed = ObjectGeometry(g.centre, g.low, g.high, np.array([0.64, 0.77, 0.0]))  # a partial view's spread
    _, along, width = footprint(skewed, axis_trust_deg=15.0)
    assert along == pytest.approx([1.0, 0.0]) and width == pytest.approx(0.26)


def test_seen_from_the_hinge_side_the_handle_is_at_the_far_edge_and_rises_towards_the_robot():
    c = LidConfig()
    g = _box(0.44, 0.26, 0.216, 0.0)
    robot = np.array([1.0, 1.0])  # on the -y side, by the hinge
    lid = shut_lid(g, robot, c, far=True)
    assert lid.hinge[1] < g.middle[1] < lid.handle[1]
    assert lid.handle_at(np.radians(80))[1] < lid.handle[1]  # swung up and over, towards the robot
