"""Pure geometry the skills share: poses above others, footprints, ways out of extents."""

from __future__ import annotations

import numpy as np

from vigil.hal.geometry import Pose
from vigil.perception.localisation import ObjectGeometry


def above(world_pose: Pose, height: float) -> Pose:
    """`world_pose` raised by `height` (m), turned as it is."""
    return Pose(world_pose.position + [0.0, 0.0, height], world_pose.quaternion)


def within_footprint(point: np.ndarray, extent: ObjectGeometry) -> bool:
    """`point` lies over the extent's footprint (its x, y within the extent's)."""
    return bool(np.all(point[:2] >= extent.low[:2]) and np.all(point[:2] <= extent.high[:2]))


def way_out(extent: ObjectGeometry, point: np.ndarray, direction: np.ndarray, margin: float) -> float:
    """How far from `point` along the horizontal unit `direction` the extent, grown by
    `margin`, ends (0 when the point lies outside it already)."""
    low, high = extent.low[:2] - margin, extent.high[:2] + margin
    exits = [((high if d > 0 else low)[k] - point[k]) / d for k, d in enumerate(direction) if abs(d) > 1e-6]
    return max(0.0, min(exits)) if exits else 0.0
