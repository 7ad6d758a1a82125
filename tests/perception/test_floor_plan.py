"""Re-localisation against the floor plan: wall points seen from a drifted pose give back the
correction to the true pose; what the walls do not observe stays unchanged; bad matches are refused."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.config import ConfigError
from vigil.hal.geometry import Pose
from vigil.perception.floor_plan import Correction, FloorPlanConfig, fit_correction, wall_points

from .conftest import square_frame

pytestmark = pytest.mark.fast

ROOM = FloorPlanConfig.square_room(6.0)
rng = np.random.default_rng(0)


def on_walls(count: int, walls: tuple[int, ...]) -> np.ndarray:
    """Noisy points on the given walls of ROOM (0: x = 3, 1: y = 3)."""
    points = []
    for wall in walls:
        along = rng.uniform(-2.5, 2.5, count)
        across = 3.0 + rng.normal(0.0, 0.01, count)
        points.append(np.stack([across, along], 1) if wall == 0 else np.stack([along, across], 1))
    return np.concatenate(points)


def as_seen_from_drift(points: np.ndarray, robot: np.ndarray, shift: np.ndarray, turn: float) -> np.ndarray:
    """Where a robot whose estimate is off by (shift, turn) about `robot` places true points."""
    c, s = np.cos(turn), np.sin(turn)
    return (points - robot) @ np.array([[c, -s], [s, c]]).T + robot + shift


def test_two_walls_give_back_the_drift():
    robot = np.array([0.5, -0.4])
    seen = as_seen_from_drift(on_walls(400, (0, 1)), robot, np.array([0.12, -0.08]), np.deg2rad(4.0))
    estimate = robot + np.array([0.12, -0.08])
    fix = fit_correction(seen, estimate, ROOM)
    assert fix is not None and fix.points > 700
    corrected = fix.apply(Pose.from_xyz_rpy((*estimate, 0.0), (0.0, 0.0, np.deg2rad(4.0))))
    assert np.linalg.norm(corrected.position[:2] - robot) < 0.02
    yaw = np.arctan2(corrected.rotation[1, 0], corrected.rotation[0, 0])
    assert abs(np.rad2deg(yaw)) < 0.3


def test_one_wall_fixes_the_turn_and_the_shift_across_it_only():
    robot = np.array([0.0, 0.0])
    seen = as_seen_from_drift(on_walls(600, (0,)), robot, np.array([0.1, 0.1]), np.deg2rad(-3.0))
    fix = fit_correction(seen, robot + [0.1, 0.1], ROOM)
    assert fix is not None
    assert abs(fix.shift[0] + 0.1) < 0.02 and abs(fix.shift[1]) < 0.02  # along the wall: unobserved
    assert abs(np.rad2deg(fix.turn) - 3.0) < 0.3


def test_too_few_points_or_too_large_a_correction_is_refused():
    assert fit_correction(on_walls(50, (0,)), np.zeros(2), ROOM) is None
    assert fit_correction(on_walls(500, (0,)), np.zeros(2), FloorPlanConfig()) is None  # no walls
    far = as_seen_from_drift(on_walls(400, (0, 1)), np.zeros(2), np.array([0.25, 0.0]), 0.0)
    assert fit_correction(far, np.zeros(2), ROOM) is not None
    assert fit_correction(far, np.zeros(2), FloorPlanConfig.square_room(6.0, max_shift=0.1)) is None


def test_wall_points_keep_the_height_band_and_a_correction_moves_poses():
    frame = square_frame(top=0.8)  # a floor 1 m below a camera at 1 m, a block 0.2 m tall
    block = wall_points(frame, FloorPlanConfig(band=(0.1, 0.5), stride=1))
    assert len(block) == 40 * 40 and np.all(np.abs(block) < 0.5)
    assert len(wall_points(frame, FloorPlanConfig(band=(1.5, 2.5)))) == 0
    turn = Correction(np.array([1.0, 0.0]), np.pi / 2, np.zeros(2), 0)
    moved = turn.apply(Pose.from_xyz_rpy((1.0, 0.0, 0.5), (0.0, 0.0, 0.0)))
    assert np.allclose(moved.position, [1.0, 1.0, 0.5]) and np.allclose(moved.rotation[:2, 0], [0.0, 1.0])


def test_a_wall_that_is_not_a_segment_is_named():
    with pytest.raises(ConfigError, match="floor_plan.walls"):
        FloorPlanConfig(walls=((1.0, 1.0, 1.0, 1.0),))
