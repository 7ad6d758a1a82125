"""A detector's score model measured on renders: per class, the chance that an object in view is
reported at all and the score it is reported at, as functions of its visible size, distance and
truncation by the frame, plus the rate and scores of reports that match no object.

Fitted to the learned detector's reports (`vigil calibrate-detector`), it lets the simulated
detector, which reads the simulator's segmentation and runs at simulation speed, report what the
learned detector would, so that a search policy trained on it meets the same detections on a
camera. Each class is fitted with its coefficients drawn toward those of all classes pooled
(ridge shrinkage), so that rare classes borrow strength from the others.

The learned detector gives the same view the same score; what the model leaves unexplained
(pose, occlusion, lighting) stays with an object from one frame to the next. So the chance draws
are not fresh each frame: each object carries two standard normal latents, one for whether it is
reported and one for its score, that move from frame to frame as an AR(1) process with the
correlations measured between an object's consecutive sightings (`Persistence`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.special import ndtr

from vigil.config import ConfigError
from vigil.io import write_json_atomic

FEATURES = ("bias", "log_pixels", "distance_m", "truncated")
MAX_DISTANCE_M = 8.0  # distances beyond are taken at this value (the lab is smaller)
SCORE_QUANTILES = 21  # stored quantiles of the unmatched reports' scores
DEFAULT_CALIBRATION = Path(__file__).resolve().parent / "weights" / "learned_detector_scores.json"


@dataclass(frozen=True)
class Sighting:
    """One object in view: its class, visible pixels (scaled to 320x240), median depth (m),
    whether the frame's border cuts it, and the score a detector reported it at (0: not reported)."""

    label: str
    pixels: float
    distance: float
    truncated: bool
    score: float
    object: str = ""  # the object's name, with `walk` and `step`: where consecutive sightings lie
    walk: int = -1
    step: int = -1


def features(pixels: float, distance: float, truncated: bool) -> np.ndarray:
    return np.array([1.0, np.log(max(pixels, 1.0)), min(distance, MAX_DISTANCE_M), float(truncated)])


