"""The last-action observation: which action came last and whether it changed the view."""

from __future__ import annotations

import numpy as np
import torch
from torchrl.envs.utils import check_env_specs

from vigil.config import from_dict
from vigil.envs.config import SearchEnvConfig
from vigil.envs.factory import make_search_env
from vigil.envs.last_action import LastActionConfig, last_action_vector, view_changed
from vigil.envs.visual_search import SearchAction


def test_view_changed_against_the_still_tolerances():
    config = LastActionConfig(still_m=0.02, still_deg=2.0)
    pose = np.array([1.0, 2.0, np.pi - 0.01, 0.3, -0.2])
    assert not view_changed(pose, pose + [0.01, 0.01, 0.0, 0.0, 0.0], config)
    assert view_changed(pose, pose + [0.03, 0.0, 0.0, 0.0, 0.0], config)
    assert not view_changed(pose, pose + [0.0, 0.0, 0.02, 0.0, 0.0], config)  # across the wrap at pi
    assert view_changed(pose, pose + [0.0, 0.0, 0.0, 0.0, np.deg2rad(3.0)], config)


def test_no_action_is_all_zeros():
    assert not last_action_vector(None, True, 8).any()
    assert last_action_vector(3, False, 8).tolist() == [0, 0, 0, 1, 0, 0, 0, 0, 0]


def _step(env, td, action: SearchAction):
    td["action"] = torch.nn.functional.one_hot(torch.tensor(int(action)), len(SearchAction))
    return env.step(td)["next"]


def test_environment_observes_a_move_that_did_nothing():
    config = from_dict(SearchEnvConfig, {"mental_map": {"history": 2, "size": 32},
                                         "last_action": {"enabled": True}})
    env = make_search_env(config, seed=2)
    try:
        check_env_specs(env)
        td = env.reset(env.reset_input(10))
        assert not td["last_action"].any()
        td = _step(env, td, SearchAction.TURN_LEFT)
        assert td["last_action"].tolist() == last_action_vector(int(SearchAction.TURN_LEFT), True, 8).tolist()
        low_pan, high_pan = env.robot.pan_tilt.pan_limits
        env.robot.pan_tilt.set_angles(high_pan, 0.0)  # the head at its left limit
        td = _step(env, td, SearchAction.LOOK_LEFT)
        assert td["last_action"][int(SearchAction.LOOK_LEFT)] == 1.0
        assert td["last_action"][-1] == 0.0  # it could not look further left
        td = env.reset(env.reset_input(12))
        assert not td["last_action"].any()
    finally:
        env.robot.close()
