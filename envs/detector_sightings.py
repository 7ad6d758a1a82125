"""What the learned detector reports about each object in view, on the search's own frames
(random search actions in seeded layouts, at the learned detector's 320x240): the measurement
that the simulated detector's score model is calibrated to, and compared with.

A learned report counts for an object when its class is the object's and its box overlaps the
object's visible box at IoU >= 0.3 (a learned box may reach over the hidden part); the best such
score is the object's. Other reports that overlap an object of their class are second boxes of it
and dropped; the rest, reports of nothing there, are kept as unmatched (class, score).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from tqdm import tqdm

from vigil.config import replace
from vigil.hal.types import Frame
from vigil.perception.detection import Detector, box_intersection
from vigil.perception.score_calibration import Sighting
from vigil.perception.sim_detector import ObjectView, SimDetector, object_masks
from vigil.perception.temporal import box_iou

from .actions import SearchAction
from .config import SearchEnvConfig
from .factory import make_search_env

MATCH_IOU = 0.3


@dataclass
class SightingLog:
    """Per object in view: the learned detector's sighting and the simulated model's clean score."""

    sightings: list[Sighting] = field(default_factory=list)
    model_scores: list[float] = field(default_factory=list)  # the parametric model, without noise
    unmatched: list[tuple[str, float]] = field(default_factory=list)
    frames: int = 0


def record_sightings(first_seed: int, layouts: int, views: int, floor: float,
                     config: SearchEnvConfig | None = None) -> SightingLog:
    """Walk `views` random search actions in each of `layouts` layouts (seeds first_seed, +2, ...),
    running the learned detector from a reporting floor of `floor` on every frame."""
    config = replace(config or SearchEnvConfig(),
                     {"detector.backend": "learned", "detector.score_threshold": floor})
    env = make_search_env(config, seed=0)
    model = SimDetector(config.detector.sim)
    rng = np.random.default_rng(first_seed)
    log = SightingLog()
    try:
        for k in tqdm(range(layouts), desc="sightings", unit="layout"):
            env.reset(env.reset_input(first_seed + 2 * k))
            for step in range(views):
                env.apply(SearchAction(int(rng.integers(len(SearchAction)))))
                _record_frame(env.robot.camera.read(), env.detector, model, log, (k, step))
    finally:
        env.robot.close()
    return log


def _record_frame(frame: Frame, detector: Detector, model: SimDetector, log: SightingLog,
                  when: tuple[int, int]) -> None:
    """Record the frame's sightings; `when` is (walk, step)."""
    learned = detector.detect(frame)
    matched: set[int] = set()
    views = []
    for name, (label, mask) in object_masks(frame).items():
        if label not in model.classes or mask.sum() < model.config.min_pixels:
            continue
        view = ObjectView.of(frame, mask)
        views.append((label, view))
        hits = [i for i, d in enumerate(learned)
                if d.label == label and box_iou(d.box, view.box) >= MATCH_IOU]
        matched.update(hits)
        log.sightings.append(Sighting(label, view.reference_pixels(mask.size), view.distance, view.truncated,
                                      max((learned[i].score for i in hits), default=0.0), name, *when))
        log.model_scores.append(model.clean_score(view.pixels, view.distance, view.truncated, mask.size))
    log.unmatched.extend((d.label, d.score) for i, d in enumerate(learned) if i not in matched
                         and not any(kind == d.label and box_intersection(d.box, seen.box) > 0
                                     for kind, seen in views))
    log.frames += 1