@dataclass(frozen=True)
class Persistence:
    """Frame-to-frame correlation of an object's latents: whether it is reported, its score."""

    detect: float = 0.0
    score: float = 0.0

    def step(self, latent: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """The latents (detect, score) one frame on."""
        rho = np.array([self.detect, self.score])
        return rho * latent + np.sqrt(1.0 - rho**2) * rng.normal(size=2)


def _score_logit(score: np.ndarray | float) -> np.ndarray:
    """The logit of a score, kept finite for scores of 0 (not reported) and 1."""
    p = np.clip(score, 0.02, 0.98)
    return np.log(p / (1.0 - p))


def _sigmoid(z: np.ndarray | float) -> np.ndarray | float:
    return 1.0 / (1.0 + np.exp(-z))


def fit_logistic(x: np.ndarray, y: np.ndarray, prior: np.ndarray, strength: float,
                 iterations: int = 50) -> np.ndarray:
    """Logistic regression by Newton's method, with a ridge pulling the weights toward `prior`."""
    w = prior.copy()
    for _ in range(iterations):
        p = _sigmoid(x @ w)
        gradient = x.T @ (p - y) + strength * (w - prior)
        hessian = (x * (p * (1 - p))[:, None]).T @ x + strength * np.eye(len(w))
        step = np.linalg.solve(hessian, gradient)
        w -= step
        if np.abs(step).max() < 1e-8:
            break
    return w


def fit_linear(x: np.ndarray, y: np.ndarray, prior: np.ndarray, strength: float) -> np.ndarray:
    """Least squares with a ridge pulling the weights toward `prior`."""
    return np.linalg.solve(x.T @ x + strength * np.eye(x.shape[1]), x.T @ y + strength * prior)


@dataclass(frozen=True)
class ClassScores:
    detect: np.ndarray  # logistic weights over FEATURES: reported at or above the floor
    score: np.ndarray  # linear weights over FEATURES: logit of the score when reported
    score_sigma: float  # residual standard deviation of that logit
    false_positives_per_frame: float
    false_positive_scores: np.ndarray  # quantiles

    def report_chance(self, x: np.ndarray) -> float:
        """The chance that an object with features `x` is reported at all."""
        return float(_sigmoid(x @ self.detect))

    def as_dict(self) -> dict:
        return {"detect": self.detect.tolist(), "score": self.score.tolist(), "score_sigma": self.score_sigma,
                "false_positives_per_frame": self.false_positives_per_frame,
                "false_positive_scores": self.false_positive_scores.tolist()}


class ScoreCalibration:
    """The measured score model of one detector, by class."""

    def __init__(self, classes: dict[str, ClassScores], floor: float, persistence: Persistence | None = None,
                 source: dict | None = None) -> None:
        self.classes = classes
        self.floor = floor
        self.persistence = persistence or Persistence()
        self.source = source or {}

    def score(self, label: str, pixels: float, distance: float, truncated: bool,
              latent: np.ndarray) -> float:
        """The score of an object in view whose latents (detect, score) are `latent`; 0.0 when it
        is not reported."""
        model = self.classes.get(label)
        if model is None:
            return 0.0
        x = features(pixels, distance, truncated)
        if ndtr(latent[0]) >= model.report_chance(x):
            return 0.0
        logit = x @ model.score + model.score_sigma * latent[1]
        return float(np.clip(_sigmoid(logit), self.floor, 1.0))

    def false_positives(self, rng: np.random.Generator) -> list[tuple[str, float]]:
        """(class, score) of each report that matches no object, for one frame."""
        made = []
        for label, model in self.classes.items():
            for _ in range(rng.poisson(model.false_positives_per_frame)):
                quantiles = model.false_positive_scores
                levels = np.linspace(0, 1, len(quantiles))
                made.append((label, float(np.interp(rng.random(), levels, quantiles))))
        return made

    def save(self, path: str | Path) -> Path:
        return write_json_atomic(path, {
            "features": list(FEATURES), "floor": self.floor, "source": self.source,
            "persistence": {"detect": self.persistence.detect, "score": self.persistence.score},
            "classes": {label: model.as_dict() for label, model in self.classes.items()}})

    @classmethod
    def load(cls, path: str | Path) -> ScoreCalibration:
        path = Path(path)
        try:
            data = json.loads(path.read_text())
            if data["features"] != list(FEATURES):
                raise ValueError(f"features {data['features']}, expected {list(FEATURES)}")
            classes = {label: ClassScores(np.array(m["detect"]), np.array(m["score"]),
                                          float(m["score_sigma"]), float(m["false_positives_per_frame"]),
                                          np.array(m["false_positive_scores"]))
                       for label, m in data["classes"].items()}
            return cls(classes, float(data["floor"]), Persistence(**data["persistence"]), data.get("source"))
        except FileNotFoundError:
            raise ConfigError(f"score calibration {path} does not exist: run `vigil calibrate-detector` "
                              "or set detector.sim.calibration to an existing file") from None
        except (ValueError, KeyError, TypeError) as error:
            raise ConfigError(f"score calibration {path} is not one `vigil calibrate-detector` writes "
                              f"({error}); fit it again") from None


def consecutive_pairs(sightings: list[Sighting]) -> list[tuple[int, int]]:
    """Indices of the sightings of one object in one walk, one step apart."""
    at = {(s.walk, s.object, s.step): i for i, s in enumerate(sightings) if s.object}
    return [(i, at[(s.walk, s.object, s.step + 1)]) for i, s in enumerate(sightings)
            if s.object and (s.walk, s.object, s.step + 1) in at]


def fit_persistence(sightings: list[Sighting], calibration: ScoreCalibration,
                    draws: int = 50) -> Persistence:
    """The latents' correlations that reproduce how often an object reported in one frame is
    reported in the next, and how its score residuals correlate; zero without pairs."""
    pairs = consecutive_pairs(sightings)
    if len(pairs) < 20:
        return Persistence()
    floor = calibration.floor
    reported = np.array([[sightings[i].score >= floor, sightings[j].score >= floor] for i, j in pairs])
    p = np.array([[_report_chance(calibration, sightings[k]) for k in pair] for pair in pairs])
    both = np.mean(reported.all(axis=1))
    z = np.random.default_rng(0).normal(size=(draws, len(pairs), 2))
    first = ndtr(z[..., 0]) < p[:, 0]

    def simulated_both(rho: float) -> float:
        return float(np.mean(first & (ndtr(rho * z[..., 0] + np.sqrt(1 - rho**2) * z[..., 1]) < p[:, 1])))

    grid = np.linspace(0.0, 0.95, 20)
    detect = float(grid[np.argmin([abs(simulated_both(r) - both) for r in grid])])
    hits = [(i, j) for (i, j), r in zip(pairs, reported, strict=True) if r.all()]
    residuals = np.array([[_score_residual(calibration, sightings[k]) for k in pair] for pair in hits])
    score = float(np.clip(np.corrcoef(residuals.T)[0, 1], 0.0, 0.95)) if len(hits) >= 20 else 0.0
    return Persistence(detect, score)


def _report_chance(calibration: ScoreCalibration, s: Sighting) -> float:
    return calibration.classes[s.label].report_chance(features(s.pixels, s.distance, s.truncated))


def _score_residual(calibration: ScoreCalibration, s: Sighting) -> float:
    model = calibration.classes[s.label]
    predicted = features(s.pixels, s.distance, s.truncated) @ model.score
    return float(_score_logit(s.score) - predicted) / model.score_sigma


def fit_calibration(sightings: list[Sighting], unmatched: list[tuple[str, float]], frames: int, floor: float,
                    strength: float = 5.0, source: dict | None = None) -> ScoreCalibration:
    """Fit each class's model to `sightings` and `unmatched` reports (class, score) over `frames`."""
    if not sightings or frames <= 0:
        raise ConfigError("no objects in view to calibrate on: render more layouts")
    x = np.stack([features(s.pixels, s.distance, s.truncated) for s in sightings])
    reported = np.array([s.score >= floor for s in sightings], dtype=float)
    logit = _score_logit(np.array([s.score for s in sightings]))
    labels = np.array([s.label for s in sightings])
    zero = np.zeros(len(FEATURES))
    pooled_detect = fit_logistic(x, reported, zero, 1e-3)
    pooled_score = fit_linear(x[reported > 0], logit[reported > 0], zero, 1e-3)
    classes = {}
    for label in sorted(set(labels)):
        rows = labels == label
        hit = rows & (reported > 0)
        detect = fit_logistic(x[rows], reported[rows], pooled_detect, strength)
        score = fit_linear(x[hit], logit[hit], pooled_score, strength) if hit.any() else pooled_score
        residual = logit[hit] - x[hit] @ score
        sigma = float(np.sqrt((residual**2).sum() / max(1, hit.sum() - 1))) if hit.sum() > 1 else 0.5
        scores = np.array([s for lab, s in unmatched if lab == label])
        quantiles = (np.quantile(scores, np.linspace(0, 1, SCORE_QUANTILES)) if len(scores)
                     else np.full(SCORE_QUANTILES, floor))
        classes[str(label)] = ClassScores(detect, score, sigma, len(scores) / frames, quantiles)
    calibration = ScoreCalibration(classes, floor, source=source)
    calibration.persistence = fit_persistence(sightings, calibration)
    return calibration
