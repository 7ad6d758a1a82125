"""Average precision at IoU 0.5, on hand-made predictions."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.perception.average_precision import average_precision, box_iou_matrix

pytestmark = pytest.mark.fast

BOX = np.array([[10.0, 10.0, 30.0, 30.0]])
TRUTH = [(BOX, np.array([0]))]


def predictions(boxes, labels, scores):
    return [(np.asarray(boxes, float).reshape(-1, 4), np.asarray(labels), np.asarray(scores, float))]


def test_iou_of_known_boxes():
    assert box_iou_matrix(BOX, np.array([[20.0, 10.0, 40.0, 30.0]]))[0, 0] == pytest.approx(1 / 3)


def test_perfect_detection_scores_one_and_absent_classes_none():
    ap = average_precision(predictions(BOX, [0], [0.9]), TRUTH, classes=2)
    assert ap == {0: pytest.approx(1.0), 1: None}


def test_a_stronger_false_positive_halves_the_precision():
    far = [[100.0, 100.0, 120.0, 120.0]]
    ap = average_precision(predictions([*far, *BOX], [0, 0], [0.9, 0.8]), TRUTH, classes=1)
    assert ap[0] == pytest.approx(0.5)


def test_a_loose_box_or_wrong_class_misses():
    loose = [[10.0, 10.0, 50.0, 50.0]]  # IoU 0.25
    assert average_precision(predictions(loose, [0], [0.9]), TRUTH, classes=1)[0] == 0.0
    assert average_precision(predictions(BOX, [1], [0.9]), TRUTH, classes=2)[0] == 0.0


def test_duplicates_count_once():
    ap = average_precision(predictions([*BOX, *BOX], [0, 0], [0.9, 0.8]), TRUTH, classes=1)
    assert ap[0] == pytest.approx(1.0)  # recall reaches 1 at the first, the duplicate comes after


def test_mismatched_lengths_are_an_error():
    with pytest.raises(ValueError, match="2 predictions for 1 images"):
        average_precision(predictions(BOX, [0], [0.9]) * 2, TRUTH, classes=1)
