"""Detections from the simulator's segmentation, with a seeded noise model.

Scores fall with the visible size and the distance of an object; detections are missed,
confused with another class, and invented (false positives) at rates set in config. It is the
fast detector for training the visual search and the reference for ablations. With
`score_model: calibrated` the scores, misses and false positives come instead from a score model
measured on the learned detector (`perception.score_calibration`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from vigil.config import check
from vigil.hal.language import DETECTABLE_CLASSES
from vigil.hal.types import Frame

from .detection import Detection
from .score_calibration import DEFAULT_CALIBRATION, ScoreCalibration

REFERENCE_PIXELS = 320 * 240  # pixel counts are scaled to this image size


def object_masks(frame: Frame) -> dict[str, tuple[str, np.ndarray]]:
    """(class, mask) of every object in view by name: an articulated object (the toolbox and its
    lid) renders as several instances of one name."""
    ids: dict[str, list[int]] = {}
    for instance in frame.labels:
        ids.setdefault(frame.names.get(instance, f"instance_{instance}"), []).append(instance)
    return {name: (frame.labels[group[0]], np.isin(frame.segmentation, group)) for name, group in ids.items()}


@dataclass(frozen=True)
class ObjectView:
    """How an object shows in a frame: its box, visible pixels, median depth and whether the
    frame's border cuts it."""

    box: tuple[int, int, int, int]
    pixels: int
    distance: float
    truncated: bool

    @classmethod
    def of(cls, frame: Frame, mask: np.ndarray) -> ObjectView:
        rows, cols = np.nonzero(mask)
        box = (int(cols.min()), int(rows.min()), int(cols.max()) + 1, int(rows.max()) + 1)
        height, width = mask.shape
        truncated = box[0] == 0 or box[1] == 0 or box[2] == width or box[3] == height
        distance = frame.median_depth(mask)
        return cls(box, int(mask.sum()), np.inf if distance is None else distance, truncated)

    def reference_pixels(self, image_pixels: int) -> float:
        """Visible pixels scaled to a 320x240 image."""
        return self.pixels * REFERENCE_PIXELS / image_pixels


@dataclass(frozen=True)
class SimDetectorConfig:
    classes: tuple[str, ...] = DETECTABLE_CLASSES
    pixel_scale: float = 150.0  # visible pixels (at 320x240) giving a size term of 1 - 1/e
    near_distance: float = 1.5  # m; no distance penalty closer than this
    distance_scale: float = 3.0  # m; the distance term decays by 1/e over this beyond `near`
    truncated_factor: float = 0.8  # score factor for objects cut by the image border
    score_noise: float = 0.05  # standard deviation of additive score noise
    miss_rate: float = 0.05
    confusion_rate: float = 0.03
    confusion_factor: float = 0.7  # score factor of a confused detection
    false_positives_per_frame: float = 0.05
    false_positive_score: tuple[float, float] = (0.3, 0.55)
    min_pixels: int = 4  # at the frame's own resolution
    min_score: float = 0.1  # weaker detections are not reported
    masks: bool = True  # report each object's mask; False: boxes alone, as a box detector gives
    # parametric: the model above; calibrated: scores, misses and false positives measured on the
    # learned detector (the rates and noise above are then unused); mixed: either, drawn per
    # episode (reset), the calibrated one in `calibrated_share` of them
    score_model: Literal["parametric", "calibrated", "mixed"] = "parametric"
    calibration: str | None = None  # calibrated: the model file (None: the shipped learned detector's)
    calibrated_share: float = 0.5
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("miss_rate", "confusion_rate", "truncated_factor", "confusion_factor", "min_score",
                     "calibrated_share"):
            value = getattr(self, name)
            check(0.0 <= value <= 1.0, f"{name}: {value} is outside [0, 1]")
        check(self.pixel_scale > 0 and self.distance_scale > 0, "pixel_scale and distance_scale must be > 0")
        check(len(self.classes) > 0, "classes: need at least one class")
        check(self.score_model in ("parametric", "calibrated", "mixed"),
              f"score_model: {self.score_model!r} is not one of parametric, calibrated, mixed")


