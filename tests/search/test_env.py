"""The visual-search environment: specs, the paper's reward, seeded resets, episode ends."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from torchrl.envs.utils import check_env_specs

from vigil.config import from_dict, replace
from vigil.envs.config import RewardConfig, SearchEnvConfig
from vigil.envs.factory import make_search_env
from vigil.envs.visual_search import SearchAction, search_reward
from vigil.policies.baselines import OracleSearcher, Searcher
from vigil.policies.evaluate import eval_seed, run_episode

SMALL = {"mental_map": {"history": 4, "size": 32}}


@pytest.fixture(scope="module")
def env():
    made = make_search_env(from_dict(SearchEnvConfig, SMALL), seed=1)
    yield made
    made.robot.close()


def _step(env, td, action: SearchAction):
    td["action"] = torch.nn.functional.one_hot(torch.tensor(int(action)), len(SearchAction))
    return env.step(td)["next"]


def test_env_specs_hold(env):
    check_env_specs(env)


@pytest.mark.parametrize(
    "score, expected", [(0.0, -0.1), (0.3, -0.1), (0.31, 50 * 0.31**5), (0.8, 50 * 0.8**5), (1.0, 50.0)]
)
def test_reward_follows_the_paper_at_its_edges(score, expected):
    assert search_reward(score, RewardConfig()) == pytest.approx(expected)


def test_reset_is_reproducible_by_seed_and_within_bounds(env):
    first = env.reset(env.reset_input(4242))
    pose_first, target_first = env.robot.pan_tilt.angles(), env.target
    env.reset(env.reset_input(77))
    second = env.reset(env.reset_input(4242))
    assert env.target == target_first and env.target in env.targets
    # PhysX warm-starts contacts from the previous episode, so masks may differ by an edge pixel
    difference = (first["mental_map"].int() - second["mental_map"].int()).abs()
    assert float((difference <= 8).float().mean()) > 0.99
    assert env.robot.pan_tilt.angles() == pytest.approx(pose_first, abs=1e-3)
    pans, tilts = [], []
    for seed in range(8):
        env.reset(env.reset_input(seed))
        pan, tilt = env.robot.pan_tilt.angles()
        pans.append(pan)
        tilts.append(tilt)
    low_pan, high_pan = env.robot.pan_tilt.pan_limits
    low_tilt, high_tilt = env.robot.pan_tilt.tilt_limits
    assert all(low_pan - 1e-3 <= p <= high_pan + 1e-3 for p in pans) and len(set(np.round(pans, 3))) > 4
    assert all(low_tilt - 1e-3 <= t <= high_tilt + 1e-3 for t in tilts)


def test_training_episodes_last_exactly_the_configured_steps(env):
    td = env.reset(env.reset_input(10))
    oracle = OracleSearcher()
    for step in range(1, env.config.episode_steps + 1):
        td = _step(env, td, oracle.act(env, td))
        assert bool(td["done"]) == (step == env.config.episode_steps), step
    assert bool(td["truncated"]) and not bool(td["terminated"])


def test_evaluation_episodes_end_on_success():
    config = replace(from_dict(SearchEnvConfig, SMALL), {"mode": "eval"})
    env = make_search_env(config, seed=0)
    results = [run_episode(env, OracleSearcher(), eval_seed(k)) for k in range(6)]
    assert any(r.success and r.steps < config.episode_steps for r in results)
    winner = next(r for r in results if r.success)
    td = env.reset(env.reset_input(winner.seed))
    oracle = OracleSearcher()
    for _ in range(winner.steps):
        td = _step(env, td, oracle.act(env, td))
    assert bool(td["success"]) and bool(td["terminated"]) and bool(td["done"])
    env.robot.close()


def test_search_service_finds_an_object_from_where_the_robot_stands():
    from vigil.policies.searcher import SearchService

    config = replace(from_dict(SearchEnvConfig, SMALL), {"mode": "eval"})
    env = make_search_env(config, seed=0)
    env.reset(env.reset_input(eval_seed(3)))
    layout_before = env.scene.world.layout
    service = SearchService(env, [OracleSearcher()], max_steps=50)
    assert service.search("table_0") and env.target == "table"
    assert env.scene.world.layout is layout_before  # the scene was not laid out again
    with pytest.raises(ValueError, match="cannot search for 'unicorn'"):
        service.search("unicorn_0")
    env.robot.close()


def test_a_find_the_callers_perception_does_not_confirm_is_searched_on():
    from vigil.policies.searcher import SearchService

    config = replace(from_dict(SearchEnvConfig, SMALL), {"mode": "eval"})
    env = make_search_env(config, seed=0)
    env.reset(env.reset_input(eval_seed(3)))
    asked = []
    service = SearchService(env, [OracleSearcher()], max_steps=50,
                            confirm=lambda name: asked.append(name) or False)
    assert not service.search("table_0")  # the detector's finds, each refused
    assert asked and set(asked) == {"table_0"} and service.last_steps == 50
    service.confirm = lambda name: asked.append(name) or len(asked) > 3
    assert service.search("table_0") and service.last_steps < 50
    env.robot.close()


def test_an_action_that_times_out_ends_the_episode_and_collection_goes_on(env, monkeypatch):
    from vigil.hal.errors import DeviceTimeoutError

    td = env.reset(env.reset_input(4242))

    def stuck(angles_pan, angles_tilt):
        raise DeviceTimeoutError("pan_tilt", "pan-tilt target not reached within 5.00 s")

    before = env.blocked_actions
    monkeypatch.setattr(env.robot.pan_tilt, "set_angles", stuck)
    out = _step(env, td, SearchAction.LOOK_UP)
    assert bool(out["truncated"]) and bool(out["done"]) and not bool(out["terminated"])
    assert env.blocked_actions == before + 1
    monkeypatch.undo()
    assert env.reset(env.reset_input(4242))["step_count"].item() == 0


class ScriptedSearcher(Searcher):
    name = "scripted"

    def __init__(self, actions: list[SearchAction]) -> None:
        self.actions = actions

    def reset(self, env, seed: int) -> None:
        self._next = iter(self.actions)

    def act(self, env, observation) -> SearchAction:
        return next(self._next)


@pytest.mark.parametrize("retrace", [True, False])
def test_a_search_that_finds_nothing_drives_the_base_back_the_way_it_came(retrace):
    from vigil.policies.searcher import SearchService

    config = replace(from_dict(SearchEnvConfig, SMALL), {"mode": "eval"})
    env = make_search_env(config, seed=0)
    env.reset(env.reset_input(eval_seed(5)))
    a = SearchAction
    moves = [a.MOVE_FORWARD, a.TURN_LEFT, a.LOOK_UP, a.MOVE_BACKWARD, a.TURN_LEFT, a.MOVE_FORWARD]
    service = SearchService(env, [ScriptedSearcher(moves)], max_steps=len(moves), retrace=retrace)
    service._confirmed = lambda label: False  # nothing is ever seen
    start = env.robot.base.odometry()
    assert not service.search("cup_0")
    end = env.robot.base.odometry()
    moved = np.hypot(end.x - start.x, end.y - start.y)
    if retrace:
        assert moved < 0.03 and abs(np.rad2deg(end.yaw - start.yaw)) < 2.0
    else:
        assert moved > 0.1
    env.robot.close()


def test_after_each_base_move_of_a_search_the_hook_runs_and_after_head_moves_it_does_not():
    from vigil.policies.searcher import SearchService

    config = replace(from_dict(SearchEnvConfig, SMALL), {"mode": "eval"})
    env = make_search_env(config, seed=0)
    env.reset(env.reset_input(eval_seed(5)))
    a = SearchAction
    moves = [a.MOVE_FORWARD, a.TURN_LEFT, a.LOOK_UP, a.LOOK_DOWN, a.TURN_RIGHT]
    poses = []
    service = SearchService(env, [ScriptedSearcher(moves)], max_steps=len(moves),
                            after_move=lambda: poses.append(env.robot.base.odometry()))
    service._confirmed = lambda label: False  # nothing is ever seen
    assert not service.search("cup_0")
    assert len(poses) == 3  # forward, left, right; the looks move the head only
    assert poses[1].yaw > poses[0].yaw and poses[2].yaw < poses[1].yaw  # each run after its move
    env.robot.close()


class RankingSearcher(ScriptedSearcher):
    """Prefers driving forward every step, looking left second."""

    def ranked(self, env, observation) -> list[SearchAction]:
        return [SearchAction.MOVE_FORWARD, SearchAction.LOOK_LEFT]


def test_a_guard_that_refuses_a_move_gets_the_searchers_next_choice_or_a_step_standing_still():
    from vigil.policies.searcher import SearchService

    config = replace(from_dict(SearchEnvConfig, SMALL), {"mode": "eval"})
    env = make_search_env(config, seed=0)
    env.reset(env.reset_input(eval_seed(5)))
    asked = []

    def no_base_moves(action: SearchAction) -> bool:
        asked.append(action)
        return action is not SearchAction.MOVE_FORWARD

    service = SearchService(env, [RankingSearcher([])], max_steps=3, retrace=False, guard=no_base_moves)
    service._confirmed = lambda label: False
    start, pan = env.robot.base.odometry(), env.robot.pan_tilt.angles()[0]
    assert not service.search("cup_0")
    end = env.robot.base.odometry()
    assert np.hypot(end.x - start.x, end.y - start.y) < 0.01  # it never drove
    assert env.robot.pan_tilt.angles()[0] > pan  # it looked left instead
    assert asked[:2] == [SearchAction.MOVE_FORWARD, SearchAction.LOOK_LEFT]
    service.guard = lambda action: False
    head = env.robot.pan_tilt.angles()
    assert not service.search("cup_0") and service.last_steps == 3
    assert env.robot.pan_tilt.angles() == pytest.approx(head)  # nothing allowed: it stood still
    env.robot.close()
