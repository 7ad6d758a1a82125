"""3D localisation: masked depth -> world point cloud -> centre of mass and extent."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from vigil.config import check
from vigil.hal.types import Frame


@dataclass(frozen=True)
class LocalisationConfig:
    min_points: int = 5  # fewer valid points give no estimate
    trim: float = 0.03  # quantile at each end of every axis beyond which points may be outliers
    # points farther than this beyond those quantiles are cut: a fraction of the span between
    # them plus metres (0 and 0 cut every point beyond the quantiles, shrinking clean clouds)
    outlier_fraction: float = 0.15
    outlier_distance: float = 0.01
    max_points: int = 4000  # larger clouds are subsampled evenly
    # per class, the largest side (m) its located extent may have: a view that localises larger
    # is not of that class (a cup's box over a toolbox) and is dropped; classes not named: no limit
    max_size: dict[str, float] = field(default_factory=dict)
    # per class, the least largest side (m) its located extent may have: a view that localises
    # smaller is not of that class (a person's box over the item in the robot's hand) and is dropped
    min_size: dict[str, float] = field(default_factory=dict)
    # per class, the largest horizontal side (m) its located extent may have: a view that spreads
    # wider is not of that class alone (a person's mask run onto the wall behind) and is dropped
    max_width: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        check(self.min_points >= 1, f"min_points: {self.min_points} must be >= 1")
        check(0.0 <= self.trim < 0.5, f"trim: {self.trim} is outside [0, 0.5)")
        check(self.outlier_fraction >= 0.0, f"outlier_fraction: {self.outlier_fraction} must be >= 0")
        check(self.outlier_distance >= 0.0, f"outlier_distance: {self.outlier_distance} m must be >= 0")
        check(self.max_points >= self.min_points, "max_points must be >= min_points")
        for label, size in self.max_size.items():
            check(size > 0.0, f"max_size.{label}: {size} m must be > 0")
        for label, size in self.min_size.items():
            check(0.0 < size < self.max_size.get(label, np.inf),
                  f"min_size.{label}: {size} m must be > 0 and below max_size.{label}")
        for label, width in self.max_width.items():
            check(width > 0.0, f"max_width.{label}: {width} m must be > 0")

    def plausible(self, label: str, geometry: ObjectGeometry) -> bool:
        """The extent is no larger, no smaller and no wider than an object of class `label` can be."""
        largest, widest = geometry.largest_side, float(np.max(geometry.size[:2]))
        return (self.min_size.get(label, 0.0) <= largest <= self.max_size.get(label, np.inf)
                and widest <= self.max_width.get(label, np.inf))


@dataclass(frozen=True)
class ObjectGeometry:
    """An object in the world frame: centre of mass and axis-aligned extent (low, high)."""

    centre: np.ndarray
    low: np.ndarray
    high: np.ndarray
    axis: np.ndarray | None = None  # unit horizontal direction the points spread most along

    @cached_property  # relations read it for every pair of objects
    def middle(self) -> np.ndarray:
        """Midpoint of the extent."""
        return (self.low + self.high) / 2

    @cached_property
    def size(self) -> np.ndarray:
        return self.high - self.low

    @cached_property
    def largest_side(self) -> float:
        return float(np.max(self.size))

    @cached_property
    def footprint_area(self) -> float:
        """Area (m^2) of the extent's rectangle in the floor plane."""
        return float(np.prod(self.size[:2]))

    def footprint_overlap(self, other: ObjectGeometry) -> float:
        """Area (m^2) the two extents' floor-plane rectangles share (0 when apart)."""
        sides = np.minimum(self.high[:2], other.high[:2]) - np.maximum(self.low[:2], other.low[:2])
        return float(np.prod(np.clip(sides, 0.0, None)))

    @classmethod
    def from_points(cls, points: np.ndarray) -> ObjectGeometry:
        return cls(points.mean(axis=0), points.min(axis=0), points.max(axis=0), principal_axis(points))

    def shifted(self, offset: np.ndarray) -> ObjectGeometry:
        """The same object moved by `offset` (m, world frame)."""
        return ObjectGeometry(self.centre + offset, self.low + offset, self.high + offset, self.axis)

    def overlaps(self, other: ObjectGeometry, margin: float = 0.0) -> bool:
        """The extents meet, or come within `margin` (m) of each other."""
        return bool(np.all(self.low <= other.high + margin) and np.all(other.low <= self.high + margin))

    def contains(self, other: ObjectGeometry, margin: float = 0.0) -> bool:
        """`other`'s extent lies inside this one, widened by `margin` (m)."""
        return bool(np.all(other.low >= self.low - margin) and np.all(other.high <= self.high + margin))

    def merged(self, other: ObjectGeometry) -> ObjectGeometry:
        """One extent over both views of the same still object (each may show only part of
        it); its centre is the middle of that extent."""
        low, high = np.minimum(self.low, other.low), np.maximum(self.high, other.high)
        axis = other.axis if other.axis is not None else self.axis
        return ObjectGeometry((low + high) / 2, low, high, axis)


