"""Segmentation inside a detection box, as the paper does it.

Statistics of the appearance features inside the box against those in a ring around it give
each pixel a foreground probability: features that are frequent inside the box but rare around
it belong to the object. Uncertain pixels then take the vote of their nearest confident
neighbours (in feature and image space), and depth removes the floor plane and keeps only the
pixels at the object's distance. Ablations: "bb" (the box itself), "gt_masks" (the
simulator's instance masks) and "no_depth" (appearance alone, no depth refinement).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from vigil.config import check
from vigil.hal.language import MOVABLE_CLASSES
from vigil.hal.types import Frame

from .detection import Detection, box_area
from .features import FeatureSource
from .sim_detector import object_masks

SegmentationMode = Literal["full", "bb", "gt_masks", "no_depth"]
SEGMENTATION_MODES: tuple[str, ...] = ("full", "bb", "gt_masks", "no_depth")


@dataclass(frozen=True)
class SegmentationConfig:
    mode: SegmentationMode = "full"
    ring_fraction: float = 0.25  # width of the background ring, as a fraction of the box's larger side
    ring_min_pixels: int = 4
    clusters: int = 8  # feature clusters whose in-box and ring frequencies are compared
    kmeans_iterations: int = 8
    kmeans_samples: int = 800
    max_pixels: int = 5000  # box + ring are subsampled to about this many pixels
    uncertain: tuple[float, float] = (0.25, 0.75)  # probabilities settled by nearest neighbours
    neighbours: int = 7
    neighbour_seeds: int = 400  # confident pixels the neighbours are drawn from
    spatial_weight: float = 0.5  # weight of image position (per box size) in the neighbour distance
    depth_quantiles: tuple[float, float] = (0.1, 0.9)  # the object's depth range, from its mask's main depths
    depth_margin: float = 0.08  # m beyond that range still kept, at least
    depth_margin_factor: float = 0.5  # ... or this fraction of the box's width in metres at the object
    largest_part: bool = True  # keep only the largest parts, parts split where depth jumps
    part_fraction: float = 0.25  # parts at least this fraction of the largest one's area are kept
    depth_jump: tuple[float, float] = (0.03, 0.03)  # m + fraction of depth between neighbours that splits
    claim_ratio: float = 0.5  # other detections with boxes under this fraction of the area keep their pixels
    # the robot's own pixels (`Frame.body`) belong to no object's mask; the ring's statistics
    # keep them, as the background a box around a held tool mostly shows
    exclude_body: bool = True
    floor_height: float = 0.015  # m; pixels whose world point lies lower are floor, not object
    # an item's support: where a horizontal plane holds this share of the box's pixels at the
    # item's depth, pixels less than `support_gap` (m) above it are the support's, not the
    # item's (a flat tool's box shows mostly the shelf it lies on), unless that would leave
    # less than `support_kept` of the mask; support_gap 0: off
    support_gap: float = 0.005
    support_share: float = 0.15
    support_kept: float = 0.1
    supported_classes: tuple[str, ...] = MOVABLE_CLASSES  # what rests on a support
    seed: int = 0

    def __post_init__(self) -> None:
        check(self.mode in SEGMENTATION_MODES, f"mode: {self.mode!r} is not one of {SEGMENTATION_MODES}")
        check(0.0 < self.ring_fraction <= 1.0, f"ring_fraction: {self.ring_fraction} is outside (0, 1]")
        check(2 <= self.clusters <= 64, f"clusters: {self.clusters} is outside [2, 64]")
        check(0.0 <= self.uncertain[0] < 0.5 < self.uncertain[1] <= 1.0,
              f"uncertain: {self.uncertain} must satisfy 0 <= low < 0.5 < high <= 1")
        check(self.neighbours >= 1 and self.neighbour_seeds >= self.neighbours,
              "need neighbours >= 1 and neighbour_seeds >= neighbours")
        check(0.0 <= self.depth_quantiles[0] < self.depth_quantiles[1] <= 1.0,
              f"depth_quantiles: {self.depth_quantiles} is not a range in [0, 1]")
        check(self.depth_margin >= 0.0, f"depth_margin: {self.depth_margin} must be >= 0")
        check(self.max_pixels >= 100, f"max_pixels: {self.max_pixels} must be >= 100")
        check(0.0 <= self.support_gap <= 0.1, f"support_gap: {self.support_gap} m is outside [0, 0.1]")
        check(0.0 < self.support_share <= 1.0, f"support_share: {self.support_share} is outside (0, 1]")
        check(0.0 <= self.support_kept < 1.0, f"support_kept: {self.support_kept} is outside [0, 1)")


def box_mask(box: tuple[int, int, int, int], shape: tuple[int, int]) -> np.ndarray:
    mask = np.zeros(shape, dtype=bool)
    y0, y1, x0, x1 = _window(box, shape)
    mask[y0:y1, x0:x1] = True
    return mask


def ground_truth_mask(frame: Frame, detection: Detection) -> np.ndarray:
    """The simulator object of the detection's class that fills most of the box."""
    if frame.segmentation is None:
        raise ValueError("the gt_masks ablation needs frames with ground-truth segmentation")
    inside = box_mask(detection.box, frame.depth.shape)
    same = [mask for label, mask in object_masks(frame).values() if label == detection.label]
    overlaps = [int((mask & inside).sum()) for mask in same]
    if not same or max(overlaps) == 0:
        return np.zeros(frame.depth.shape, dtype=bool)
    return same[int(np.argmax(overlaps))] & inside


