"""Target sampling: uniform as before, adaptive towards the classes training finds least."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from vigil.config import ConfigError, from_dict, replace
from vigil.envs.config import SearchEnvConfig
from vigil.envs.factory import make_search_env
from vigil.envs.target_sampling import TargetSampler, TargetSamplingConfig
from vigil.envs.visual_search import SearchAction

CLASSES = ("cup", "table", "spanner")
ADAPTIVE = TargetSamplingConfig(mode="adaptive", smoothing=0.5, floor=0.1)


def test_uniform_draws_what_an_unweighted_choice_draws_from_the_same_seed():
    sampler = TargetSampler(TargetSamplingConfig(), CLASSES)
    draws = [sampler.draw(list(CLASSES), np.random.default_rng(s)) for s in range(20)]
    assert draws == [str(np.random.default_rng(s).choice(list(CLASSES))) for s in range(20)]


def test_adaptive_draws_classes_found_least_most_often_and_mastered_ones_at_the_floor():
    sampler = TargetSampler(ADAPTIVE, CLASSES)
    for _ in range(10):
        sampler.record("table", True)
        sampler.record("cup", True)
        sampler.record("spanner", False)
        sampler.record("cup", False)
    weights = dict(zip(CLASSES, sampler.weights(list(CLASSES)), strict=True))
    assert weights["spanner"] > weights["cup"] > weights["table"]
    assert weights["table"] == pytest.approx(0.1 / (1.0 + 0.1 + (1 - sampler.success["cup"])))
    rng = np.random.default_rng(0)
    counts = {c: 0 for c in CLASSES}
    for _ in range(2000):
        counts[sampler.draw(list(CLASSES), rng)] += 1
    assert counts["spanner"] > 4 * counts["table"]


@pytest.mark.parametrize("bad", [{"mode": "hardest"}, {"smoothing": 0.0}, {"floor": 1.5}])
def test_bad_sampling_settings_are_refused_with_the_key_named(bad):
    with pytest.raises(ConfigError, match="target_sampling"):
        TargetSamplingConfig(**bad)


def test_each_training_episode_reports_its_target_and_whether_it_was_found_and_evaluation_draws_uniformly():
    config = from_dict(SearchEnvConfig, {"mental_map": {"history": 2, "size": 32}, "episode_steps": 3,
                                         "target_sampling": {"mode": "adaptive"}})
    env = make_search_env(config, seed=0)
    reports = []
    env.target_sampler.record = lambda target, found: reports.append((target, found))
    for seed in (4, 6):
        td = env.reset(env.reset_input(seed))
        successes = []
        look_left = torch.nn.functional.one_hot(torch.tensor(int(SearchAction.LOOK_LEFT)), len(SearchAction))
        for _ in range(3):
            td["action"] = look_left.clone()
            td = env.step(td)["next"]
            successes.append(bool(td["success"]))
        assert reports[-1] == (env.target, any(successes))
    assert len(reports) == 2
    env.robot.close()
    evaluation = make_search_env(replace(config, {"mode": "eval"}), seed=0)
    assert evaluation.target_sampler.config.mode == "uniform"
    evaluation.robot.close()
