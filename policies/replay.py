"""A replay buffer that stores each step's newest mental-map frame once and rebuilds the
frame stacks at sample time, with n-step returns.

Every stored transition keeps a pointer to its predecessor in the same episode, so stacks are
rebuilt by following pointers, whatever order collectors (one env or several workers) deliver
the steps in. A predecessor that was overwritten, or that precedes the episode, reads as an
empty (zero) frame, as the environment's own mental map does after a reset.
"""

from __future__ import annotations

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer

COLLECTOR_TRAJ = ("collector", "traj_ids")


class FrameStackReplay:
    """`vector_keys` are the small observations (the target, the view memory) stored as they
    are, for each step and its successor."""

    def __init__(
        self, capacity: int, history: int, channels_per_frame: int, gamma: float, n_steps: int = 1,
        vector_keys: tuple[str, ...] = ("target",),
    ) -> None:
        self.capacity, self.history, self.channels = capacity, history, channels_per_frame
        self.gamma, self.n_steps, self.vector_keys = gamma, n_steps, tuple(vector_keys)
        self.buffer = TensorDictReplayBuffer(storage=LazyTensorStorage(capacity))
        self._written = 0  # transitions ever written: the next uid
        self._last: dict[int, tuple[int, int]] = {}  # trajectory id -> (index, uid) of its last step

    def __len__(self) -> int:
        return len(self.buffer)

    def extend(self, batch: TensorDictBase) -> None:
        """Store a collector batch (flat, in time order per trajectory)."""
        batch = batch.reshape(-1)
        count = batch.shape[0]
        uids = torch.arange(self._written, self._written + count)
        indices = uids % self.capacity
        traj = batch.get(COLLECTOR_TRAJ).reshape(-1).tolist()
        step = batch.get("step_count").reshape(-1).tolist()
        prev_index, prev_uid = torch.full((count,), -1), torch.full((count,), -1)
        for k in range(count):
            if step[k] > 0 and traj[k] in self._last:
                prev_index[k], prev_uid[k] = self._last[traj[k]]
            self._last[traj[k]] = (int(indices[k]), int(uids[k]))
        reward_n, steps_n, boot, done_n = self._n_step(batch, traj)
        record = TensorDict(
            {
                "frame": batch["frame"],
                "next_frame": batch["next", "frame"],
                **{key: batch[key] for key in self.vector_keys},
                **{f"next_{key}": batch["next", key] for key in self.vector_keys},
                "action": batch["action"],
                "reward": reward_n,
                "steps_to_next_obs": steps_n,
                "terminated": done_n,
                "boot": indices[boot],
                "uid": uids,
                "prev_index": prev_index,
                "prev_uid": prev_uid,
            },
            batch_size=[count],
        )
        self.buffer.extend(record)
        self._written += count

    def _n_step(self, batch: TensorDictBase, traj: list[int]):
        """n-step discounted rewards within the batch; the bootstrap step is the last one
        reached before the episode or the batch ends."""
        count = batch.shape[0]
        rewards = batch["next", "reward"].reshape(-1)
        terminated = batch["next", "terminated"].reshape(-1)
        done = batch["next", "done"].reshape(-1)
        reward_n, steps_n = torch.zeros(count), torch.ones(count, dtype=torch.int64)
        boot, done_n = torch.arange(count), torch.zeros(count, dtype=torch.bool)
        for k in range(count):
            total, j = 0.0, k
            for n in range(self.n_steps):
                j = k + n
                total += (self.gamma**n) * float(rewards[j])
                if done[j] or j + 1 >= count or traj[j + 1] != traj[k] or n + 1 == self.n_steps:
                    break
            reward_n[k], steps_n[k], boot[k], done_n[k] = total, j - k + 1, j, bool(terminated[j])
        return reward_n.unsqueeze(-1), steps_n.unsqueeze(-1), boot, done_n.unsqueeze(-1)

    @property
    def _stored(self) -> TensorDictBase:
        """The storage's tensordict, for gathering single keys without copying whole records."""
        return self.buffer.storage._storage

    def _stack(self, index: torch.Tensor, count: int) -> torch.Tensor:
        """The `count` frames ending at transitions `index` (inclusive), oldest first, joined
        along channels in one gather: (len(index), count * channels, size, size)."""
        stored = self._stored
        if count == 0:  # the next stack of a one-frame history is the next frame alone
            return stored["frame"].new_zeros((index.shape[0], 0, *stored["frame"].shape[-2:]))
        prev_index, prev_uid, uid = stored["prev_index"], stored["prev_uid"], stored["uid"]
        chain = torch.empty(count, index.shape[0], dtype=torch.int64)
        valid = torch.ones(count, index.shape[0], dtype=torch.bool)
        chain[0] = index
        for k in range(1, count):
            current = chain[k - 1]
            prev = prev_index[current]
            intact = uid[prev.clamp(min=0)] == prev_uid[current]
            valid[k] = valid[k - 1] & (prev >= 0) & intact
            chain[k] = torch.where(valid[k], prev, current)
        # index_select: a tenth of the time of advanced indexing for these uint8 frames
        frames = stored["frame"].index_select(0, chain.flip(0).T.reshape(-1))
        frames.mul_(valid.flip(0).T.reshape(-1, 1, 1, 1).to(frames.dtype))
        return frames.reshape(index.shape[0], -1, *frames.shape[-2:])

    def sample(self, batch_size: int) -> TensorDict:
        """A batch in the layout DQNLoss reads, with both stacks rebuilt."""
        data = self.buffer.sample(batch_size)
        obs = self._stack(data["index"], self.history)
        boot = data["boot"]
        next_frames = [self._stack(boot, self.history - 1), self._stored["next_frame"].index_select(0, boot)]
        return TensorDict(
            {
                "mental_map": obs,
                **{key: data[key] for key in self.vector_keys},
                "action": data["action"],
                "steps_to_next_obs": data["steps_to_next_obs"],
                "next": {
                    "mental_map": torch.cat(next_frames, dim=-3),
                    **{key: self._stored[f"next_{key}"][boot] for key in self.vector_keys},
                    "reward": data["reward"],
                    "terminated": data["terminated"],
                    "done": data["terminated"],
                },
            },
            batch_size=[batch_size],
        )
