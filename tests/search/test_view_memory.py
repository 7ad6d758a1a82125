"""The view memory: where the search looked and glimpsed its target, egocentric."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from torchrl.envs.utils import check_env_specs

from vigil.config import from_dict
from vigil.envs.config import SearchEnvConfig
from vigil.envs.factory import make_search_env
from vigil.envs.view_memory import ViewMemory, ViewMemoryConfig
from vigil.envs.visual_search import SearchAction
from vigil.hal.types import Intrinsics
from vigil.perception.detection import Detection

BINS = 12
INTRINSICS = Intrinsics.from_fovy(84, 84, np.deg2rad(45.0))
LIMITS = ((-np.pi / 2, np.pi / 2), (-0.8, 0.5))


def _parts(vector: np.ndarray):
    looked = vector[: 2 * BINS].reshape(BINS, 2)
    return looked, vector[2 * BINS : 3 * BINS], vector[3 * BINS :]


def test_views_are_kept_egocentric_as_the_camera_turns():
    memory = ViewMemory(ViewMemoryConfig(heading_bins=BINS))
    memory.update(0.0, -0.5, [], "cup", INTRINSICS)  # a low view straight ahead
    memory.update(np.deg2rad(30.0), 0.0, [], "cup", INTRINSICS)  # a level one a sector to the left
    looked, _, _ = _parts(memory.vector(0.0, 0.0, *LIMITS, progress=0.5))
    assert looked[0].tolist() == [0.0, 1.0]  # facing now: looked level, not low
    assert looked[BINS - 1].tolist() == [1.0, 0.0]  # one sector to the right: looked low
    assert looked.sum() == 2.0


def test_a_glimpse_is_kept_at_the_bearing_of_its_box_with_its_best_score():
    memory = ViewMemory(ViewMemoryConfig(heading_bins=BINS))
    left_edge = (0, 40, 6, 46)  # about 20 degrees left of the optical axis
    memory.update(0.0, 0.0, [Detection("cup", 0.3, left_edge), Detection("chair", 0.9, left_edge)], "cup",
                  INTRINSICS)
    memory.update(0.0, 0.0, [Detection("cup", 0.2, left_edge)], "cup", INTRINSICS)
    _, best, extra = _parts(memory.vector(0.0, 0.5, *LIMITS, progress=0.25))
    assert best[1] == pytest.approx(0.3)  # the chair is not the target; the weaker glimpse is not kept
    assert np.count_nonzero(best) == 1
    assert extra.tolist() == pytest.approx([0.0, 1.0, 0.25])
    memory.reset()
    assert not memory.vector(0.0, 0.0, *LIMITS, progress=0.0)[: 3 * BINS].any()


def test_environment_observes_its_view_memory():
    config = from_dict(SearchEnvConfig, {"mental_map": {"history": 4, "size": 32},
                                         "view_memory": {"enabled": True, "heading_bins": BINS}})
    env = make_search_env(config, seed=2)
    try:
        check_env_specs(env)
        td = env.reset(env.reset_input(10))
        assert td["view_memory"].shape == (config.view_memory.size,)
        for _ in range(BINS):  # a full turn on the spot looks at every sector at this tilt
            td["action"] = torch.nn.functional.one_hot(torch.tensor(int(SearchAction.TURN_LEFT)), 8)
            td = env.step(td)["next"]
        looked, _, extra = _parts(td["view_memory"].numpy())
        assert looked.max(axis=1).sum() >= BINS - 1
        assert extra[2] == pytest.approx(BINS / config.episode_steps)
    finally:
        env.robot.close()
