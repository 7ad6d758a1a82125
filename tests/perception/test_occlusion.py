"""Occlusion boundaries between masks: the far side of a depth step is hidden by the near one."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.config import ConfigError
from vigil.perception.occlusion import OcclusionConfig, occluders

pytestmark = pytest.mark.fast

SHAPE = (60, 80)


def scene(far_depth: float, gap: int = 0):
    """A block 1 m away in front of a wall at `far_depth`; the wall's mask ends `gap` pixels
    from the block's edge."""
    depth = np.full(SHAPE, far_depth, np.float32)
    block = np.zeros(SHAPE, bool)
    block[20:40, 30:50] = True
    depth[block] = 1.0
    wall = np.zeros(SHAPE, bool)
    wall[10:50, 5 : 30 - gap] = True
    return {"cup_0": block, "table_0": wall}, depth


def test_the_far_object_bordering_a_nearer_one_is_occluded_by_it():
    masks, depth = scene(far_depth=2.5)
    assert occluders(masks, depth, OcclusionConfig()) == {"table_0": frozenset({"cup_0"})}


def test_no_occlusion_without_a_depth_step_or_apart_or_between_aliases():
    config = OcclusionConfig()
    assert occluders(*scene(far_depth=1.05), config) == {}  # side by side at one depth
    assert occluders(*scene(far_depth=2.5, gap=4), config) == {}  # not touching
    masks, depth = scene(far_depth=2.5)
    assert occluders(masks, depth, config, {"cup_0": frozenset({"table_0"})}) == {}
    assert occluders(masks, depth, OcclusionConfig(enabled=False)) == {}


def test_bad_settings_are_clear_errors():
    with pytest.raises(ConfigError, match="border_px"):
        OcclusionConfig(border_px=0)
