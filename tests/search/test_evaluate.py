"""The paper's evaluation protocol: a budget of steps per searcher on shared seeds, SPL, and
the success per target class."""

from __future__ import annotations

import pytest

from vigil.config import from_dict
from vigil.envs.config import SearchEnvConfig
from vigil.envs.factory import make_search_env
from vigil.policies.baselines import OracleSearcher, RandomSearcher
from vigil.policies.evaluate import evaluate
from vigil.policies.report import target_table, training_hours


def test_evaluation_spends_its_budget_on_shared_seeds_and_breaks_success_down_by_target():
    config = from_dict(SearchEnvConfig, {"mode": "eval", "mental_map": {"history": 2, "size": 32}})
    env = make_search_env(config, seed=0)
    results = evaluate(env, [OracleSearcher(), RandomSearcher()], budget_steps=60, progress=False)
    env.robot.close()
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


def test_training_hours_add_each_batch_steps_over_its_rate_whatever_the_batch_size():
    history = [{"step": 200, "steps_per_s": 100.0}, {"step": 300, "steps_per_s": 50.0, "loss": 0.1},
               {"step": 700, "steps_per_s": 40.0}]
    assert training_hours(history) == pytest.approx((2.0 + 2.0 + 10.0) / 3600.0)
    assert training_hours([]) == 0.0
