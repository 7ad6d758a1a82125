"""Grasp planning from geometry alone: the grasps that suit a located object, their poses, the
poses to come onto them from and where the hand lines up first. Nothing here moves the robot
or checks the arm's reach."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from vigil.hal.geometry import Pose
from vigil.hal.language import kind_of, type_of
from vigil.hal.motions import pitched_grasp_pose, side_grasp_pose, top_down_grasp_pose
from vigil.perception.localisation import ObjectGeometry

from .geometry import above, way_out, within_footprint


class Surroundings(Protocol):
    def geometry(self, name: str) -> ObjectGeometry | None:
        """Where `name` was last perceived (world frame), or None."""

    def located(self, name: str) -> ObjectGeometry:
        """Where `name` was last perceived; a SkillError when it has not been."""

    def known(self) -> dict[str, ObjectGeometry]:
        """Everything perceived so far, by name (world frame)."""

    def base_xy(self) -> np.ndarray:
        """Where the base stands (world frame, x and y)."""


@dataclass(frozen=True)
class GraspPlanningConfig:
    approach_heights: tuple[float, ...] = (0.10, 0.06, 0.03)  # m above a top-down grasp, tried in order
    side_approach_distances: tuple[float, ...] = (0.15, 0.10, 0.06)  # m back from a side grasp
    side_entry_back: float = 0.15  # m behind the side grasp's start, passed through on the way
    side_grasp_height: float = 0.08  # m; objects at least this tall are grasped from the side
    side_grasp_min_bottom: float = 0.3  # m; lower objects (on the floor) are grasped from above,
    # higher ones from the side (standing) or pitched from the front (lying)
    overhang_clearance: float = 0.2  # m; a support rising this far above a lying object covers it
    pitched_grasp_deg: float = 50.0  # below the horizontal: the hand's approach to a lying object
    along_view_deg: float = 45.0  # a flat object's axis this near the view's is grasped pitched
    fingertip_clearance: float = 0.005  # m kept between a pitched hand's fingertips and the support
    finger_reach: float = 0.05  # m from the grasp centre to the fingertips
    palm_offset: float = 0.05  # m from the grasp centre back to the palm's face
    palm_clearance: float = 0.025  # m kept between the palm and a wide object grasped from the side
    entry_margin: float = 0.05  # m outside a covering support's extent where the hand lines up
    entry_min_reach: float = 0.4  # m from the base's centre, at least, to where the hand lines up


@dataclass(frozen=True)
class GraspCandidates:
    """The grasps of one kind of an object, best first, each with the poses to come onto it
    from, best first (world frame); `name` and `at` (the object's position) are for messages."""

    name: str
    at: np.ndarray
    options: list[tuple[Pose, list[Pose]]]


class GraspPlanner:
    """Grasps of located objects; where the base stands and what else was located are read
    from `surroundings` only where a choice needs them."""

    def __init__(self, config: GraspPlanningConfig, surroundings: Surroundings) -> None:
        self.config, self.surroundings = config, surroundings

    def kinds(self, g: ObjectGeometry, support: str) -> tuple[str, ...]:
        """The grasps that suit the extent `g`, best first: from the side, half-way up, for
        raised objects taller than `side_grasp_height`; pitched from the front for flat ones
        lying along the view on furniture and any under a board (a shelf's above, or
        furniture's over the floor: a straight arm over a table, or a vertical hand under a
        board, would hit it), then from above, under the board as far as its room allows; else
        from above."""
        if self._upright(g):
            return ("side",)
        if self._pitched(g, support):
            return ("pitched", "top_down")
        return ("top_down",)

    def candidates(self, g: ObjectGeometry, kind: str) -> GraspCandidates:
        """The grasps of `kind` of the extent `g` and the poses to come onto each from."""
        plans = {"side": self._side_grasp, "pitched": self._pitched_grasp, "top_down": self._top_down_grasps}
        return plans[kind](g)

    def entry(self, g: ObjectGeometry, support: str, start: Pose, kind: str) -> Pose | None:
        """Where the hand lines up before coming in along its approach axis: behind the side
        grasp's start on an open support; outside the support, level with the grasp's start,
        for a pitched grasp or under a covering support; None for a grasp from above in the open."""
        c = self.config
        cover = self.cover(g, support)
        if kind == "side" and cover is None:
            return Pose(start.position - c.side_entry_back * start.rotation[:, 2], start.quaternion)
        if kind == "top_down" and cover is None:
            return None
        back = -self._toward(g)
        out_of = cover or self.surroundings.located(support)
        distance = way_out(out_of, start.position[:2], back, c.entry_margin)
        ahead = float((self.surroundings.base_xy() - start.position[:2]) @ back)  # from the base
        distance = min(distance, max(0.0, ahead - c.entry_min_reach))  # not over the base
        return Pose(start.position + distance * np.r_[back, 0.0], start.quaternion)

    def covered(self, g: ObjectGeometry, support: str) -> bool:
        """Something rises well above the object: there is no room over it for a vertical hand."""
        return self.cover(g, support) is not None

    def cover(self, g: ObjectGeometry, support: str) -> ObjectGeometry | None:
        """The extent rising well above the object over it: its support's (a shelf with a
        board above) or, on the floor, that of the furniture it lies under; None in the open."""
        if type_of(support) != "floor":
            over = [self.surroundings.geometry(support)]
        else:
            over = [f for name, f in self.surroundings.known().items()
                    if kind_of(name) == "surface" and type_of(name) != "floor"
                    and within_footprint(g.middle, f)]
        return next((f for f in over if f is not None
                     and f.high[2] > g.high[2] + self.config.overhang_clearance), None)

    def _pitched(self, g: ObjectGeometry, support: str) -> bool:
        """Grasped pitched from the front: lying on furniture, under a covering support or
        flat (a taller object's rim would meet the palm) and along the view (a pitched hand
        cannot close across an object lying across it: that one is taken from above)."""
        flat = bool(g.size[2] < self.config.side_grasp_height)
        covered = self.covered(g, support)
        if self._upright(g) or not (self._raised(g) or covered) or not (flat or covered):
            return False
        along = np.cos(np.deg2rad(self.config.along_view_deg))
        return covered or g.axis is None or abs(float(g.axis[:2] @ self._toward(g))) >= along

    def _standing(self, g: ObjectGeometry) -> bool:
        """Tall enough and standing, not lying on its side."""
        return bool(g.size[2] >= self.config.side_grasp_height and g.size[2] >= 0.8 * max(g.size[:2]))

    def _upright(self, g: ObjectGeometry) -> bool:
        """Standing and raised (a horizontal hand cannot come down to the floor): grasped from
        the side."""
        return self._standing(g) and self._raised(g)

    def _raised(self, g: ObjectGeometry) -> bool:
        """Off the floor, on furniture."""
        return bool(g.low[2] >= self.config.side_grasp_min_bottom)

    def _toward(self, g: ObjectGeometry) -> np.ndarray:
        """The horizontal unit direction from the base to the object."""
        toward = g.middle[:2] - self.surroundings.base_xy()
        return toward / max(1e-6, float(np.linalg.norm(toward)))

    def _seen_centre(self, g: ObjectGeometry) -> tuple[np.ndarray, np.ndarray, float]:
        """The centre (x, y) of a round object seen from the base, the direction towards it
        and its half depth along that direction: the camera sees only the near side, so the
        seen extent is deepened to the object's width across the view."""
        toward = self._toward(g)
        across = np.array([-toward[1], toward[0]])
        corners = np.array([[x, y] for x in (g.low[0], g.high[0]) for y in (g.low[1], g.high[1])])
        depth, width = np.ptp(corners @ toward), np.ptp(corners @ across)
        return g.middle[:2] + toward * max(0.0, width - depth) / 2, toward, max(depth, width) / 2

    def _side_grasp(self, g: ObjectGeometry) -> GraspCandidates:
        """Half-way up the object, at its estimated centre, or short of it when the object is
        so wide that the palm would meet it first."""
        centre, toward, half_depth = self._seen_centre(g)
        short = max(0.0, half_depth + self.config.palm_clearance - self.config.palm_offset)
        grasp = side_grasp_pose(np.r_[centre - short * toward, 0.0], float(g.low[2] + g.size[2] / 2), toward)
        return GraspCandidates("side grasp", g.middle, [(grasp, self._backed_off(grasp))])

    def _pitched_grasp(self, g: ObjectGeometry) -> GraspCandidates:
        """At the middle of a lying object, the hand pitched down from the front, closing
        across the object's long side, its fingertips clear of the support."""
        pitch = np.deg2rad(self.config.pitched_grasp_deg)
        if g.axis is not None:
            along = g.axis
        else:
            along = np.array([1.0, 0.0]) if g.size[0] >= g.size[1] else np.array([0.0, 1.0])
        tips = self.config.fingertip_clearance + self.config.finger_reach * np.sin(pitch)  # tips below centre
        centre = np.r_[g.middle[:2], g.low[2] + max(g.size[2] / 2, tips)]
        grasp = pitched_grasp_pose(centre, self._toward(g), along, pitch)
        return GraspCandidates("pitched grasp", g.middle, [(grasp, self._backed_off(grasp))])

    def _backed_off(self, grasp: Pose) -> list[Pose]:
        """Poses back along the grasp's approach axis, by each of `side_approach_distances`."""
        return [Pose(grasp.position - back * grasp.rotation[:, 2], grasp.quaternion)
                for back in self.config.side_approach_distances]

    def _top_down_grasps(self, g: ObjectGeometry) -> GraspCandidates:
        """As high on the object as it goes, then each 2 cm lower down to half its height;
        approached from as high as `approach_heights` goes, then lower."""
        if g.axis is not None:  # close across the object's long side
            closing = np.array([-g.axis[1], g.axis[0]])
        else:
            closing = np.array([1.0, 0.0]) if g.size[0] <= g.size[1] else np.array([0.0, 1.0])
        centre = np.r_[self._seen_centre(g)[0], g.centre[2]] if self._standing(g) else g.centre
        top = top_down_grasp_pose(centre, float(g.low[2]), float(g.high[2]), closing)
        lowest = float(g.low[2] + g.size[2] / 2)
        options = []
        for drop in np.arange(0.0, max(0.0, float(top.position[2]) - lowest) + 1e-6, 0.02):
            grasp = above(top, -float(drop))
            options.append((grasp, [above(grasp, height) for height in self.config.approach_heights]))
        return GraspCandidates("top-down grasp", g.centre, options)
