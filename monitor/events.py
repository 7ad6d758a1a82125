"""The monitor's structured log: one JSON object per line, flushed as it happens."""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

Listener = Callable[[dict[str, Any]], None]


class EventLog:
    def __init__(self, path: str | Path | None = None, listeners: Iterable[Listener] = ()) -> None:
        """`listeners` are called with every event as it is emitted (a run's Rerun recording)."""
        self.path = Path(path) if path else None
        self.events: list[dict[str, Any]] = []
        self.listeners = list(listeners)
        if self.path:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.path.write_text("")

    def emit(self, event: str, **fields: Any) -> dict[str, Any]:
        record = {"t": round(time.time(), 4), "event": event, **fields}
        self.events.append(record)
        if self.path:
            with self.path.open("a") as handle:
                handle.write(json.dumps(record, default=_plain) + "\n")
        for listener in self.listeners:
            listener(record)
        return record

    def of(self, event: str) -> list[dict[str, Any]]:
        return [e for e in self.events if e["event"] == event]


def _plain(value: Any) -> Any:
    if isinstance(value, frozenset | set | tuple):
        return sorted(map(_plain, value)) if isinstance(value, frozenset | set) else list(value)
    return str(value)
