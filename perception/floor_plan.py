"""Re-localisation against a floor plan: the depth points a frame shows near the plan's walls are
matched to those walls and the planar correction (shift and turn of the estimated pose) that puts
them on the walls is fitted by robust least squares, as a scan matcher against a known map does.
A correction needs enough points on the walls; along a single wall only the shift across it and
the turn are observed, so the shift along it stays zero."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vigil.config import check
from vigil.hal.geometry import Pose
from vigil.hal.types import Frame


@dataclass(frozen=True)
class FloorPlanConfig:
    # wall segments (x0, y0, x1, y1) in the map frame, m; none: no re-localisation
    walls: tuple[tuple[float, float, float, float], ...] = ()
    band: tuple[float, float] = (0.05, 2.5)  # m above the floor where points may lie on a wall
    match_distances: tuple[float, ...] = (0.3, 0.15, 0.08)  # m from a wall, one per fitting round
    huber: float = 0.03  # m; residuals beyond this weigh less (depth noise, what stands by the wall)
    stride: int = 4  # pixels between the points taken
    min_points: int = 150  # matched points a correction needs
    max_shift: float = 0.5  # m; a larger correction is taken for a wrong match and refused
    max_turn_deg: float = 10.0

    def __post_init__(self) -> None:
        for wall in self.walls:
            check(len(wall) == 4 and np.hypot(wall[2] - wall[0], wall[3] - wall[1]) > 0,
                  f"floor_plan.walls: {wall} is not a segment (x0, y0, x1, y1) of non-zero length")
        check(self.band[0] < self.band[1], f"floor_plan.band: {self.band} needs low < high")
        check(len(self.match_distances) >= 1 and all(d > 0 for d in self.match_distances),
              "floor_plan.match_distances: need at least one distance > 0")
        check(self.stride >= 1 and self.min_points >= 3, "floor_plan: need stride >= 1 and min_points >= 3")

    @classmethod
    def square_room(cls, size: float, **values) -> FloorPlanConfig:
        """The four walls of a square room of side `size` centred on the map's origin."""
        h = size / 2
        return cls(walls=((h, -h, h, h), (h, h, -h, h), (-h, h, -h, -h), (-h, -h, h, -h)), **values)


@dataclass(frozen=True)
class Correction:
    """A planar rigid correction about `pivot`: p -> R(turn) (p - pivot) + pivot + shift."""

    shift: np.ndarray  # (2,) m
    turn: float  # rad
    pivot: np.ndarray  # (2,) m
    points: int  # wall points it was fitted on

    def apply(self, pose: Pose) -> Pose:
        """The pose moved by the correction (a frame's or the base's)."""
        c, s = np.cos(self.turn), np.sin(self.turn)
        turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        position = pose.position.copy()
        position[:2] = turn[:2, :2] @ (position[:2] - self.pivot) + self.pivot + self.shift
        matrix = pose.matrix().copy()
        matrix[:3, :3] = turn @ matrix[:3, :3]
        matrix[:3, 3] = position
        return Pose.from_matrix(matrix)


def wall_points(frame: Frame, config: FloorPlanConfig) -> np.ndarray:
    """(N, 2) floor-plane positions of the frame's depth points within the height band."""
    taken = np.zeros(frame.depth.shape, dtype=bool)
    taken[::config.stride, ::config.stride] = True
    points = frame.points_world(taken & frame.scene_pixels())  # not the robot's own pixels
    inside = (points[:, 2] >= config.band[0]) & (points[:, 2] <= config.band[1])
    return points[inside, :2]


def _lines(walls: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit normals (K, 2) and offsets (K,) of the walls' lines: n . p = d."""
    direction = walls[:, 2:] - walls[:, :2]
    length = np.linalg.norm(direction, axis=1)[:, None]
    normals = np.stack([-direction[:, 1], direction[:, 0]], axis=1) / length
    return normals, np.einsum("kj,kj->k", normals, walls[:, :2])


def _segment_distance(points: np.ndarray, walls: np.ndarray) -> np.ndarray:
    """(N, K) distance from each point to each wall segment."""
    a, b = walls[None, :, :2], walls[None, :, 2:]
    ab = b - a
    t = np.clip(np.einsum("nkj,nkj->nk", points[:, None] - a, ab) / np.einsum("nkj,nkj->nk", ab, ab), 0, 1)
    return np.linalg.norm(points[:, None] - (a + t[..., None] * ab), axis=2)


def fit_correction(points: np.ndarray, pivot: np.ndarray, config: FloorPlanConfig) -> Correction | None:
    """The correction that puts `points` (seen from the estimated pose at `pivot`) on the walls;
    None with too few matched points or a correction too large to trust."""
    walls = np.asarray(config.walls, dtype=np.float64)
    if len(walls) == 0 or len(points) < config.min_points:
        return None
    normals, offsets = _lines(walls)
    shift, turn, matched = np.zeros(2), 0.0, 0
    for distance in config.match_distances:
        moved = _moved(points, pivot, shift, turn)
        gaps = _segment_distance(moved, walls)
        nearest = gaps.argmin(axis=1)
        keep = gaps[np.arange(len(moved)), nearest] <= distance
        matched = int(keep.sum())
        if matched < config.min_points:
            return None
        n, p = normals[nearest[keep]], moved[keep]
        residual = np.einsum("nj,nj->n", n, p) - offsets[nearest[keep]]
        weight = np.minimum(1.0, config.huber / np.maximum(np.abs(residual), 1e-9))
        lever = p - pivot
        jacobian = np.stack([n[:, 0], n[:, 1], n[:, 1] * lever[:, 0] - n[:, 0] * lever[:, 1]], axis=1)
        ridge = 1e-6 * matched * np.eye(3)  # keeps the axes the walls do not observe at 0
        normal = (jacobian * weight[:, None]).T @ jacobian + ridge
        step = -np.linalg.solve(normal, (jacobian * weight[:, None]).T @ residual)
        shift, turn = _compose(shift, turn, step[:2], float(step[2]))
    if np.linalg.norm(shift) > config.max_shift or abs(turn) > np.deg2rad(config.max_turn_deg):
        return None
    return Correction(shift, turn, np.asarray(pivot, dtype=np.float64), matched)


def _moved(points: np.ndarray, pivot: np.ndarray, shift: np.ndarray, turn: float) -> np.ndarray:
    c, s = np.cos(turn), np.sin(turn)
    return (points - pivot) @ np.array([[c, s], [-s, c]]) + pivot + shift


def _compose(shift: np.ndarray, turn: float, d_shift: np.ndarray, d_turn: float) -> tuple[np.ndarray, float]:
    """A step fitted on already moved points, applied after the correction so far (same pivot)."""
    c, s = np.cos(d_turn), np.sin(d_turn)
    return np.array([[c, -s], [s, c]]) @ shift + d_shift, turn + d_turn
