"""Atomic training checkpoints for every layer: a killed run never leaves a half-written file,
and a missing, corrupt or foreign file is refused with the file's name, not a traceback."""

from __future__ import annotations

import io
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from vigil.config import ConfigError
from vigil.io import write_bytes_atomic


class CheckpointError(ConfigError):
    """A checkpoint or weights file that is missing, unreadable, or not of the expected kind."""


def save_checkpoint(path: str | Path, state: dict[str, Any]) -> Path:
    import torch

    buffer = io.BytesIO()
    torch.save(state, buffer)
    return write_bytes_atomic(path, buffer.getvalue())


def load_checkpoint(path: str | Path, what: str = "checkpoint", required: Iterable[str] = (),
                    hint: str = "train first, or pass another file") -> dict[str, Any]:
    """The saved state at `path`, a dict holding every key of `required`; `what` names the file
    in errors (e.g. "search policy") and `hint` says what to do about them."""
    import torch

    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"no {what} at {path}: {hint}")
    try:
        state = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as exc:  # torch raises pickle, zip and EOF errors of many types
        raise CheckpointError(f"{what} {path} cannot be read ({type(exc).__name__}: {exc}); "
                              f"the file is corrupt or not a vigil {what}: {hint}") from exc
    missing = [key for key in required if not isinstance(state, dict) or key not in state]
    if missing:
        raise CheckpointError(f"{what} {path} is not a vigil {what}: it lacks {', '.join(missing)}; {hint}")
    return state