class BoxSegmenter:
    """Masks for the detections of a frame, by the configured mode."""

    def __init__(self, config: SegmentationConfig, features: FeatureSource) -> None:
        self.config = config
        self.source = features

    def segment(self, frame: Frame, detections: list[Detection],
                context: list[Detection] | None = None) -> list[np.ndarray]:
        """A mask per detection. `context` (default: `detections`) are all the detections of the
        frame: the boxes of much smaller ones inside a box are left to their own objects."""
        mode = self.config.mode
        shape = frame.depth.shape
        kept = frame.scene_pixels() if self.config.exclude_body else np.ones(shape, bool)
        if mode == "bb":
            return [box_mask(d.box, shape) & kept for d in detections]
        if mode == "gt_masks":
            return [ground_truth_mask(frame, d) for d in detections]
        if not detections:
            return []
        context = detections if context is None else context
        return [self._segment_box(frame, d.box, self._claimed(d, context, shape), kept,
                                  d.label in self.config.supported_classes) for d in detections]

    def _claimed(self, detection: Detection, context: list[Detection], shape: tuple[int, int]) -> np.ndarray:
        """Pixels of the boxes of other, much smaller detections."""
        claimed = np.zeros(shape, dtype=bool)
        area = box_area(detection.box)
        for other in context:
            if other is not detection and box_area(other.box) < self.config.claim_ratio * area:
                claimed |= box_mask(other.box, shape)
        return claimed

    # -- the paper's segmentation ----------------------------------------------------------
    def _segment_box(self, frame: Frame, box: tuple[int, int, int, int], claimed: np.ndarray,
                     kept: np.ndarray, supported: bool) -> np.ndarray:
        """The box's mask, within the pixels `kept` (all but the robot's); a `supported` object
        (an item) loses its support's pixels."""
        c = self.config
        height, width = frame.depth.shape
        x0, y0, x1, y1 = box
        margin = max(c.ring_min_pixels, int(round(c.ring_fraction * max(x1 - x0, y1 - y0))))
        ex0, ey0 = max(0, x0 - margin), max(0, y0 - margin)
        ex1, ey1 = min(width, x1 + margin), min(height, y1 + margin)
        stride = max(1, int(np.ceil(np.sqrt((ex1 - ex0) * (ey1 - ey0) / c.max_pixels))))
        rows = np.arange(ey0, ey1, stride)
        cols = np.arange(ex0, ex1, stride)
        grid_v, grid_u = np.meshgrid(rows, cols, indexing="ij")
        inside = (grid_u >= x0) & (grid_u < x1) & (grid_v >= y0) & (grid_v < y1)
        free = ~claimed[grid_v, grid_u]
        if (inside | ~free).all() or not (inside & free).any():  # no ring left, or nothing to segment
            whole = box_mask(box, (height, width)) & ~claimed & kept
            return self._depth_gate(frame, whole, box, supported) if c.mode == "full" else whole
        flat = self.source.sample(frame, grid_v[free], grid_u[free]).astype(np.float32, copy=False)
        # drawn afresh for each box: a mask depends on its frame and box, not on what came before
        rng = np.random.default_rng([c.seed, ex0, ey0, ex1, ey1])
        probability = self._cluster_probability(flat, inside[free], rng)
        scale = np.array([1.0 / max(1, x1 - x0), 1.0 / max(1, y1 - y0)], np.float32) * c.spatial_weight
        position = np.stack([grid_u[free], grid_v[free]], axis=-1).astype(np.float32) * scale
        refined = np.zeros(inside.shape)
        refined[free] = self._nearest_neighbours(flat, position, probability, rng)
        coarse = (refined >= 0.5) & inside
        mask = np.zeros((height, width), dtype=bool)
        # each sampled pixel stands for the stride x stride block it starts
        block = np.kron(coarse, np.ones((stride, stride), dtype=bool))
        mask[ey0:ey1, ex0:ex1] = block[:ey1 - ey0, :ex1 - ex0]
        mask &= box_mask(box, (height, width)) & ~claimed & kept
        return self._depth_gate(frame, mask, box, supported) if c.mode == "full" else mask

    def _cluster_probability(self, flat: np.ndarray, inside: np.ndarray,
                             rng: np.random.Generator) -> np.ndarray:
        """P(foreground) per pixel from how much more often its cluster occurs in the box than
        in the ring: p_box = pi f + (1 - pi) p_ring, so P(fg | k) = 1 - (1 - pi) p_ring / p_box,
        with 1 - pi estimated by the overlap of the two histograms."""
        c = self.config
        labels = self._kmeans(flat, rng)
        in_box = np.bincount(labels[inside], minlength=c.clusters) / max(1, inside.sum())
        in_ring = np.bincount(labels[~inside], minlength=c.clusters) / max(1, (~inside).sum())
        share = float(np.minimum(in_box, in_ring).sum())  # box mass the ring's features explain
        per_cluster = np.clip(1.0 - share * in_ring / np.maximum(in_box, 1e-6), 0.0, 1.0)
        probability = per_cluster[labels]
        probability[~inside] = 0.0
        return probability

    def _kmeans(self, flat: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        c = self.config
        count = min(c.kmeans_samples, len(flat))
        sample = flat[rng.choice(len(flat), size=count, replace=False)]
        centres = sample[rng.choice(count, size=min(c.clusters, count), replace=False)]
        previous = None
        for _ in range(c.kmeans_iterations):
            nearest = _nearest(sample, centres)
            if previous is not None and np.array_equal(nearest, previous):
                break  # converged: the same members would give the same centres again
            previous = nearest
            members = nearest[:, None] == np.arange(len(centres))
            counts = members.sum(axis=0)
            filled = counts > 0  # an empty cluster keeps its centre
            centres[filled] = (members.T.astype(sample.dtype) @ sample)[filled] / counts[filled, None]
        return _nearest(flat, centres)

    def _nearest_neighbours(self, features: np.ndarray, position: np.ndarray, probability: np.ndarray,
                            rng: np.random.Generator) -> np.ndarray:
        """Uncertain pixels take the mean label of their nearest confident neighbours, in
        feature and (scaled) image space."""
        c = self.config
        low, high = c.uncertain
        unsure = (probability > low) & (probability < high)
        confident = np.flatnonzero(~unsure)
        if not unsure.any() or len(confident) < c.neighbours:
            return probability
        seeds = confident[rng.choice(len(confident), size=min(c.neighbour_seeds, len(confident)),
                                     replace=False)]
        votes = (probability[seeds] >= high).astype(np.float32)
        distances = (_relative_distances(features[unsure], features[seeds])
                     + _relative_distances(position[unsure], position[seeds]))
        k = min(c.neighbours, len(seeds))
        nearest = np.argpartition(distances, k - 1, axis=1)[:, :k]
        refined = probability.copy()
        refined[unsure] = votes[nearest].mean(axis=1)
        return refined

    def _depth_gate(self, frame: Frame, mask: np.ndarray, box: tuple[int, int, int, int],
                    supported: bool) -> np.ndarray:
        """Drop pixels on the floor plane, keep those with depth within the object's depth range
        (quantiles of its mask's main run of depths, widened by a margin), drop a `supported`
        object's support plane, then, if configured, keep its largest part."""
        window = _window(box, mask.shape)
        y0, y1, x0, x1 = window
        gated = np.zeros(mask.shape, dtype=bool)  # `mask` lies in the box: work on its window only
        gated[y0:y1, x0:x1] = self._gate_window(frame, mask[y0:y1, x0:x1], window, box[2] - box[0], supported)
        return gated

    def _gate_window(self, frame: Frame, mask: np.ndarray, window: tuple[int, int, int, int],
                     box_width: int, supported: bool) -> np.ndarray:
        """`_depth_gate` of `mask`, the frame's `window` (y0, y1, x0, x1) of the box."""
        import cv2

        c = self.config
        y0, y1, x0, x1 = window
        depth = frame.depth[y0:y1, x0:x1]
        valid = mask & (depth > 0)
        rows, cols = np.nonzero(valid)
        low = _heights(frame, rows + y0, cols + x0) < c.floor_height
        valid[rows[low], cols[low]] = False
        if not valid.any():
            return valid
        depths = depth[valid]
        margin = max(c.depth_margin, c.depth_margin_factor * box_width * float(np.median(depths))
                     / frame.intrinsics.fx)
        near, far = np.quantile(_dominant_run(depths, margin), c.depth_quantiles)
        at_depth = (depth >= near - margin) & (depth <= far + margin)
        gated = valid & at_depth
        if supported and c.support_gap > 0:
            scene = (depth > 0) & frame.scene_pixels()[y0:y1, x0:x1]
            gated = _off_support(frame, window, gated, at_depth & scene, c)
        if not c.largest_part:
            return gated
        edges = gated & _depth_edges_in(frame.depth, window, *c.depth_jump)
        inner = (gated & ~edges).astype(np.uint8)
        count, parts, stats, _ = cv2.connectedComponentsWithStats(inner, connectivity=4)
        if count <= 1:
            return gated
        areas = stats[1:, cv2.CC_STAT_AREA]
        large = np.zeros(count, dtype=bool)
        large[1:] = areas >= c.part_fraction * areas.max()
        kept = large[parts]
        grown = cv2.dilate(kept.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
        return kept | (edges & grown)  # with the rims of the kept parts


def _off_support(frame: Frame, window: tuple[int, int, int, int], mask: np.ndarray, region: np.ndarray,
                 config: SegmentationConfig) -> np.ndarray:
    """`mask` less the pixels within `support_gap` (m) above its support: the lowest horizontal
    plane (a height bin `support_gap` wide) that holds `support_share` or more of the
    `region`'s pixels (the window's scene pixels at the object's depth). Unchanged where there
    is no such plane, or where less than `support_kept` of the mask would be left (the plane is
    the object's own top seen from above)."""
    y0, _, x0, _ = window
    rows, cols = np.nonzero(region)
    in_mask = mask[rows, cols]
    if not in_mask.any():
        return mask
    gap = config.support_gap
    heights = _heights(frame, rows + y0, cols + x0)
    bins = np.floor((heights - heights.min()) / gap).astype(int)
    dense = np.flatnonzero(np.bincount(bins) >= config.support_share * heights.size)
    if dense.size == 0:
        return mask
    plane = float(np.median(heights[np.abs(bins - dense[0]) <= 1]))
    low = in_mask & (heights < plane + gap)
    if not low.any() or in_mask.sum() - low.sum() < config.support_kept * in_mask.sum():
        return mask
    kept = mask.copy()
    kept[rows[low], cols[low]] = False
    return kept


def _dominant_run(depths: np.ndarray, gap: float) -> np.ndarray:
    """The depths of the largest run of the sorted depths with no step above `gap`: the object,
    not the background seen past its rim (a few far pixels would otherwise set the far quantile)."""
    ordered = np.sort(depths)
    cuts = np.flatnonzero(np.diff(ordered) > gap) + 1
    runs = np.split(ordered, cuts)
    return max(runs, key=len)


def _heights(frame: Frame, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Height above the floor (world z) of the given pixels."""
    points = frame.pose.apply(frame.intrinsics.unproject(cols + 0.5, rows + 0.5, frame.depth[rows, cols]))
    return points[..., 2]


def _window(box: tuple[int, int, int, int], shape: tuple[int, int]) -> tuple[int, int, int, int]:
    """(y0, y1, x0, x1) of the box within an image of `shape`."""
    x0, y0, x1, y1 = box
    return max(0, y0), min(shape[0], max(0, y1)), max(0, x0), min(shape[1], max(0, x1))


def _depth_edges_in(depth: np.ndarray, window: tuple[int, int, int, int], absolute: float,
                    relative: float) -> np.ndarray:
    """`_depth_edges` of the pixels of `window` (y0, y1, x0, x1), their neighbours outside it
    included."""
    y0, y1, x0, x1 = window
    top, left = max(0, y0 - 1), max(0, x0 - 1)
    edges = _depth_edges(depth[top:y1 + 1, left:x1 + 1], absolute, relative)
    return edges[y0 - top:y0 - top + (y1 - y0), x0 - left:x0 - left + (x1 - x0)]


def _depth_edges(depth: np.ndarray, absolute: float, relative: float) -> np.ndarray:
    """Pixels whose depth jumps from a 4-neighbour's by more than absolute + relative * depth."""
    edges = np.zeros(depth.shape, dtype=bool)
    limit = absolute + relative * depth
    vertical = np.abs(np.diff(depth, axis=0)) > np.minimum(limit[1:], limit[:-1])
    horizontal = np.abs(np.diff(depth, axis=1)) > np.minimum(limit[:, 1:], limit[:, :-1])
    edges[1:] |= vertical
    edges[:-1] |= vertical
    edges[:, 1:] |= horizontal
    edges[:, :-1] |= horizontal
    return edges


def _relative_distances(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Squared distances from each row of `a` to each row of `b`, less each row's own |a|^2
    (the same for every b: it changes no row's order)."""
    return (b * b).sum(1)[None, :] - a @ (2.0 * b).T  # b, the smaller, scaled


def _nearest(points: np.ndarray, centres: np.ndarray) -> np.ndarray:
    return np.argmin(_relative_distances(points, centres), axis=1)
