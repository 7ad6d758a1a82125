"""The frame-stack replay rebuilds exactly the mental maps the environment produced."""

from __future__ import annotations

import pytest
import torch
from torchrl.collectors import Collector

from vigil.config import from_dict
from vigil.envs.config import SearchEnvConfig
from vigil.envs.factory import make_search_env
from vigil.policies.replay import FrameStackReplay
from vigil.policies.replay_journal import ReplayJournal


def collect(depth: bool = False) -> list:
    config = from_dict(SearchEnvConfig, {"episode_steps": 12,
                                         "mental_map": {"history": 5, "size": 32, "depth": depth},
                                         "view_memory": {"enabled": True}})
    env = make_search_env(config, seed=3)
    collector = Collector(env, None, frames_per_batch=30, total_frames=90)
    batches = [b.clone() for b in collector]
    collector.shutdown()
    return batches


@pytest.fixture(scope="module")
def collected():
    return collect()


def test_stacks_rebuilt_from_single_frames_match_the_environment(collected):
    replay = FrameStackReplay(capacity=1000, history=5, channels_per_frame=1, gamma=0.9, n_steps=1)
    for batch in collected:
        replay.extend(batch)
    flat = torch.cat([b.reshape(-1) for b in collected])
    for index in range(len(flat)):
        obs = replay._stack(torch.tensor([index]), 5)[0]
        assert torch.equal(obs, flat[index]["mental_map"]), index


def test_stacks_of_frames_with_a_depth_channel_keep_each_frame_s_channels_together():
    batches = collect(depth=True)
    replay = FrameStackReplay(capacity=1000, history=5, channels_per_frame=2, gamma=0.9)
    for batch in batches:
        replay.extend(batch)
    flat = torch.cat([b.reshape(-1) for b in batches])
    assert flat["mental_map"].shape[1:] == (10, 32, 32)
    for index in range(len(flat)):
        assert torch.equal(replay._stack(torch.tensor([index]), 5)[0], flat[index]["mental_map"]), index


def test_a_one_frame_history_samples_one_frame_each_way(collected):
    replay = FrameStackReplay(capacity=1000, history=1, channels_per_frame=1, gamma=0.9)
    for batch in collected:
        replay.extend(batch)
    sample = replay.sample(16)
    assert sample["mental_map"].shape == sample["next", "mental_map"].shape == (16, 1, 32, 32)


def test_sampled_next_stacks_match_and_n_step_rewards_add_up(collected):
    gamma = 0.9
    replay = FrameStackReplay(capacity=1000, history=5, channels_per_frame=1, gamma=gamma, n_steps=3)
    for batch in collected:
        replay.extend(batch)
    flat = torch.cat([b.reshape(-1) for b in collected])
    sample = replay.sample(64)
    stored = replay._stored
    data = replay.buffer.sample(64)
    for row in range(64):
        i, b = int(data["index"][row]), int(data["boot"][row])
        steps = int(data["steps_to_next_obs"][row])
        assert b == i + steps - 1
        expected = sum(gamma**k * float(flat[i + k]["next", "reward"]) for k in range(steps))
        assert float(data["reward"][row]) == pytest.approx(expected, abs=1e-4)
    assert stored["frame"].shape[1:] == (1, 32, 32)
    assert sample["next", "mental_map"].shape == (64, 5, 32, 32)


def test_vector_observations_are_sampled_with_their_n_step_successors(collected):
    replay = FrameStackReplay(capacity=1000, history=5, channels_per_frame=1, gamma=0.9, n_steps=3,
                              vector_keys=("target", "view_memory"))
    for batch in collected:
        replay.extend(batch)
    flat = torch.cat([b.reshape(-1) for b in collected])
    pairs = set()
    for i in range(len(flat)):
        for steps in (1, 2, 3):
            if i + steps - 1 < len(flat):
                successor = flat[i + steps - 1]["next", "view_memory"]
                pairs.add((tuple(flat[i]["view_memory"].tolist()), tuple(successor.tolist()), steps))
    sample = replay.sample(64)
    assert sample["next", "target"].shape == (64, 13)
    for row in range(64):
        pair = (tuple(sample["view_memory"][row].tolist()),
                tuple(sample["next", "view_memory"][row].tolist()), int(sample["steps_to_next_obs"][row]))
        assert pair in pairs, row


def test_overwritten_predecessors_read_as_empty_frames(collected):
    replay = FrameStackReplay(capacity=40, history=5, channels_per_frame=1, gamma=0.9)
    for batch in collected:
        replay.extend(batch)
    flat = torch.cat([b.reshape(-1) for b in collected])
    for slot in range(40):
        uid = int(replay._stored["uid"][slot])
        obs = replay._stack(torch.tensor([slot]), 5)[0]
        expected = flat[uid]["mental_map"].clone()
        step = int(flat[uid]["step_count"])
        for k in range(5):
            older = uid - (4 - k)
            if older < 90 - 40 and k < 4 and step - (4 - k) >= 0:
                expected[k] = 0
        assert torch.equal(obs, expected), slot


def _stacks_by_age(replay: FrameStackReplay) -> list[tuple[torch.Tensor, torch.Tensor, torch.Tensor]]:
    """Every stored transition's stack, action and n-step reward, oldest transition first."""
    stored = replay._stored
    order = stored["uid"][: len(replay)].argsort()
    obs = replay._stack(order, replay.history)
    return list(zip(obs, stored["action"][order], stored["reward"][order], strict=True))


def test_a_journal_refills_a_fresh_replay_with_what_the_old_one_held(collected, tmp_path):
    keys = ("target", "view_memory")
    original = FrameStackReplay(capacity=50, history=5, channels_per_frame=1, gamma=0.9, n_steps=3,
                                vector_keys=keys)
    journal = ReplayJournal(tmp_path, capacity=50, vector_keys=keys)
    for step, batch in zip((30, 60, 90), collected, strict=True):
        original.extend(batch)
        journal.record(batch)
        journal.flush(step)
    journal.record(collected[0])
    journal.flush(120)  # as if the run were killed before its checkpoint at step 120
    chunks = sorted(p.name for p in tmp_path.iterdir())
    assert chunks == [f"chunk_{step:012d}.pt" for step in (60, 90, 120)]  # 30 is needed by neither

    restored = FrameStackReplay(capacity=50, history=5, channels_per_frame=1, gamma=0.9, n_steps=3,
                                vector_keys=keys)
    assert ReplayJournal(tmp_path, capacity=50, vector_keys=keys).restore(restored, step=90) == 60
    assert not (tmp_path / "chunk_000000000120.pt").exists()
    assert len(restored) == len(original) == 50
    pairs = zip(_stacks_by_age(original), _stacks_by_age(restored), strict=True)
    for (obs_a, act_a, rew_a), (obs_b, act_b, rew_b) in pairs:
        assert torch.equal(obs_a, obs_b) and torch.equal(act_a, act_b) and torch.equal(rew_a, rew_b)