def principal_axis(points: np.ndarray) -> np.ndarray | None:
    """The horizontal direction of largest spread of `points` (first principal component of
    their x, y), or None for fewer than three points."""
    if len(points) < 3:
        return None
    xy = points[:, :2] - points[:, :2].mean(axis=0)
    _, vectors = np.linalg.eigh(xy.T @ xy)
    axis = vectors[:, -1]
    return np.r_[axis, 0.0] / np.linalg.norm(axis)


def has_depth(frame: Frame) -> bool:
    """Some pixel of `frame` has depth (none has when the camera gives no depth, or stands
    against something nearer than its range)."""
    return frame.depth is not None and bool(np.any(frame.depth > 0))


def below_horizon_deg(frame: Frame, point: np.ndarray) -> float:
    """Degrees the world `point` lies below the camera's horizon (negative above it)."""
    offset = np.asarray(point, dtype=np.float64) - frame.pose.position
    return float(np.degrees(np.arctan2(-offset[2], np.hypot(offset[0], offset[1]))))


def in_sight(frame: Frame, point: np.ndarray, border: int, occlusion: float) -> bool | None:
    """Whether nothing more than `occlusion` (m) nearer hides the world `point` from the camera
    (a pixel without depth hides nothing); None when it lies out of view or within `border`
    pixels of the frame's edge."""
    (u, v), depth = frame.project(np.asarray(point, dtype=np.float64))
    if not _in_view(frame, u, v, depth, border):
        return None
    measured = float(frame.depth[int(v), int(u)])
    return bool(measured <= 0 or measured >= depth - occlusion)


def shows_surface_in(frame: Frame, g: ObjectGeometry, border: int, margin: float, samples: int = 5) -> bool:
    """Whether the depth along some ray through the vertical centre line of `g` ends on a
    surface inside `g` (widened by `margin` m): something is still there. Rays out of view
    (within `border` pixels of the edge), without depth or on the robot's own body say nothing."""
    heights = np.linspace(g.low[2], g.high[2], samples + 2)[1:-1]
    line = np.stack([np.full(samples, g.middle[0]), np.full(samples, g.middle[1]), heights], axis=-1)
    pixels, depth = frame.project(line)
    for (u, v), z in zip(pixels, depth, strict=True):
        if not _in_view(frame, u, v, z, border):
            continue
        row, col = int(v), int(u)
        measured = float(frame.depth[row, col])
        if measured <= 0 or (frame.body is not None and frame.body[row, col]):
            continue
        hit = frame.pose.apply(frame.intrinsics.unproject(col + 0.5, row + 0.5, measured))
        if np.all(hit >= g.low - margin) and np.all(hit <= g.high + margin):
            return True
    return False


def _in_view(frame: Frame, u: float, v: float, depth: float, border: int) -> bool:
    """The pixel (u, v) of a point `depth` m in front of the camera lies in the frame, at least
    `border` pixels from its edge."""
    h, w = frame.depth.shape
    return depth > 0 and border <= u < w - border and border <= v < h - border


def require_depth(frame: Frame) -> None:
    """Raise a clear error for a frame that cannot be localised."""
    depth = frame.depth
    if depth is None or depth.shape != frame.rgb.shape[:2]:
        raise ValueError("3D localisation needs a depth image of the RGB image's size")
    if not has_depth(frame):
        raise ValueError("this frame has no valid depth (all zero): 3D localisation needs an RGB-D frame")


def localise(frame: Frame, mask: np.ndarray, config: LocalisationConfig) -> ObjectGeometry | None:
    """Centre and extent of the world points under `mask`, without the outliers beyond the `trim`
    quantiles of each axis; None when too few pixels have depth."""
    points = frame.points_world(mask, config.max_points)  # evenly subsampled before unprojecting
    if len(points) < config.min_points:
        return None
    if config.trim > 0:
        low, high = np.quantile(points, [config.trim, 1.0 - config.trim], axis=0)
        slack = config.outlier_fraction * (high - low) + config.outlier_distance
        kept = np.all((points >= low - slack) & (points <= high + slack), axis=1)
        if kept.sum() >= config.min_points:
            points = points[kept]
    return ObjectGeometry.from_points(points)
