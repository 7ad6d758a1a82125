"""Segmentation inside the box and its ablations on a frame with a known object mask."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vigil.config import ConfigError
from vigil.perception.detection import Detection
from vigil.perception.features import ColorFeatures
from vigil.perception.segmentation import BoxSegmenter, SegmentationConfig

from .conftest import square_frame

pytestmark = pytest.mark.fast


def iou(a: np.ndarray, b: np.ndarray) -> float:
    return float((a & b).sum() / (a | b).sum())


LOOSE = Detection("cup", 0.9, (52, 32, 108, 88))  # 8 pixels wider than the object on every side


def segment(mode: str, frame) -> np.ndarray:
    segmenter = BoxSegmenter(SegmentationConfig(mode=mode), ColorFeatures())
    return segmenter.segment(frame, [LOOSE])[0]


def test_full_segmentation_recovers_the_object_inside_a_loose_box():
    frame = square_frame()
    truth = frame.segmentation == 2
    assert iou(segment("full", frame), truth) > 0.9
    assert iou(segment("bb", frame), truth) < 0.55


def test_depth_removes_floor_the_colour_of_the_object():
    frame = square_frame()
    rgb = frame.rgb.copy()
    rgb[34:86, 54:60] = (200, 30, 30)  # a red rug on the floor beside the block, inside the box
    frame = dataclasses.replace(frame, rgb=rgb)
    truth = frame.segmentation == 2
    assert iou(segment("full", frame), truth) > 0.9
    assert iou(segment("no_depth", frame), truth) < 0.85


def test_ground_truth_masks_come_from_the_simulator():
    frame = square_frame()
    assert np.array_equal(segment("gt_masks", frame), frame.segmentation == 2)
    with pytest.raises(ValueError, match="ground-truth segmentation"):
        segment("gt_masks", dataclasses.replace(frame, segmentation=None))


def test_unknown_mode_is_a_clear_error():
    with pytest.raises(ConfigError, match="mode: 'crf' is not one of"):
        SegmentationConfig(mode="crf")


def test_a_smaller_detection_inside_the_box_keeps_its_pixels():
    frame = square_frame()
    rgb = frame.rgb.copy()
    rgb[50:60, 70:80] = (30, 30, 200)  # a blue object on the red block
    frame = dataclasses.replace(frame, rgb=rgb)
    small = Detection("spanner", 0.8, (70, 50, 80, 60))
    segmenter = BoxSegmenter(SegmentationConfig(), ColorFeatures())
    mask = segmenter.segment(frame, [LOOSE], context=[LOOSE, small])[0]
    assert not mask[50:60, 70:80].any()
    assert mask[40:50, 60:100].all()


def test_background_behind_a_depth_jump_is_cut_off():
    frame = square_frame(color=(200, 30, 30))
    rgb, depth = frame.rgb.copy(), frame.depth.copy()
    rgb[40:80, 100:104] = (200, 30, 30)  # the same red, 0.5 m further away, touching the block
    depth[40:80, 100:104] = 0.95
    frame = dataclasses.replace(frame, rgb=rgb, depth=depth)
    wide = Detection("cup", 0.9, (52, 32, 112, 88))
    config = SegmentationConfig(depth_margin=0.5, depth_margin_factor=0.0, part_fraction=0.5)
    mask = BoxSegmenter(config, ColorFeatures()).segment(frame, [wide])[0]
    assert iou(mask, frame.segmentation == 2) > 0.9


def test_the_robots_own_pixels_belong_to_no_object():
    """A grey arm held beside the grey block, at its depth, across the box and the ring."""
    frame = square_frame(color=(90, 90, 90))
    rgb, depth = frame.rgb.copy(), frame.depth.copy()
    arm = np.zeros(depth.shape, dtype=bool)
    arm[30:90, 100:106] = True
    rgb[arm], depth[arm] = (90, 90, 90), 0.8
    frame = dataclasses.replace(frame, rgb=rgb, depth=depth, body=arm)
    wide = Detection("cup", 0.9, (52, 32, 112, 88))
    truth = frame.segmentation == 2
    mask = BoxSegmenter(SegmentationConfig(), ColorFeatures()).segment(frame, [wide])[0]
    assert not (mask & arm).any()
    assert iou(mask, truth) > 0.9
    box = BoxSegmenter(SegmentationConfig(mode="bb"), ColorFeatures()).segment(frame, [wide])[0]
    assert not (box & arm).any() and box[32:88, 52:100].all()
    ignored = BoxSegmenter(SegmentationConfig(exclude_body=False), ColorFeatures()).segment(frame, [wide])[0]
    assert (ignored & arm).sum() > 100  # without the self filter the arm joins the block


def test_a_rim_of_far_background_does_not_stretch_the_objects_depth_range():
    """A band in the block's colour 0.5 m further, inside the box (a table seen past a held
    cup's rim): more than the far quantile's share of the box and a large part, yet cut off."""
    frame = square_frame(top=0.3)
    rgb, depth = frame.rgb.copy(), frame.depth.copy()
    rgb[24:40, 52:108], depth[24:40, 52:108] = (200, 30, 30), 0.8
    frame = dataclasses.replace(frame, rgb=rgb, depth=depth)
    tall = Detection("cup", 0.9, (52, 24, 108, 88))
    mask = BoxSegmenter(SegmentationConfig(), ColorFeatures()).segment(frame, [tall])[0]
    assert iou(mask, frame.segmentation == 2) > 0.9
    assert frame.depth[mask].max() < 0.35


@pytest.mark.parametrize("window", [(0, 240, 0, 320), (0, 40, 0, 50), (100, 240, 270, 320),
                                    (60, 61, 10, 200)])
def test_depth_edges_of_a_window_are_those_of_the_whole_frame(window):
    """The depth gate works on the box's window: its edges must not change at the window's rim."""
    from vigil.perception.segmentation import _depth_edges, _depth_edges_in

    depth = np.random.default_rng(0).choice([1.0, 1.01, 2.0], size=(240, 320)).astype(np.float32)
    y0, y1, x0, x1 = window
    whole = _depth_edges(depth, 0.03, 0.03)[y0:y1, x0:x1]
    assert whole.any() and not whole.all()
    assert np.array_equal(_depth_edges_in(depth, window, 0.03, 0.03), whole)


def test_a_box_reaching_past_the_frame_is_segmented_within_it():
    frame = square_frame()
    height, width = frame.depth.shape
    past = Detection("cup", 0.9, (width - 20, height - 20, width + 30, height + 30))
    mask = BoxSegmenter(SegmentationConfig(), ColorFeatures()).segment(frame, [LOOSE, past])[1]
    assert mask.shape == (height, width)
    assert not mask[: height - 20].any() and not mask[:, : width - 20].any()


def test_a_mask_depends_on_its_frame_and_box_not_on_the_boxes_segmented_before():
    frame = square_frame(color=(150, 110, 110))  # faint against the floor: the draws matter
    noise = np.random.default_rng(3).normal(0, 40, frame.rgb.shape)
    noisy = dataclasses.replace(frame, rgb=np.clip(frame.rgb + noise, 0, 255).astype(np.uint8))
    segmenter = BoxSegmenter(SegmentationConfig(), ColorFeatures())
    first = segmenter.segment(noisy, [LOOSE])[0]
    for _ in range(3):
        segmenter.segment(noisy, [Detection("cup", 0.8, (20, 10, 70, 60))])
        assert np.array_equal(segmenter.segment(noisy, [LOOSE])[0], first)
    fresh = BoxSegmenter(SegmentationConfig(), ColorFeatures())
    assert np.array_equal(fresh.segment(noisy, [LOOSE])[0], first)


def _tool_on_a_shelf():
    """A flat brown tool, 8 mm tall, on a shelf board of its colour that fills its box; the
    floor around the box, as its ring, is grey: colour alone puts the board into the tool."""
    frame = square_frame(box=(60, 40, 100, 80), top=0.6, color=(150, 100, 60))
    depth, segmentation = frame.depth.copy(), frame.segmentation.copy()
    depth[52:68, 68:92] = 0.592
    segmentation[segmentation == 2] = 3
    segmentation[52:68, 68:92] = 2
    return dataclasses.replace(frame, depth=depth, segmentation=segmentation,
                               labels={1: "floor", 2: "spanner", 3: "shelf"},
                               names={1: "floor", 2: "spanner_0", 3: "shelf_0"})


def test_an_item_loses_the_pixels_of_the_plane_it_lies_on():
    frame = _tool_on_a_shelf()
    tool = frame.segmentation == 2

    def mask(label: str, config: SegmentationConfig) -> np.ndarray:
        detection = Detection(label, 0.9, (60, 40, 100, 80))
        return BoxSegmenter(config, ColorFeatures()).segment(frame, [detection])[0]

    assert iou(mask("spanner", SegmentationConfig()), tool) > 0.9
    assert iou(mask("spanner", SegmentationConfig(support_gap=0.0)), tool) < 0.3  # the board bleeds in
    assert mask("shelf", SegmentationConfig())[40:52, 60:100].all()  # furniture keeps its own top


def test_an_item_seen_from_above_keeps_its_top():
    """The block's top is the only plane in its box: nothing of it is a support."""
    frame = square_frame()
    mask = BoxSegmenter(SegmentationConfig(), ColorFeatures()).segment(frame, [LOOSE])[0]
    assert iou(mask, frame.segmentation == 2) > 0.9
