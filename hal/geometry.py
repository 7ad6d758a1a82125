"""Rigid transforms in SI units: quaternions are (w, x, y, z), frames right-handed, z up."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def _as_vector(values, size: int, name: str) -> np.ndarray:
    array = np.asarray(values, dtype=np.float64).reshape(-1)
    if array.shape != (size,) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be {size} finite numbers, got {values!r}")
    return array


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """3x3 rotation matrix of a (w, x, y, z) quaternion."""
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_quat(r: np.ndarray) -> np.ndarray:
    """(w, x, y, z) quaternion with w >= 0 of a 3x3 rotation matrix."""
    trace = np.trace(r)
    if trace > 0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k])
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (r[k, j] - r[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (r[j, i] + r[i, j]) / s
        q[1 + k] = (r[k, i] + r[i, k]) / s
    q = np.asarray(q)
    return q if q[0] >= 0 else -q


def rpy_to_quat(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """(w, x, y, z) quaternion of extrinsic roll about x, then pitch about y, then yaw about z."""
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    return np.array([
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ])


def slerp(q0: np.ndarray, q1: np.ndarray, t: float) -> np.ndarray:
    """The (w, x, y, z) quaternion a fraction `t` of the shortest turn from `q0` to `q1`."""
    q0, q1 = q0 / np.linalg.norm(q0), q1 / np.linalg.norm(q1)
    dot = float(q0 @ q1)
    if dot < 0.0:
        q1, dot = -q1, -dot
    if dot > 0.9995:  # nearly equal: a straight blend is exact enough and stable
        q = q0 + t * (q1 - q0)
        return q / np.linalg.norm(q)
    angle = np.arccos(dot)
    return (np.sin((1 - t) * angle) * q0 + np.sin(t * angle) * q1) / np.sin(angle)


def yaw_of(q: np.ndarray) -> float:
    """Heading (rotation about z) of a (w, x, y, z) quaternion."""
    w, x, y, z = q
    return float(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


def wrap_angle(angle: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return float((angle + np.pi) % (2 * np.pi) - np.pi)


def primitive_half_extents(kind: str, size: tuple[float, ...]) -> np.ndarray:
    """Bounding-box half extents of a primitive centred on its frame: a box (`size` = half
    extents), a cylinder along z (radius, half length) or a sphere (radius)."""
    if kind == "box":
        return np.asarray(size, dtype=np.float64)
    if kind == "cylinder":
        return np.array([size[0], size[0], size[1]], dtype=np.float64)
    return np.full(3, float(size[0]))


@dataclass(frozen=True)
class Pose:
    """A rigid transform: `position` in metres and `quaternion` (w, x, y, z)."""

    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    quaternion: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))

    def __post_init__(self) -> None:
        q = _as_vector(self.quaternion, 4, "quaternion")
        norm = np.linalg.norm(q)
        if norm < 1e-9:
            raise ValueError("quaternion must not be zero")
        object.__setattr__(self, "position", _as_vector(self.position, 3, "position"))
        object.__setattr__(self, "quaternion", q / norm)

    @classmethod
    def from_matrix(cls, matrix: np.ndarray) -> Pose:
        matrix = np.asarray(matrix, dtype=np.float64)
        return cls(matrix[:3, 3], matrix_to_quat(matrix[:3, :3]))

    @classmethod
    def from_xyz_rpy(cls, xyz, rpy=(0.0, 0.0, 0.0)) -> Pose:
        return cls(xyz, rpy_to_quat(*rpy))

    @property
    def rotation(self) -> np.ndarray:
        return quat_to_matrix(self.quaternion)

    def matrix(self) -> np.ndarray:
        out = np.eye(4)
        out[:3, :3] = self.rotation
        out[:3, 3] = self.position
        return out

    def inverse(self) -> Pose:
        rotation_t = self.rotation.T
        return Pose.from_matrix(np.block([[rotation_t, (-rotation_t @ self.position)[:, None]],
                                          [np.zeros((1, 3)), np.ones((1, 1))]]))

    def __matmul__(self, other: Pose) -> Pose:
        return Pose.from_matrix(self.matrix() @ other.matrix())

    def apply(self, points: np.ndarray) -> np.ndarray:
        """Transform points of shape (..., 3) from this pose's frame into its parent frame."""
        points = np.asarray(points, dtype=np.float64)
        return points @ self.rotation.T + self.position

    def distance_to(self, other: Pose) -> tuple[float, float]:
        """(translation in m, rotation angle in rad) between two poses."""
        dq = abs(float(np.dot(self.quaternion, other.quaternion)))
        return (float(np.linalg.norm(self.position - other.position)),
                float(2 * np.arccos(min(1.0, dq))))
