"""Which detector the perception pipeline runs, as config: the simulator's noisy detector or
the learned Faster R-CNN at its operating point (weights and reporting threshold)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from vigil.config import ConfigError, check

from .detection import Detector
from .sim_detector import SimDetector, SimDetectorConfig


@dataclass(frozen=True)
class DetectorConfig:
    backend: Literal["sim", "learned"] = "sim"
    sim: SimDetectorConfig = field(default_factory=SimDetectorConfig)
    weights: str | None = None  # learned: the checkpoint (None: the shipped weights)
    score_threshold: float | None = None  # learned: report from this score on (None: the weights')

    def __post_init__(self) -> None:
        check(self.score_threshold is None or 0.0 <= self.score_threshold <= 1.0,
              f"score_threshold: {self.score_threshold} not in [0, 1]")


def make_detector(config: DetectorConfig, weights: str | Path | None = None) -> Detector:
    """The configured detector; `weights` replaces the configured checkpoint of a learned one."""
    if config.backend == "sim":
        return SimDetector(config.sim)
    from .learned_detector import DEFAULT_WEIGHTS, LearnedDetector

    path = Path(weights or config.weights or DEFAULT_WEIGHTS)
    if not path.is_file():
        raise ConfigError(f"detector: no learned detector weights at {path}; "
                          "run `vigil train-detector` first")
    return LearnedDetector(path, score_threshold=config.score_threshold)

