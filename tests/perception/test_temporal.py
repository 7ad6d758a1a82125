"""The batch-of-10 rule: the most common label, the mean score of that label over the batch."""

from __future__ import annotations

import pytest

from vigil.perception.detection import Detection
from vigil.perception.temporal import TemporalConfig, track, vote

pytestmark = pytest.mark.fast

BOX = (10, 10, 30, 30)


def test_most_common_label_and_mean_score_over_the_batch():
    observations = [Detection("cup", 0.8, BOX)] * 6 + [Detection("spray_bottle", 0.9, BOX)] * 3
    label, confidence = vote(observations, batch=10)
    assert label == "cup"
    assert confidence == pytest.approx(6 * 0.8 / 10)  # the tenth frame saw nothing: it counts zero


def test_ties_go_to_the_larger_total_score():
    observations = [Detection("cup", 0.5, BOX)] * 5 + [Detection("hammer", 0.6, BOX)] * 5
    assert vote(observations, batch=10) == ("hammer", pytest.approx(0.3))


def test_vote_rejects_more_detections_than_frames():
    with pytest.raises(ValueError, match="cannot come from a batch of 2"):
        vote([Detection("cup", 0.5, BOX)] * 3, batch=2)


def test_tracks_link_overlapping_boxes_across_frames():
    moved = (12, 11, 32, 31)
    other = (80, 80, 90, 90)
    frames = [[Detection("cup", 0.7, BOX)], [Detection("cup", 0.6, moved), Detection("hammer", 0.4, other)],
              [Detection("cup", 0.8, moved)]]
    tracks = track(frames, TemporalConfig())
    assert sorted(len(t.observations) for t in tracks) == [1, 3]
    assert track(frames * 4, TemporalConfig(batch=12))  # a longer batch when configured


def test_track_rejects_an_oversized_batch():
    with pytest.raises(ValueError, match="got 11 frames; the batch is 10"):
        track([[]] * 11, TemporalConfig())
