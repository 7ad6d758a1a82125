"""One object seen as two: a detector may box a tool once per class it resembles (a brush also
called a hammer), or a part of it apart. Over a batch from one viewpoint, a movable object's box
lying mostly inside another movable's box at the same depth is the same object under a second
label hypothesis; so is one whose mask lies mostly inside the other's (boxes of a tool at an
angle overlap little, the masks of the tool they both hold much). Both stay in the scene
(either label may be the right one); relations that ask about an object's neighbours (Free) do
not count its aliases."""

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
    mask_inside: float = 0.5  # ... or fraction of the smaller mask's pixels in the other mask
    depth_margin: float = 0.1  # m between the median depths of the two masks
    enabled: bool = True

    def __post_init__(self) -> None:
        for name in ("inside", "mask_inside"):
            value = getattr(self, name)
            check(0.0 < value <= 1.0, f"{name}: {value} is outside (0, 1]")
        check(self.depth_margin >= 0.0, f"depth_margin: {self.depth_margin} m must be >= 0")


def same_objects(objects: list[PerceivedObject], frame: Frame, movables: tuple[str, ...],
                 config: AliasConfig) -> dict[str, frozenset[str]]:
    """Per object name, the names of the movable objects that are it seen again (boxes and
    masks in `frame`'s image, depth from `frame`)."""
    if not config.enabled:
        return {}
    moving = [o for o in objects if o.label in movables]
    depth = {o.name: frame.median_depth(o.mask, scene_only=True) for o in moving}
    aliases: dict[str, set[str]] = {}
    for i, a in enumerate(moving):
        for b in moving[i + 1:]:
            near, far = depth[a.name], depth[b.name]
            if (near is not None and far is not None and abs(near - far) <= config.depth_margin
                    and (_smaller_inside(a.detection.box, b.detection.box) >= config.inside
                         or _smaller_mask_inside(a.mask, b.mask) >= config.mask_inside)):
                aliases.setdefault(a.name, set()).add(b.name)
                aliases.setdefault(b.name, set()).add(a.name)
    return {name: frozenset(names) for name, names in aliases.items()}


def _smaller_inside(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> float:
    """Fraction of the smaller box's area inside the other."""
    smaller = min(box_area(a), box_area(b))
    return box_intersection(a, b) / smaller if smaller > 0 else 0.0


def _smaller_mask_inside(a: np.ndarray, b: np.ndarray) -> float:
    """Fraction of the smaller mask's pixels inside the other."""
    smaller = min(int(a.sum()), int(b.sum()))
    return int(np.logical_and(a, b).sum()) / smaller if smaller > 0 else 0.0