class SimDetector:
    frame_size = None  # any resolution: scores are scaled to REFERENCE_PIXELS
    needs_segmentation = True

    def __init__(self, config: SimDetectorConfig | None = None) -> None:
        self.config = config or SimDetectorConfig()
        self.classes = self.config.classes
        self._rng = np.random.default_rng(self.config.seed)
        self.measured = (ScoreCalibration.load(self.config.calibration or DEFAULT_CALIBRATION)
                         if self.config.score_model != "parametric" else None)
        self.calibration = self.measured if self.config.score_model == "calibrated" else None  # in use
        self._latents: dict[str, np.ndarray] = {}  # calibrated: each object's (detect, score) latents

    def reset(self, seed: int | None = None) -> None:
        self._rng = np.random.default_rng(self.config.seed if seed is None else seed)
        self._latents = {}
        if self.config.score_model == "mixed":
            self.calibration = self.measured if self._rng.random() < self.config.calibrated_share else None

    def clean_score(self, pixels: int, distance: float, truncated: bool, image_pixels: int) -> float:
        """Noise-free score of an object showing `pixels` pixels at `distance` metres."""
        c = self.config
        size = 1.0 - np.exp(-pixels * REFERENCE_PIXELS / image_pixels / c.pixel_scale)
        far = np.exp(-max(0.0, distance - c.near_distance) / c.distance_scale)
        return float(size * far * (c.truncated_factor if truncated else 1.0))

    def detect(self, frame: Frame) -> list[Detection]:
        if frame.segmentation is None:
            raise ValueError(
                "SimDetector needs frames with ground-truth segmentation "
                "(set sim.segmentation: true in the backend config)"
            )
        detections = [
            d
            for d in (
                self._detect_object(frame, mask, label, name)
                for name, (label, mask) in object_masks(frame).items()
                if label in self.classes
            )
            if d is not None
        ]
        return detections + self._false_positives(frame)

    def _detect_object(self, frame: Frame, mask: np.ndarray, label: str, name: str) -> Detection | None:
        c = self.config
        if mask.sum() < c.min_pixels:
            return None
        if self.calibration is None and self._rng.random() < c.miss_rate:
            return None
        view = ObjectView.of(frame, mask)
        if self.calibration is not None:
            score = self.calibration.score(label, view.reference_pixels(mask.size), view.distance,
                                           view.truncated, self._latent(name))
        else:
            score = self.clean_score(view.pixels, view.distance, view.truncated, mask.size)
            score += self._rng.normal(0, c.score_noise)
            if self._rng.random() < c.confusion_rate and len(self.classes) > 1:
                label = str(self._rng.choice([k for k in self.classes if k != label]))
                score *= c.confusion_factor
        score = float(np.clip(score, 0.0, 1.0))
        return Detection(label, score, view.box, mask if c.masks else None) if score >= c.min_score else None

    def _latent(self, name: str) -> np.ndarray:
        """`name`'s latents one frame on (fresh at its first sighting of the episode)."""
        previous = self._latents.get(name)
        latent = (self._rng.normal(size=2) if previous is None
                  else self.calibration.persistence.step(previous, self._rng))
        self._latents[name] = latent
        return latent

    def _false_positives(self, frame: Frame) -> list[Detection]:
        c = self.config
        shape = frame.depth.shape
        if self.calibration is not None:
            return [Detection(label, score, self._random_box(shape))
                    for label, score in self.calibration.false_positives(self._rng) if label in self.classes]
        made = []
        for _ in range(self._rng.poisson(c.false_positives_per_frame)):
            box = self._random_box(shape)
            label = str(self._rng.choice(self.classes))
            made.append(Detection(label, float(self._rng.uniform(*c.false_positive_score)), box))
        return made

    def _random_box(self, shape: tuple[int, int]) -> tuple[int, int, int, int]:
        height, width = shape
        w, h = (int(self._rng.integers(max(2, n // 20), max(3, n // 4))) for n in (width, height))
        x0, y0 = int(self._rng.integers(0, width - w)), int(self._rng.integers(0, height - h))
        return (x0, y0, x0 + w, y0 + h)
