"""The replay buffer's journal: the collector batches of a run, written in chunks beside its
checkpoints, so that a resumed run starts from the replay it had rather than an empty one.

Each checkpoint first writes the batches collected since the one before as one chunk file
(atomically), named by the step it ends at. A resume feeds the newest chunks up to the
checkpoint's step, enough to fill the buffer, back through `FrameStackReplay.extend`; a chunk
written after the checkpoint (a run killed between the two writes) is dropped. A chunk is
deleted once neither the newest checkpoint nor the one before it needs it.
"""

from __future__ import annotations

import io
from pathlib import Path

import torch
from tensordict import TensorDictBase

from vigil.io import write_bytes_atomic

from .replay import COLLECTOR_TRAJ, FrameStackReplay

CHUNK_GLOB = "chunk_*.pt"


class ReplayJournal:
    def __init__(self, folder: Path, capacity: int, vector_keys: tuple[str, ...]) -> None:
        self.folder, self.capacity = Path(folder), capacity
        self.keys = [
            "frame", "action", "step_count", COLLECTOR_TRAJ, *vector_keys,
            *[("next", key) for key in ("frame", "reward", "terminated", "done", *vector_keys)],
        ]
        self._pending: list[TensorDictBase] = []

    def record(self, batch: TensorDictBase) -> None:
        """Keep a collector batch, as `FrameStackReplay.extend` reads it, for the next chunk."""
        self._pending.append(batch.select(*self.keys).reshape(-1).clone())

    def flush(self, step: int) -> None:
        """Write the batches kept since the last flush as the chunk ending at `step`."""
        if self._pending:
            buffer = io.BytesIO()
            torch.save(torch.cat(self._pending), buffer)
            write_bytes_atomic(self._chunk_path(step), buffer.getvalue())
            self._pending = []
        self._prune()

    def restore(self, replay: FrameStackReplay, step: int) -> int:
        """Refill `replay` with the newest chunks up to `step`; returns the transitions fed."""
        for late in (p for p in self._chunks() if _chunk_step(p) > step):
            late.unlink()
        fed = 0
        for path in self._needed(self._chunks()):
            batch = torch.load(path, weights_only=False)
            replay.extend(batch)
            fed += batch.shape[0]
        return fed

    def _chunk_path(self, step: int) -> Path:
        return self.folder / f"chunk_{step:012d}.pt"

    def _chunks(self) -> list[Path]:
        """Chunk files, oldest first."""
        return sorted(self.folder.glob(CHUNK_GLOB), key=_chunk_step)

    def _needed(self, chunks: list[Path]) -> list[Path]:
        """The newest of `chunks` (oldest first) that together hold at least `capacity` steps."""
        needed, held = [], 0
        for index in range(len(chunks) - 1, -1, -1):
            if held >= self.capacity:
                break
            needed.insert(0, chunks[index])
            previous = _chunk_step(chunks[index - 1]) if index > 0 else 0
            held += _chunk_step(chunks[index]) - previous
        return needed

    def _prune(self) -> None:
        chunks = self._chunks()
        keep = set(self._needed(chunks)) | set(self._needed(chunks[:-1]))
        for path in chunks:
            if path not in keep:
                path.unlink()


def _chunk_step(path: Path) -> int:
    return int(path.stem.split("_")[-1])
