"""Where a container's lid is handled: its handle at the middle of one long side of the lid,
its hinge along the other, found from the container's perceived extent and principal axis."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from vigil.config import check
from vigil.perception.localisation import ObjectGeometry


@dataclass(frozen=True)
class LidConfig:
    standoff: float = 0.15  # m between the base's front and the container: room to swing the lid
    handle_inset: float = 0.02  # m in from the lid's edge to the handle's middle
    handle_height: float = 0.024  # m the handle stands on the shut lid (the extent's top)
    hinge_drop: float = 0.03  # m from the shut extent's top down to the hinge's axis
    open_deg: float = 105.0  # how far the lid is swung open: past upright, clear of the opening
    # the least a lid swung open counts: reached over the lid, from the hinge's side, the arm can
    # carry the handle only so far towards the base
    min_open_deg: float = 80.0
    # let go past upright, a lid comes to rest at its stop: degrees beyond (or short of) open_deg
    # where the hand feels for the handle in turn, to shut it
    feel_deg: tuple[float, ...] = (0.0, 4.0, 8.0, -4.0)
    step_deg: float = 10.0  # round the hinge between the hand's waypoints
    approach_height: float = 0.08  # m above the handle before moving onto it
    # m along the lid, towards the robot, where the hand feels in turn for a shut lid's handle: the
    # extent seen from depth stops short of the container's edge or reaches past it by up to 4 cm
    feel_offsets: tuple[float, ...] = (0.0, 0.02, -0.02, 0.04, -0.04)
    axis_trust_deg: float = 15.0  # a principal axis this near the extent's long side gives its turn

    def __post_init__(self) -> None:
        check(0 < self.min_open_deg <= self.open_deg <= 180, "need 0 < min_open_deg <= open_deg <= 180")
        check(self.step_deg > 0, "step_deg must be > 0")


@dataclass(frozen=True)
class LidGeometry:
    """A shut lid seen from one long side: the handle's middle and a point on the hinge's axis
    (world frame); `toward` (horizontal) points across the axis, from the hinge to the handle's side."""

    handle: np.ndarray
    hinge: np.ndarray
    toward: np.ndarray

    def handle_at(self, angle: float) -> np.ndarray:
        """Where the handle is with the lid turned `angle` rad open (its side rising)."""
        v = self.handle - self.hinge
        out, up = float(v[:2] @ self.toward[:2]), float(v[2])
        turned = np.cos(angle) * out - np.sin(angle) * up, np.sin(angle) * out + np.cos(angle) * up
        return self.hinge + turned[0] * self.toward + np.array([0.0, 0.0, turned[1]])

    def shifted(self, offset: float) -> LidGeometry:
        """The same lid with its handle `offset` m further towards the robot."""
        return replace(self, handle=self.handle + offset * self.toward)

    def arc(self, start_deg: float, end_deg: float, step_deg: float) -> list[np.ndarray]:
        """The handle's positions from `start_deg` open to `end_deg`, `step_deg` apart (both ends in)."""
        steps = max(1, int(np.ceil(abs(end_deg - start_deg) / step_deg)))
        return [self.handle_at(np.radians(a)) for a in np.linspace(start_deg, end_deg, steps + 1)]


@dataclass(frozen=True)
class OpenedLid:
    """A lid opened by the robot: its geometry when shut, how far it was swung open (degrees)
    and the side (axis, sign) of the container's extent it was opened from."""

    lid: LidGeometry
    angle_deg: float
    side: tuple[int, float]


def footprint(g: ObjectGeometry, axis_trust_deg: float) -> tuple[np.ndarray, np.ndarray, float]:
    """The extent's oriented footprint: its middle, its long direction (unit, horizontal) and its
    width across it. The principal axis gives the turn when it lies within `axis_trust_deg` of
    the extent's longer side (a partial view spreads its points any way); else the footprint is
    taken as axis-aligned."""
    size = g.size[:2]
    along = np.array([1.0, 0.0]) if size[0] >= size[1] else np.array([0.0, 1.0])
    if g.axis is not None:
        axis = np.asarray(g.axis[:2], dtype=np.float64) / np.linalg.norm(g.axis[:2])
        if abs(float(axis @ along)) >= np.cos(np.radians(axis_trust_deg)):
            along = axis
    c, s = abs(along[0]), abs(along[1])
    # an L x W rectangle turned by the axis spans (L c + W s, L s + W c); solve for W
    width = (c * size[1] - s * size[0]) / (c * c - s * s) if abs(c - s) > 0.2 else float(min(size))
    return g.middle[:2], along, float(np.clip(width, 0.0, min(size)))


def shut_lid(g: ObjectGeometry, robot_xy: np.ndarray, config: LidConfig, far: bool = False) -> LidGeometry:
    """The lid of the container `g` (perceived shut) with its handle on the long side facing
    the robot at `robot_xy` (`far`: on the long side away from it, the hinge near)."""
    middle, along, width = footprint(g, config.axis_trust_deg)
    toward = np.array([-along[1], along[0]])
    if ((np.asarray(robot_xy) - middle) @ toward < 0) != far:
        toward = -toward
    top = float(g.high[2])
    handle = np.r_[middle + (width / 2 - config.handle_inset) * toward, top - config.handle_height / 2]
    hinge = np.r_[middle - width / 2 * toward, top - config.hinge_drop]
    return LidGeometry(handle, hinge, np.r_[toward, 0.0])
