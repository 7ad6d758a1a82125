"""The simulated camera's noise: depth noise growing with the square of the distance, no depth at
depth edges nor on dark surfaces, pixel noise that makes every frame differ; off, frames are as
rendered."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.hal.geometry import Pose
from vigil.hal.sim.camera_noise import CameraNoise, CameraNoiseConfig
from vigil.hal.types import Frame, Intrinsics


def wall_frame() -> Frame:
    """Left half a grey wall at 1 m, right half at 3 m; a black patch on the near wall."""
    depth = np.full((120, 160), 1.0, np.float32)
    depth[:, 80:] = 3.0
    rgb = np.full((120, 160, 3), 128, np.uint8)
    rgb[10:30, 10:30] = 5
    return Frame(rgb, depth, Intrinsics.from_fovy(160, 120, 45.0), 0.0, Pose())


def test_depth_noise_grows_with_the_square_of_the_distance_and_edges_and_dark_surfaces_read_none():
    config = CameraNoiseConfig(enabled=True)
    frame = wall_frame()
    noisy = CameraNoise(config, seed=0).apply(frame)
    near, far = noisy.depth[40:, 5:70], noisy.depth[:, 90:]
    assert np.std(near[near > 0]) == pytest.approx(config.depth_sigma_at_1m, rel=0.1)
    assert np.std(far[far > 0]) == pytest.approx(9 * config.depth_sigma_at_1m, rel=0.1)
    edge_lost = np.mean(noisy.depth[:, 79:81] == 0)
    assert edge_lost == pytest.approx(config.edge_dropout, abs=0.1)
    assert np.mean(noisy.depth[10:30, 10:30] == 0) == pytest.approx(config.surface_dropout, abs=0.1)
    assert np.mean(noisy.depth[40:, 5:70] == 0) == 0.0  # a plain surface keeps its depth


def test_pixel_noise_makes_two_frames_of_a_batch_differ_and_off_leaves_them_as_rendered():
    frame = wall_frame()
    noise = CameraNoise(CameraNoiseConfig(enabled=True), seed=1)
    first, second = noise.apply(frame), noise.apply(frame)
    assert not np.array_equal(first.rgb, second.rgb)
    assert np.std(first.rgb.astype(float) - frame.rgb) == pytest.approx(3.0, rel=0.15)
    assert CameraNoise(CameraNoiseConfig(), seed=1).apply(frame) is frame
