"""Sightings on the search's frames: every object in view is recorded with the learned detector's
score, and a calibration fitted to them loads and reports."""

from __future__ import annotations

import numpy as np

from vigil.envs.detector_sightings import record_sightings
from vigil.hal.language import DETECTABLE_CLASSES
from vigil.perception.score_calibration import ScoreCalibration, fit_calibration


def test_sightings_of_a_short_walk_fit_a_calibration_that_reports(tmp_path):
    log = record_sightings(first_seed=4_200_000, layouts=1, views=3, floor=0.1)
    assert log.frames == 3 and log.sightings and len(log.model_scores) == len(log.sightings)
    assert all(s.label in DETECTABLE_CLASSES and s.pixels > 0 and 0.0 <= s.score <= 1.0
               for s in log.sightings)
    assert all(0.1 <= score <= 1.0 for _, score in log.unmatched)
    assert any(s.score >= 0.1 for s in log.sightings), "the learned detector saw nothing in three frames"
    path = fit_calibration(log.sightings, log.unmatched, log.frames, 0.1).save(tmp_path / "scores.json")
    calibration = ScoreCalibration.load(path)
    seen = log.sightings[0]
    scores = [calibration.score(seen.label, seen.pixels, seen.distance, seen.truncated,
                                np.random.default_rng(k).normal(size=2)) for k in range(50)]
    assert all(s == 0.0 or 0.1 <= s <= 1.0 for s in scores)
