"""One object seen as two: a detector may box a tool once per class it resembles (a brush also
called a hammer), or a part of it apart. Over a batch from one viewpoint, a movable object's box
lying mostly inside another movable's box at the same depth is the same object under a second
label hypothesis. Both stay in the scene (either label may be the right one); relations that
ask about an object's neighbours (Free) do not count its aliases."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from vigil.config import check
from vigil.hal.types import Frame

from .detection import box_area, box_intersection

if TYPE_CHECKING:
    from .pipeline import PerceivedObject


@dataclass(frozen=True)
class AliasConfig:
    inside: float = 0.75  # fraction of the smaller box's area inside the larger box
    depth_margin: float = 0.1  # m between the median depths of the two boxes
    enabled: bool = True

    def __post_init__(self) -> None:
        check(0.0 < self.inside <= 1.0, f"inside: {self.inside} is outside (0, 1]")
        check(self.depth_margin >= 0.0, f"depth_margin: {self.depth_margin} m must be >= 0")


def same_objects(objects: list[PerceivedObject], frame: Frame, movables: tuple[str, ...],
                 config: AliasConfig) -> dict[str, frozenset[str]]:
    """Per object name, the names of the movable objects that are it seen again (boxes in
    `frame`'s image, depth from `frame`)."""
    if not config.enabled:
        return {}
    moving = [o for o in objects if o.label in movables]
    depth = {o.name: _median_depth(frame, o.detection.box) for o in moving}
    aliases: dict[str, set[str]] = {}
    for i, a in enumerate(moving):
        for b in moving[i + 1:]:
            near, far = depth[a.name], depth[b.name]
            if (near is not None and far is not None and abs(near - far) <= config.depth_margin
                    and _smaller_inside(a.detection.box, b.detection.box) >= config.inside):
                aliases.setdefault(a.name, set()).add(b.name)
                aliases.setdefault(b.name, set()).add(a.name)
    return {name: frozenset(names) for name, names in aliases.items()}


def _smaller_inside(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> float:
    """Fraction of the smaller box's area inside the other."""
    smaller = min(box_area(a), box_area(b))
    return box_intersection(a, b) / smaller if smaller > 0 else 0.0


def _median_depth(frame: Frame, box: tuple[int, int, int, int]) -> float | None:
    """Median depth in the box, without the robot's own pixels."""
    x0, y0, x1, y1 = box
    depth = frame.depth[y0:y1, x0:x1]
    valid = depth[(depth > 0) & frame.scene_pixels()[y0:y1, x0:x1]]
    return float(np.median(valid)) if valid.size else None
