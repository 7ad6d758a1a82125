"""Detector accuracy: average precision at an IoU threshold, per class (all-point interpolation,
as in PASCAL VOC 2010 and later)."""

from __future__ import annotations

import numpy as np


def box_iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU of every box in `a` (N, 4) with every box in `b` (M, 4), boxes as x0, y0, x1, y1."""
    low = np.maximum(a[:, None, :2], b[None, :, :2])
    high = np.minimum(a[:, None, 2:], b[None, :, 2:])
    inter = np.prod(np.clip(high - low, 0, None), axis=2)
    area_a = np.prod(a[:, 2:] - a[:, :2], axis=1)
    area_b = np.prod(b[:, 2:] - b[:, :2], axis=1)
    return inter / np.maximum(area_a[:, None] + area_b[None, :] - inter, 1e-9)


def average_precision(predictions: list[tuple[np.ndarray, np.ndarray, np.ndarray]],
                      truths: list[tuple[np.ndarray, np.ndarray]], classes: int,
                      iou: float = 0.5) -> dict[int, float | None]:
    """AP per class index from per-image predictions (boxes, labels, scores) and truths
    (boxes, labels); None for a class with no ground-truth box."""
    if len(predictions) != len(truths):
        raise ValueError(f"{len(predictions)} predictions for {len(truths)} images")
    result: dict[int, float | None] = {}
    for k in range(classes):
        scored: list[tuple[float, bool]] = []
        positives = 0
        for (p_boxes, p_labels, p_scores), (t_boxes, t_labels) in zip(predictions, truths, strict=True):
            truth = t_boxes[t_labels == k]
            positives += len(truth)
            mine = p_labels == k
            boxes, scores = p_boxes[mine], p_scores[mine]
            order = np.argsort(-scores)
            taken = np.zeros(len(truth), dtype=bool)
            overlaps = box_iou_matrix(boxes[order], truth) if len(truth) and len(boxes) else None
            for rank, i in enumerate(order):
                hit = False
                if overlaps is not None:
                    candidates = np.where(~taken, overlaps[rank], -1.0)
                    best = int(np.argmax(candidates))
                    if candidates[best] >= iou:
                        taken[best] = hit = True
                scored.append((float(scores[i]), hit))
        if positives == 0:
            result[k] = None
            continue
        scored.sort(key=lambda s: -s[0])
        hits = np.array([h for _, h in scored], dtype=float)
        true_positive = np.cumsum(hits)
        recall = true_positive / positives
        precision = true_positive / np.arange(1, len(hits) + 1)
        result[k] = _area(recall, precision)
    return result


def _area(recall: np.ndarray, precision: np.ndarray) -> float:
    r = np.concatenate([[0.0], recall, [1.0]])
    p = np.concatenate([[0.0], precision, [0.0]])
    p = np.maximum.accumulate(p[::-1])[::-1]
    changes = np.flatnonzero(r[1:] != r[:-1])
    return float(np.sum((r[changes + 1] - r[changes]) * p[changes + 1]))
