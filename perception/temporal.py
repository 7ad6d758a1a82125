"""Temporal confidence (the paper's rule): over a batch of consecutive frames an object's label
is the most common one and its confidence the mean score of that label over the batch."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from vigil.config import check

from .detection import Detection, box_area, box_intersection


@dataclass(frozen=True)
class TemporalConfig:
    batch: int = 10  # frames per decision (the paper: 10 at 30 fps)
    match_iou: float = 0.3  # box overlap that links a detection to a track
    min_confidence: float = 0.15  # tracks below this batch confidence are dropped

    def __post_init__(self) -> None:
        check(self.batch >= 1, f"batch: {self.batch} must be >= 1")
        check(0.0 < self.match_iou <= 1.0, f"match_iou: {self.match_iou} is outside (0, 1]")
        check(0.0 <= self.min_confidence <= 1.0, f"min_confidence: {self.min_confidence} is outside [0, 1]")


@dataclass
class Track:
    """Detections of one object across the batch: (frame index, detection) pairs."""

    observations: list[tuple[int, Detection]] = field(default_factory=list)

    @property
    def box(self) -> tuple[int, int, int, int]:
        return self.observations[-1][1].box


def vote(observations: list[Detection], batch: int) -> tuple[str, float]:
    """The most common label (ties: the larger total score) and the mean score of that label
    over `batch` frames, a frame without it counting zero."""
    if not observations:
        raise ValueError("vote needs at least one detection")
    if len(observations) > batch:
        raise ValueError(f"{len(observations)} detections cannot come from a batch of {batch} frames")
    counts = Counter(d.label for d in observations)
    totals = Counter()
    for d in observations:
        totals[d.label] += d.score
    label = max(counts, key=lambda k: (counts[k], totals[k]))
    return label, totals[label] / batch


def box_iou(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> float:
    inter = box_intersection(a, b)
    return inter / (box_area(a) + box_area(b) - inter) if inter else 0.0


def track(batch: list[list[Detection]], config: TemporalConfig) -> list[Track]:
    """Link the detections of consecutive frames by box overlap (greedy, best first); a track
    takes at most one detection per frame."""
    if len(batch) > config.batch:
        raise ValueError(f"got {len(batch)} frames; the batch is {config.batch}")
    tracks: list[Track] = []
    for index, detections in enumerate(batch):
        pairs = sorted(((box_iou(t.box, d.box), ti, di) for ti, t in enumerate(tracks)
                        for di, d in enumerate(detections)), reverse=True)
        used_tracks: set[int] = set()
        used_detections: set[int] = set()
        for iou, ti, di in pairs:
            if iou < config.match_iou:
                break
            if ti in used_tracks or di in used_detections:
                continue
            tracks[ti].observations.append((index, detections[di]))
            used_tracks.add(ti)
            used_detections.add(di)
        tracks.extend(Track([(index, d)]) for di, d in enumerate(detections) if di not in used_detections)
    return tracks
