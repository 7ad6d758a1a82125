"""The calibrated score model: fitted to sightings it recovers their rates, it survives a round
trip to disk, a bad file is named, and the simulated detector reports by it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vigil.config import ConfigError
from vigil.perception.score_calibration import ScoreCalibration, Sighting, fit_calibration
from vigil.perception.sim_detector import SimDetector, SimDetectorConfig

from .conftest import square_frame

pytestmark = pytest.mark.fast

FLOOR = 0.1


def synthetic_sightings(rng: np.random.Generator, n: int = 4000) -> list[Sighting]:
    """Cups reported less often far away and when cut by the border; doors never reported."""
    made = []
    for _ in range(n):
        label = "cup" if rng.random() < 0.8 else "door"
        pixels, distance = float(rng.uniform(20, 3000)), float(rng.uniform(0.5, 5.0))
        truncated = bool(rng.random() < 0.3)
        chance = (0.9 if distance < 2.5 else 0.3) * (0.3 if truncated else 1.0)
        reported = label == "cup" and rng.random() < chance
        score = float(rng.uniform(0.4, 0.8)) if reported else 0.0
        made.append(Sighting(label, pixels, distance, truncated, score))
    return made


def rate(calibration: ScoreCalibration, sightings: list[Sighting], rng: np.random.Generator) -> float:
    scores = [calibration.score(s.label, s.pixels, s.distance, s.truncated, rng.normal(size=2))
              for s in sightings]
    return float(np.mean(np.array(scores) >= FLOOR))


def test_the_fitted_model_reports_objects_at_the_rates_it_was_fitted_to():
    rng = np.random.default_rng(0)
    sightings = synthetic_sightings(rng)
    calibration = fit_calibration(sightings, [("cup", 0.3)] * 50, frames=1000, floor=FLOOR)
    near = [s for s in sightings if s.label == "cup" and s.distance < 2.0 and not s.truncated]
    far_cut = [s for s in sightings if s.label == "cup" and s.distance > 3.0 and s.truncated]
    doors = [s for s in sightings if s.label == "door"]
    assert rate(calibration, near, rng) == pytest.approx(0.9, abs=0.08)
    assert rate(calibration, far_cut, rng) == pytest.approx(0.09, abs=0.06)
    assert rate(calibration, doors, rng) < 0.02
    scores = [calibration.score(s.label, s.pixels, s.distance, s.truncated, rng.normal(size=2))
              for s in near]
    assert np.median([s for s in scores if s > 0]) == pytest.approx(0.6, abs=0.06)
    assert calibration.classes["cup"].false_positives_per_frame == pytest.approx(0.05)


def test_a_calibration_survives_a_round_trip_and_a_bad_file_is_named(tmp_path):
    calibration = fit_calibration(synthetic_sightings(np.random.default_rng(1), 500), [], 100, FLOOR,
                                  source={"layouts": 3})
    loaded = ScoreCalibration.load(calibration.save(tmp_path / "scores.json"))
    assert loaded.source == {"layouts": 3} and loaded.floor == FLOOR
    assert np.allclose(loaded.classes["cup"].detect, calibration.classes["cup"].detect)
    with pytest.raises(ConfigError, match="missing.json.*does not exist"):
        ScoreCalibration.load(tmp_path / "missing.json")
    (tmp_path / "bad.json").write_text('{"features": ["bias"]}')
    with pytest.raises(ConfigError, match="bad.json.*fit it again"):
        ScoreCalibration.load(tmp_path / "bad.json")


def test_the_simulated_detector_reports_by_its_calibration(tmp_path):
    rng = np.random.default_rng(2)
    never_cups = [Sighting("cup", float(rng.uniform(20, 3000)), float(rng.uniform(0.5, 5)), False, 0.0)
                  for _ in range(300)]
    calibration = fit_calibration(never_cups, [("cup", 0.45)] * 3000, frames=1000, floor=FLOOR)
    path = calibration.save(tmp_path / "c.json")
    config = SimDetectorConfig(score_model="calibrated", calibration=str(path))
    detector = SimDetector(config)
    frame = square_frame()
    reports = [d for _ in range(200) for d in detector.detect(frame)]
    assert reports, "three false positives a frame were expected"
    assert all(d.mask is None and d.score == pytest.approx(0.45) for d in reports)  # none is the cup itself
    parametric = SimDetector(dataclasses.replace(config, score_model="parametric"))
    assert any(d.mask is not None for _ in range(20) for d in parametric.detect(frame))
    with pytest.raises(ConfigError, match="score_model"):
        SimDetectorConfig(score_model="learned")


def test_an_object_reported_in_one_frame_is_reported_in_the_next_as_often_as_measured(tmp_path):
    """Walks where each cup is either always or never reported: the fitted detect latent is
    persistent, and the simulated detector then keeps reporting a cup it reported."""
    rng = np.random.default_rng(3)
    sightings = []
    for walk in range(150):
        visible = rng.random() < 0.5
        for step in range(8):
            score = float(rng.uniform(0.3, 0.7)) if visible else 0.0
            sightings.append(Sighting("cup", 1000.0, 2.0, False, score, "cup_0", walk, step))
    calibration = fit_calibration(sightings, [], frames=1200, floor=FLOOR)
    assert calibration.persistence.detect >= 0.85
    path = calibration.save(tmp_path / "c.json")
    detector = SimDetector(SimDetectorConfig(score_model="calibrated", calibration=str(path)))
    frame = square_frame()
    repeats = []
    for episode in range(40):
        detector.reset(episode)
        seen = [any(d.label == "cup" and d.mask is not None for d in detector.detect(frame))
                for _ in range(6)]
        repeats += [a == b for a, b in zip(seen, seen[1:], strict=False)]
    assert np.mean(repeats) >= 0.85  # independent draws at p = 0.5 would repeat half the time


def test_the_mixed_model_draws_the_calibrated_one_in_its_share_of_episodes(tmp_path):
    rng = np.random.default_rng(4)
    never_cups = [Sighting("cup", float(rng.uniform(20, 3000)), float(rng.uniform(0.5, 5)), False, 0.0)
                  for _ in range(300)]
    path = fit_calibration(never_cups, [], frames=1000, floor=FLOOR).save(tmp_path / "c.json")
    detector = SimDetector(SimDetectorConfig(score_model="mixed", calibration=str(path), calibrated_share=0.3,
                                             miss_rate=0.0))
    frame, seen = square_frame(), []
    for episode in range(200):
        detector.reset(episode)
        seen.append(any(d.label == "cup" and d.mask is not None for d in detector.detect(frame)))
    assert np.mean(seen) == pytest.approx(0.7, abs=0.08)  # the parametric model sees the cup
