"""Values that devices return: camera frames, intrinsics, odometry, gripper state."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .geometry import Pose


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics in pixels for an image of `width` x `height`."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_fovy(cls, width: int, height: int, fovy: float) -> Intrinsics:
        """Square pixels, principal point at the image centre, vertical field of view in rad."""
        f = 0.5 * height / np.tan(0.5 * fovy)
        return cls(width, height, f, f, 0.5 * width, 0.5 * height)

    def matrix(self) -> np.ndarray:
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def project(self, points_camera: np.ndarray) -> np.ndarray:
        """Pixel (u, v) of points (..., 3) in the optical frame (x right, y down, z forward)."""
        p = np.asarray(points_camera, dtype=np.float64)
        return np.stack([self.fx * p[..., 0] / p[..., 2] + self.cx,
                         self.fy * p[..., 1] / p[..., 2] + self.cy], axis=-1)

    def unproject(self, u: np.ndarray, v: np.ndarray, depth: np.ndarray) -> np.ndarray:
        """Optical-frame points (..., 3) of pixels (u, v) at `depth` metres along z."""
        z = np.asarray(depth, dtype=np.float64)
        return np.stack([(u - self.cx) * z / self.fx, (v - self.cy) * z / self.fy, z], axis=-1)


@dataclass(frozen=True)
class Frame:
    """One RGB-D capture.

    `pose` is the optical frame (x right, y down, z forward) in the world frame. In simulation
    `segmentation` holds an instance id per pixel and `labels` maps ids to class labels; they
    are ground truth, for training and evaluation only. `body` marks the pixels of the robot's
    own body, from its description and joint readings (None where no self filter runs).
    """

    rgb: np.ndarray
    depth: np.ndarray
    intrinsics: Intrinsics
    timestamp: float
    pose: Pose
    segmentation: np.ndarray | None = None
    labels: dict[int, str] = field(default_factory=dict)
    names: dict[int, str] = field(default_factory=dict)
    body: np.ndarray | None = None

    def scene_pixels(self) -> np.ndarray:
        """Pixels that are not the robot's own body (all of them where no self filter runs)."""
        return np.ones(self.depth.shape, dtype=bool) if self.body is None else ~self.body

    def median_depth(self, mask: np.ndarray, scene_only: bool = False) -> float | None:
        """Median depth (m) of the mask's pixels with a depth reading (leaving out the robot's
        own with `scene_only`); None where none has one."""
        if scene_only:
            mask = mask & self.scene_pixels()
        depth = self.depth[mask]
        valid = depth[depth > 0]
        return float(np.median(valid)) if valid.size else None

    def project(self, points_world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pixels (..., 2) of world points and their depth along the optical axis."""
        camera_points = self.pose.inverse().apply(points_world)
        return self.intrinsics.project(camera_points), camera_points[..., 2]

    def points_world(self, mask: np.ndarray | None = None, max_points: int | None = None) -> np.ndarray:
        """World points (N, 3) of the pixels in `mask` (all pixels with valid depth if None); past
        `max_points` such pixels, every k-th of them, k the least stride that keeps no more."""
        v, u = np.nonzero(np.ones(self.depth.shape, dtype=bool) if mask is None else mask)
        depth = self.depth[v, u]
        valid = np.isfinite(depth) & (depth > 0)  # tested on the masked pixels only
        v, u, depth = v[valid], u[valid], depth[valid]
        if max_points is not None and len(v) > max_points:
            step = int(np.ceil(len(v) / max_points))
            v, u, depth = v[::step], u[::step], depth[::step]
        return self.pose.apply(self.intrinsics.unproject(u + 0.5, v + 0.5, depth))


@dataclass(frozen=True)
class Odometry:
    """Planar base pose estimate at time `t` (s), in the odometry frame."""

    x: float
    y: float
    yaw: float
    t: float

    def pose(self) -> Pose:
        """The base frame (origin on the floor) as a 3D pose."""
        return Pose.from_xyz_rpy((self.x, self.y, 0.0), (0.0, 0.0, self.yaw))


@dataclass(frozen=True)
class GripperState:
    """Finger opening (m, distance between the pads) and whether something is held."""

    opening: float
    closed: bool
    holding: bool
