"""What the training commands share about their run folders."""

from __future__ import annotations

from pathlib import Path
from typing import Protocol


class Resumable(Protocol):
    @property
    def checkpoint_path(self) -> Path: ...

    def resume(self) -> None: ...


def open_run(trainer: Resumable, resume: bool) -> bool:
    """Resume the trainer's run when asked; False (said why) where a new run would overwrite
    the checkpoint of an earlier one."""
    if resume:
        trainer.resume()
        return True
    if trainer.checkpoint_path.exists():
        print(f"{trainer.checkpoint_path} exists: pass --resume to continue it, or use another --run-dir")
        return False
    return True
