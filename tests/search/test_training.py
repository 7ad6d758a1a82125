"""A short DQN run: finite loss, a checkpoint, and a resume that continues it."""

from __future__ import annotations

import math
import warnings

import pytest
import torch

from vigil.checkpoint import load_checkpoint
from vigil.config import ConfigError
from vigil.policies.config import load_search_config
from vigil.policies.train import SearchTrainer

SHORT = {
    "env.mental_map.history": 4,
    "env.mental_map.size": 48,
    "train.total_steps": 200,
    "train.learning_starts": 50,
    "train.replay_size": 1000,
    "train.frames_per_batch": 50,
    "train.checkpoint_every": 100,
    "train.updates_per_step": 0.25,
    "train.workers": 1,
}


def test_short_run_learns_checkpoints_and_resumes(tmp_path):
    config = load_search_config("search/fast", SHORT)
    trainer = SearchTrainer(config, tmp_path)
    trainer.train(progress=False)
    state = load_checkpoint(tmp_path / "checkpoint.pt")
    assert state["steps"] == 200 and trainer.updates > 0
    losses = [h["loss"] for h in state["history"] if "loss" in h]
    assert losses and all(math.isfinite(v) for v in losses)
    epsilon = float(trainer.egreedy.eps)

    longer = load_search_config("search/fast", {**SHORT, "train.total_steps": 300})
    resumed = SearchTrainer(longer, tmp_path)
    resumed.resume()
    assert resumed.steps == 200 and float(resumed.egreedy.eps) == epsilon
    assert len(resumed.replay) == len(trainer.replay) == 200  # refilled from the replay's journal
    assert torch.equal(resumed.replay._stored["frame"][:200], trainer.replay._stored["frame"][:200])
    resumed.train(progress=False)
    assert resumed.steps == 300 and resumed.updates > trainer.updates
    assert (tmp_path / "policy.pt").is_file()


def test_time_budget_ends_the_run_and_counts_over_resumes(tmp_path):
    config = load_search_config("search/fast", {**SHORT, "train.time_budget_s": 1e-3})
    trainer = SearchTrainer(config, tmp_path)
    trainer.train(progress=False)
    assert trainer.steps == 50 and trainer.wall_s > 0  # the first batch spends the budget
    spent = SearchTrainer(config, tmp_path)
    spent.resume()
    spent.train(progress=False)
    assert spent.steps == 50 and spent.wall_s == trainer.wall_s

    more = SearchTrainer(load_search_config("search/fast", {**SHORT, "train.time_budget_s": 3600}), tmp_path)
    more.resume()
    more.train(progress=False)
    assert more.steps == 200 and more.wall_s > trainer.wall_s


def test_the_view_memory_reaches_the_q_network_in_training(tmp_path):
    overrides = {**SHORT, "env.view_memory.enabled": True, "train.total_steps": 100}
    config = load_search_config("search/fast", overrides)
    trainer = SearchTrainer(config, tmp_path)
    assert trainer.actor.in_keys[-1] == "view_memory"
    trainer.train(progress=False)
    sample = trainer.replay.sample(8)
    assert sample["next", "view_memory"].shape == (8, config.env.view_memory.size)
    assert trainer.updates > 0


def test_two_worker_processes_collect_for_training(tmp_path, monkeypatch):
    config = load_search_config("search/fast", {**SHORT, "train.workers": 2, "train.total_steps": 100})
    trainer = SearchTrainer(config, tmp_path)
    learn, threads = trainer._learn, []

    def counting_learn(frames):
        threads.append(torch.get_num_threads())
        return learn(frames)

    monkeypatch.setattr(trainer, "_learn", counting_learn)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        trainer.train(progress=False)
    assert trainer.steps == 100 and len(trainer.replay) == 100 and trainer.updates > 0
    assert set(threads) == {config.train.threads}  # the collector leaves the learner its threads
    # the workers' weights sync atomically: torchrl warns when they may read a half-written update
    assert not [w for w in caught if "atomic" in str(w.message)]


def test_ray_actors_collect_for_training_on_a_local_instance(tmp_path):
    pytest.importorskip("ray")
    config = load_search_config(
        "search/fast", {**SHORT, "train.workers": 2, "train.collector": "ray", "train.total_steps": 100}
    )
    trainer = SearchTrainer(config, tmp_path)
    trainer.train(progress=False)
    assert trainer.steps == 100 and len(trainer.replay) == 100 and trainer.updates > 0
    # the two actors' episodes stay apart: each step's predecessor ended on the frame it starts from
    stored = trainer.replay.buffer[:]
    linked = stored["prev_index"] >= 0
    assert linked.sum() >= 90
    assert (stored["next_frame"][stored["prev_index"][linked]] == stored["frame"][linked]).all()


def test_ray_workers_must_split_the_batch_evenly():
    with pytest.raises(ConfigError, match="split evenly"):
        load_search_config("search/fast", {"train.workers": 3, "train.collector": "ray",
                                           "train.frames_per_batch": 100})


def test_policy_holds_the_online_weights_and_a_finished_run_exports_them_again(tmp_path):
    config = load_search_config("search/fast", {**SHORT, "train.export": "online"})
    trainer = SearchTrainer(config, tmp_path)
    trainer.train(progress=False)
    online = trainer.actor.state_dict()
    exported = load_checkpoint(tmp_path / "policy.pt")["actor"]
    assert exported.keys() == online.keys() and all(torch.equal(exported[k], online[k]) for k in exported)

    (tmp_path / "policy.pt").unlink()
    finished = SearchTrainer(config, tmp_path)
    finished.resume()
    finished.train(progress=False)  # nothing left to train: the policy is exported again
    exported = load_checkpoint(tmp_path / "policy.pt")["actor"]
    assert all(torch.equal(exported[k], online[k]) for k in exported)


def test_averaged_weights_are_kept_over_resumes_and_exported(tmp_path):
    config = load_search_config("search/fast", {**SHORT, "train.export": "average", "train.average_tau": 0.1})
    trainer = SearchTrainer(config, tmp_path)
    trainer.train(progress=False)
    average = {k: v.clone() for k, v in trainer.average.module.state_dict().items()}
    exported = load_checkpoint(tmp_path / "policy.pt")["actor"]
    assert all(torch.equal(exported[k], average[k]) for k in exported)
    assert any(not torch.equal(average[k], trainer.actor.state_dict()[k]) for k in exported)

    resumed = SearchTrainer(config, tmp_path)
    resumed.resume()
    assert all(torch.equal(resumed.average.module.state_dict()[k], average[k]) for k in average)
    assert int(resumed.average.n_averaged) == trainer.updates


def test_init_starts_a_run_from_a_policy_and_refuses_one_of_another_network(tmp_path):
    SearchTrainer(load_search_config("search/fast", SHORT), tmp_path / "first").train(progress=False)
    policy = tmp_path / "first" / "policy.pt"
    tuned = SearchTrainer(load_search_config("search/fast", {**SHORT, "train.init": str(policy)}),
                          tmp_path / "tuned")
    exported = load_checkpoint(policy)["actor"]
    assert all(torch.equal(value, exported[key]) for key, value in tuned.actor.state_dict().items())
    other = {**SHORT, "env.mental_map.history": 3, "train.init": str(policy)}
    with pytest.raises(ConfigError, match="train.init: .*policy.pt was trained with another env.mental_map"):
        SearchTrainer(load_search_config("search/fast", other), tmp_path / "other")
