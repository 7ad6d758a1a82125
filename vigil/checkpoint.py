"""Atomic training checkpoints for every layer: a killed run never leaves a half-written file."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

from vigil.io import write_bytes_atomic


def save_checkpoint(path: str | Path, state: dict[str, Any]) -> Path:
    import torch

    buffer = io.BytesIO()
    torch.save(state, buffer)
    return write_bytes_atomic(path, buffer.getvalue())


def load_checkpoint(path: str | Path) -> dict[str, Any]:
    import torch

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no checkpoint at {path}: train first, or pass --checkpoint")
    return torch.load(path, map_location="cpu", weights_only=False)
