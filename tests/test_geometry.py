"""Rigid transforms and camera projection."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.hal import Intrinsics, Pose
from vigil.hal.geometry import rpy_to_quat, slerp, yaw_of

pytestmark = pytest.mark.fast


def test_pose_composition_and_inverse_round_trip():
    rng = np.random.default_rng(0)
    for _ in range(20):
        a = Pose.from_xyz_rpy(rng.normal(size=3), rng.uniform(-np.pi, np.pi, 3))
        b = Pose.from_xyz_rpy(rng.normal(size=3), rng.uniform(-np.pi, np.pi, 3))
        points = rng.normal(size=(5, 3))
        assert np.allclose((a @ b).apply(points), a.apply(b.apply(points)))
        assert np.allclose((a.inverse() @ a).matrix(), np.eye(4), atol=1e-9)
        assert np.allclose(Pose.from_matrix(a.matrix()).matrix(), a.matrix(), atol=1e-9)


def test_pose_rejects_bad_input():
    with pytest.raises(ValueError, match="position must be 3 finite numbers"):
        Pose([0.0, np.nan, 0.0])
    with pytest.raises(ValueError, match="quaternion must not be zero"):
        Pose([0, 0, 0], [0, 0, 0, 0])


def test_projection_and_unprojection_are_inverse():
    k = Intrinsics.from_fovy(320, 240, np.deg2rad(45))
    u, v, depth = np.array([10.0, 160.0, 300.0]), np.array([5.0, 120.0, 230.0]), np.array([0.5, 2.0, 7.0])
    uv = k.project(k.unproject(u, v, depth))
    assert np.allclose(uv, np.stack([u, v], axis=-1))
    assert k.project(np.array([0.0, 0.0, 1.0])) == pytest.approx([160.0, 120.0])


def test_slerp_turns_at_an_even_rate_along_the_shortest_way():
    start = rpy_to_quat(0.0, 0.0, 0.0)
    end = -rpy_to_quat(0.0, 0.0, 1.2)  # the same turn, written with the other sign
    for t in (0.0, 0.25, 0.5, 1.0):
        q = slerp(start, end, t)
        assert np.linalg.norm(q) == pytest.approx(1.0)
        assert yaw_of(q) == pytest.approx(1.2 * t)
