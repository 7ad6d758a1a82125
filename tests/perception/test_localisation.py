"""Masked depth to world points, against known planes; frames without depth are refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vigil.perception.localisation import LocalisationConfig, localise, require_depth

from .conftest import INTRINSICS, square_frame


def test_block_top_is_located_on_its_plane():
    frame = square_frame(top=0.8)
    mask = frame.segmentation == 2
    geometry = localise(frame, mask, LocalisationConfig(trim=0.0))
    assert geometry.centre[2] == pytest.approx(0.2, abs=1e-6)  # 1 m camera height - 0.8 m depth
    assert geometry.size[2] == pytest.approx(0.0, abs=1e-6)
    # 40 pixels at 0.8 m cover 40 * 0.8 / fx metres (pixel centres: one pixel less)
    assert geometry.size[0] == pytest.approx(39 * 0.8 / INTRINSICS.fx, rel=1e-6)
    assert geometry.size[1] == pytest.approx(39 * 0.8 / INTRINSICS.fy, rel=1e-6)
    # the block is centred under the camera (image centre at 80, 60)
    assert np.allclose(geometry.centre[:2], 0.0, atol=1e-6)


def test_floor_points_lie_on_the_floor():
    frame = square_frame()
    geometry = localise(frame, frame.segmentation == 1, LocalisationConfig())
    assert geometry.low[2] == pytest.approx(0.0, abs=1e-6)
    assert geometry.high[2] == pytest.approx(0.0, abs=1e-6)


def test_outliers_are_cut_but_a_clean_cloud_keeps_its_extent():
    frame = square_frame()
    depth = frame.depth.copy()
    depth[50, 70] = 0.1  # one stray point 0.9 m up
    frame = dataclasses.replace(frame, depth=depth)
    mask = frame.segmentation == 2
    assert localise(frame, mask, LocalisationConfig(trim=0.0)).high[2] == pytest.approx(0.9, abs=1e-6)
    geometry = localise(frame, mask, LocalisationConfig(trim=0.05))
    assert geometry.high[2] == pytest.approx(0.2, abs=1e-6)
    assert geometry.size[0] == pytest.approx(39 * 0.8 / INTRINSICS.fx, rel=1e-6)  # no edge column cut
    shrunk = localise(frame, mask, LocalisationConfig(trim=0.05, outlier_fraction=0.0, outlier_distance=0.0))
    assert shrunk.size[0] < geometry.size[0]  # cutting at the quantiles themselves shrinks the block


def test_too_few_points_give_no_estimate():
    frame = square_frame()
    mask = np.zeros_like(frame.segmentation, dtype=bool)
    mask[0, 0] = True
    assert localise(frame, mask, LocalisationConfig(min_points=5)) is None


def test_a_frame_without_depth_is_a_clear_error():
    frame = dataclasses.replace(square_frame(), depth=np.zeros((120, 160), np.float32))
    with pytest.raises(ValueError, match="no valid depth"):
        require_depth(frame)
    with pytest.raises(ValueError, match="depth image of the RGB image's size"):
        require_depth(dataclasses.replace(frame, depth=np.ones((10, 10), np.float32)))


def test_a_large_cloud_is_subsampled_evenly_over_the_valid_pixels():
    frame = square_frame()
    depth = frame.depth.copy()
    depth[::3] = 0.0  # every third row has no depth: the stride runs over the valid pixels only
    frame = dataclasses.replace(frame, depth=depth)
    every = frame.points_world()
    sampled = frame.points_world(max_points=1000)
    step = int(np.ceil(len(every) / 1000))
    assert len(sampled) <= 1000 < len(every)
    assert np.array_equal(sampled, every[::step])
    assert np.array_equal(frame.points_world(max_points=len(every)), every)
