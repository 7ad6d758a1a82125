"""Which detector the perception pipeline runs, as config: the simulator's noisy detector or
the learned Faster R-CNN at its operating point (weights and reporting threshold)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from vigil.config import check

from .detection import Detector
from .sim_detector import SimDetector, SimDetectorConfig


@dataclass(frozen=True)
class DetectorConfig:
    backend: Literal["sim", "learned"] = "sim"
    sim: SimDetectorConfig = field(default_factory=SimDetectorConfig)
    weights: str | None = None  # learned: the checkpoint (None: the shipped weights)
    score_threshold: float | None = None  # learned: report from this score on (None: the weights')
    threads: int | None = None  # learned: torch threads (None: the weights'; 1 where processes share cores)
    # learned: of two boxes of different classes overlapping this much (IoU), only the stronger
    # is reported (None: the weights', which report both)
    cross_class_iou: float | None = None

    def __post_init__(self) -> None:
        check(self.score_threshold is None or 0.0 <= self.score_threshold <= 1.0,
              f"score_threshold: {self.score_threshold} not in [0, 1]")
        check(self.threads is None or self.threads >= 1, f"threads: {self.threads} must be >= 1")
        check(self.cross_class_iou is None or 0.0 < self.cross_class_iou <= 1.0,
              f"cross_class_iou: {self.cross_class_iou} not in (0, 1]")


def learned_weights(config: DetectorConfig) -> Path:
    """The learned detector's checkpoint: the configured one, else the shipped weights."""
    from .learned_detector import DEFAULT_WEIGHTS

    return Path(config.weights) if config.weights else DEFAULT_WEIGHTS


def make_detector(config: DetectorConfig) -> Detector:
    """The configured detector."""
    if config.backend == "sim":
        return SimDetector(config.sim)
    from .learned_detector import LearnedDetector

    return LearnedDetector(learned_weights(config), score_threshold=config.score_threshold,
                           threads=config.threads, cross_class_iou=config.cross_class_iou)
