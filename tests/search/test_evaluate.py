"""The paper's evaluation protocol: a budget of steps per searcher on shared seeds, SPL, and
the success per target class."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict

from vigil.config import from_dict
from vigil.envs.actions import SearchAction
from vigil.envs.config import SearchEnvConfig
from vigil.envs.factory import make_search_env
from vigil.hal import DeviceState
from vigil.policies.baselines import OracleSearcher, QSearcher, RandomSearcher, SweepSearcher
from vigil.policies.evaluate import eval_seed, evaluate
from vigil.policies.report import target_table, training_hours


def test_evaluation_spends_its_budget_on_shared_seeds_and_breaks_success_down_by_target():
    config = from_dict(SearchEnvConfig, {"mode": "eval", "mental_map": {"history": 2, "size": 32}})
    results = evaluate(lambda: make_search_env(config, seed=0), [OracleSearcher(), RandomSearcher()],
                       budget_steps=60, progress=False)
    oracle, random = results["oracle"], results["random"]
    assert sum(e.steps for e in random.episodes) >= 60 > sum(e.steps for e in random.episodes[:-1])
    shared = min(len(oracle.episodes), len(random.episodes))
    assert [e.seed for e in oracle.episodes[:shared]] == [e.seed for e in random.episodes[:shared]]
    assert [e.target for e in oracle.episodes[:shared]] == [e.target for e in random.episodes[:shared]]
    summary = oracle.summary()
    by_target = summary["by_target"]
    assert sum(row["episodes"] for row in by_target.values()) == summary["episodes"]
    wins = sum(row["success_rate"] * row["episodes"] for row in by_target.values())
    assert round(wins) == summary["successful"]
    assert 0.0 < oracle.spl <= 1.0 and random.spl <= oracle.spl
    table = target_table({"oracle": summary, "random": random.summary()})
    assert all(f"| {target} |" in table for target in by_target)


def test_a_tuning_run_starts_past_the_benchmark_episodes_on_seeds_of_its_own():
    config = from_dict(SearchEnvConfig, {"mode": "eval", "mental_map": {"history": 2, "size": 32}})
    tuned = evaluate(lambda: make_search_env(config, seed=0), [OracleSearcher()], budget_steps=20,
                     progress=False, first_episode=1_000_000)["oracle"]
    assert tuned.episodes[0].seed == eval_seed(1_000_000) and all(e.seed % 2 == 1 for e in tuned.episodes)
    assert 0.0 < tuned.spl <= 1.0


def test_each_searcher_runs_in_a_fresh_environment_that_is_closed_after_it():
    config = from_dict(SearchEnvConfig, {"mode": "eval", "mental_map": {"history": 2, "size": 32}})
    made = []

    def make_env():
        made.append(make_search_env(config, seed=0))
        return made[-1]

    alone = evaluate(make_env, [RandomSearcher()], budget_steps=100, progress=False)["random"]
    assert len(made) == 2  # the searcher's, then the oracle's for the shortest paths
    made.clear()
    searchers = [SweepSearcher(), RandomSearcher()]
    after = evaluate(make_env, searchers, budget_steps=100, progress=False)["random"]
    assert len(made) == 3
    assert all(device.state is DeviceState.DISCONNECTED for env in made for device in env.robot.devices)
    assert alone.episodes == after.episodes and alone.spl == after.spl


def test_evaluation_refuses_a_training_environment():
    training = from_dict(SearchEnvConfig, {"mental_map": {"history": 2, "size": 32}})
    with pytest.raises(ValueError, match="eval mode"):
        evaluate(lambda: make_search_env(training, seed=0), [RandomSearcher()], budget_steps=10,
                 progress=False)


def test_training_hours_add_each_batch_steps_over_its_rate_whatever_the_batch_size():
    history = [{"step": 200, "steps_per_s": 100.0}, {"step": 300, "steps_per_s": 50.0, "loss": 0.1},
               {"step": 700, "steps_per_s": 40.0}]
    assert training_hours(history) == pytest.approx((2.0 + 2.0 + 10.0) / 3600.0)
    assert training_hours([]) == 0.0


class _FixedQ:
    """An actor whose Q-values are always 0, 1, ..., 7 (LOOK_UP worst, TURN_RIGHT best)."""

    in_keys = ["target"]

    def __call__(self, observation):
        return TensorDict({"action_value": torch.arange(8.0).unsqueeze(0)}, batch_size=[1])


def _first_actions(searcher: QSearcher, seed: int, n: int = 200) -> list[SearchAction]:
    searcher.reset(None, seed)
    observation = TensorDict({"target": torch.zeros(3)}, batch_size=[])
    return [searcher.act(None, observation) for _ in range(n)]


def test_q_searcher_is_greedy_at_epsilon_zero_and_random_at_the_rate_it_is_given_by_seed():
    assert set(_first_actions(QSearcher(_FixedQ()), seed=3)) == {SearchAction.TURN_RIGHT}
    searcher = QSearcher(_FixedQ(), epsilon=0.25)
    actions = _first_actions(searcher, seed=3)
    random_share = sum(a is not SearchAction.TURN_RIGHT for a in actions) / len(actions)
    assert 0.1 < random_share < 0.3  # 0.25 * 7/8 expected
    assert _first_actions(searcher, seed=3) == actions
    assert _first_actions(searcher, seed=4) != actions
    ranked = searcher.ranked(None, TensorDict({"target": torch.zeros(3)}, batch_size=[]))
    assert sorted(ranked) == list(SearchAction)
    with pytest.raises(ValueError, match="epsilon"):
        QSearcher(_FixedQ(), epsilon=1.5)
