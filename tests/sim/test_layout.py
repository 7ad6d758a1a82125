"""Seeded layouts: reproducible, varied, and within the room."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.config import ConfigError
from vigil.hal import load_robot_config
from vigil.hal.sim.config import LayoutConfig
from vigil.hal.sim.layout import sample_layout


def _signature(layout):
    return ([(n, tuple(np.round(p.position, 6))) for n, p in layout.furniture.items()],
            [(m.name, m.support, tuple(np.round(m.pose.position, 6))) for m in layout.movables],
            tuple(np.round(layout.robot, 6)))


def test_same_seed_gives_the_same_layout_and_another_seed_a_different_one():
    config = LayoutConfig()
    assert _signature(sample_layout(5, config)) == _signature(sample_layout(5, config))
    assert _signature(sample_layout(5, config)) != _signature(sample_layout(6, config))


@pytest.mark.parametrize("seed", range(20))
def test_layouts_stay_in_the_room_and_keep_required_objects(seed):
    config = LayoutConfig(require=("cup", "hammer"))
    layout = sample_layout(seed, config)
    half = config.room_size / 2
    for pose in layout.furniture.values():
        assert np.all(np.abs(pose.position[:2]) < half)
    assert {"cup_0", "hammer_0"} <= {m.name for m in layout.movables}
    assert config.movable_min <= len(layout.movables) <= config.movable_max + config.distractors_max
    assert np.all(np.abs(layout.robot[:2]) < half - 1.0)


def test_unknown_required_object_is_a_clear_config_error():
    with pytest.raises(ConfigError, match=r"require: unknown object class\(es\) unicorn; valid: cup"):
        load_robot_config("backend/sim", {"sim.layout.require": ["unicorn"]})
