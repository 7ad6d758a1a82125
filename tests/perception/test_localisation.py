"""Masked depth to world points, against known planes; frames without depth are refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vigil.perception.localisation import (
    LocalisationConfig,
    ObjectGeometry,
    localise,
    require_depth,
    shows_surface_in,
)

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


def test_footprints_share_the_area_where_their_floor_rectangles_meet():
    a = ObjectGeometry(np.zeros(3), np.array([0.0, 0.0, 0.0]), np.array([2.0, 1.0, 5.0]))
    b = ObjectGeometry(np.zeros(3), np.array([1.5, 0.5, 9.0]), np.array([3.0, 3.0, 10.0]))
    apart = b.shifted(np.array([5.0, 0.0, 0.0]))
    assert a.footprint_area == pytest.approx(2.0)  # heights play no part
    assert a.footprint_overlap(b) == pytest.approx(0.25) == pytest.approx(b.footprint_overlap(a))
    assert a.footprint_overlap(apart) == 0.0


def test_median_depth_reads_valid_pixels_and_can_leave_out_the_robot():
    frame = square_frame()
    block = frame.segmentation == 2
    depth = frame.depth.copy()
    depth[40:50, 60:100] = 0.0  # no reading on a quarter of the block
    depth[50:60, 60:100] = 0.3  # the arm in front of another quarter
    body = np.zeros_like(block)
    body[50:60, 60:100] = True
    frame = dataclasses.replace(frame, depth=depth, body=body)
    assert frame.median_depth(block) == pytest.approx(0.8)
    assert frame.median_depth(block & (depth < 0.5)) == pytest.approx(0.3)
    assert frame.median_depth(block & body, scene_only=True) is None
    assert frame.median_depth(block, scene_only=True) == pytest.approx(0.8)


def test_a_size_limit_must_be_positive():
    from vigil.config import ConfigError, from_dict

    with pytest.raises(ConfigError, match="max_size.cup: 0.0 m must be > 0"):
        from_dict(LocalisationConfig, {"max_size": {"cup": 0.0}})
    with pytest.raises(ConfigError, match="min_size.person: 2.0 m must be > 0 and below max_size.person"):
        from_dict(LocalisationConfig, {"min_size": {"person": 2.0}, "max_size": {"person": 2.0}})
    limits = LocalisationConfig(max_size={"cup": 0.16}, min_size={"person": 0.25})
    wide = ObjectGeometry(np.zeros(3), np.zeros(3), np.array([0.46, 0.27, 0.2]))
    assert not limits.plausible("cup", wide) and limits.plausible("toolbox", wide)
    small = ObjectGeometry(np.zeros(3), np.zeros(3), np.array([0.1, 0.08, 0.07]))
    assert not limits.plausible("person", small) and limits.plausible("cup", small)
    assert limits.plausible("person", wide)
    with pytest.raises(ConfigError, match="max_width.person: -1.0 m must be > 0"):
        from_dict(LocalisationConfig, {"max_width": {"person": -1.0}})
    narrow = LocalisationConfig(max_width={"person": 1.0})
    standing = ObjectGeometry(np.zeros(3), np.zeros(3), np.array([0.5, 0.4, 1.7]))
    run_onto_wall = ObjectGeometry(np.zeros(3), np.zeros(3), np.array([0.5, 1.9, 1.3]))
    assert narrow.plausible("person", standing) and not narrow.plausible("person", run_onto_wall)
    assert narrow.plausible("table", run_onto_wall)


def test_the_depth_shows_a_surface_inside_an_extent_only_where_it_ends_there_on_the_scene():
    frame = square_frame()  # the block's top 0.2 m above the floor, under the camera
    column = ObjectGeometry(np.array([0.0, 0.0, 0.2]), np.array([-0.05, -0.05, 0.1]),
                            np.array([0.05, 0.05, 0.3]))
    assert shows_surface_in(frame, column, border=5, margin=0.02)
    gone = dataclasses.replace(frame, depth=np.ones_like(frame.depth))  # the floor behind: seen past
    assert not shows_surface_in(gone, column, border=5, margin=0.02)
    arm = dataclasses.replace(frame, body=frame.segmentation == 2)  # the robot's own arm there
    assert not shows_surface_in(arm, column, border=5, margin=0.02)
    blind = dataclasses.replace(frame, depth=np.zeros_like(frame.depth))
    assert not shows_surface_in(blind, column, border=5, margin=0.02)
    aside = column.shifted(np.array([5.0, 0.0, 0.0]))  # out of view
    assert not shows_surface_in(frame, aside, border=5, margin=0.02)
