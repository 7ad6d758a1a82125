"""Objects rendered as several instances (the toolbox and its lid) are one object."""

from __future__ import annotations

import dataclasses

import numpy as np

from vigil.perception.detection import Detection
from vigil.perception.segmentation import ground_truth_mask
from vigil.perception.sim_detector import SimDetector, SimDetectorConfig, object_masks

from .conftest import square_frame


def two_part_frame():
    frame = square_frame()
    segmentation = frame.segmentation.copy()
    segmentation[40:80, 60:70] = 3  # the block's left strip is a second part of the same object
    return dataclasses.replace(frame, segmentation=segmentation, labels={**frame.labels, 3: "cup"},
                               names={**frame.names, 3: "cup_0"})


def test_parts_of_one_name_make_one_mask():
    masks = object_masks(two_part_frame())
    assert set(masks) == {"floor", "cup_0"}
    label, mask = masks["cup_0"]
    assert label == "cup" and mask.sum() == 40 * 40


def test_one_detection_and_one_ground_truth_mask_per_object():
    frame = two_part_frame()
    quiet = SimDetectorConfig(miss_rate=0.0, confusion_rate=0.0, false_positives_per_frame=0.0)
    detections = [d for d in SimDetector(quiet).detect(frame) if d.label == "cup"]
    assert len(detections) == 1 and detections[0].box == (60, 40, 100, 80)
    truth = ground_truth_mask(frame, Detection("cup", 0.9, (52, 32, 108, 88)))
    assert np.array_equal(truth, (frame.segmentation == 2) | (frame.segmentation == 3))


def test_without_masks_the_simulated_detector_reports_the_same_boxes_and_scores_alone():
    frame = two_part_frame()
    quiet = SimDetectorConfig(miss_rate=0.0, confusion_rate=0.0, false_positives_per_frame=0.0)
    with_masks = SimDetector(quiet).detect(frame)
    boxes_only = SimDetector(dataclasses.replace(quiet, masks=False)).detect(frame)
    assert [(d.label, d.box, d.score) for d in boxes_only] == [(d.label, d.box, d.score) for d in with_masks]
    assert all(d.mask is not None for d in with_masks) and all(d.mask is None for d in boxes_only)
