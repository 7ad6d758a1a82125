"""Occlusion boundaries: an object whose mask borders a nearer object's mask in the image goes
on behind it, so the two overlap across the view even where the far one's visible extent ends
at the near one's edge (a table behind a held cup, a hammer behind a spray bottle)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from vigil.config import check


@dataclass(frozen=True)
class OcclusionConfig:
    enabled: bool = True
    border_px: int = 2  # how far past a mask's edge its neighbours' pixels are looked for
    min_pixels: int = 3  # bordering pixels needed for an occlusion boundary
    depth_step: float = 0.1  # m the far side of the boundary lies beyond the near object, at least

    def __post_init__(self) -> None:
        check(self.border_px >= 1, f"border_px: {self.border_px} must be >= 1")
        check(self.min_pixels >= 1, f"min_pixels: {self.min_pixels} must be >= 1")
        check(self.depth_step >= 0.0, f"depth_step: {self.depth_step} must be >= 0")


def occluders(masks: Mapping[str, np.ndarray], depth: np.ndarray, config: OcclusionConfig,
              same: Mapping[str, frozenset[str]] | None = None) -> dict[str, frozenset[str]]:
    """For each object, the objects that hide part of it: nearer objects whose masks its own
    mask borders, its pixels there at least `depth_step` beyond their median depth. `same`
    names each object's other boxes (aliases), which never occlude it."""
    import cv2

    if not config.enabled:
        return {}
    same = same or {}
    valid = depth > 0
    b = config.border_px
    kernel = np.ones((2 * b + 1,) * 2, np.uint8)
    windows = {n: _window(m, b) for n, m in masks.items() if m.any()}
    found: dict[str, set[str]] = {}
    for near, window in windows.items():
        mask, local = masks[near][window], depth[window]
        seen = mask & valid[window]
        if not seen.any():
            continue
        near_depth = float(np.median(local[seen]))
        ring = cv2.dilate(mask.astype(np.uint8), kernel).astype(bool) & ~mask & valid[window]
        for far, reach in windows.items():
            if far == near or far in same.get(near, frozenset()) or not _meet(window, reach):
                continue
            contact = local[ring & masks[far][window]]
            if contact.size >= config.min_pixels and np.median(contact) - near_depth >= config.depth_step:
                found.setdefault(far, set()).add(near)
    return {name: frozenset(names) for name, names in found.items()}


def _meet(a: tuple[slice, slice], b: tuple[slice, slice]) -> bool:
    return all(x.start < y.stop and y.start < x.stop for x, y in zip(a, b, strict=True))


def _window(mask: np.ndarray, border: int) -> tuple[slice, slice]:
    """The mask's bounding box grown by `border` pixels (within the image)."""
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    return (slice(max(0, rows[0] - border), rows[-1] + border + 1),
            slice(max(0, cols[0] - border), cols[-1] + border + 1))
