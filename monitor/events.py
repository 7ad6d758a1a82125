"""The monitor's structured log: one JSON object per line, flushed as it happens."""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

Listener = Callable[[dict[str, Any]], None]
HIDDEN_FIELDS = ("t", "event", "state", "perceived")  # too long for a line in words (in events.jsonl)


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


def describe(record: Mapping[str, Any]) -> str:
    """One monitor event in words: its kind, then its fields (atoms as PDDL)."""
    kind = record["event"]
    if kind == "plan":
        steps = "; ".join(" ".join(a) for a in record["actions"])
        return (f"plan for sub-goal {record['subgoal']} (attempt {record['attempt']}, "
                f"{record['template']}, {record['planning_ms']} ms): {steps}")
    fields = ", ".join(f"{k} {_words(v)}" for k, v in record.items() if k not in HIDDEN_FIELDS)
    return f"{kind.replace('_', ' ')}: {fields}" if fields else kind.replace("_", " ")


def _words(value: Any) -> str:
    if isinstance(value, Mapping):
        return "; ".join(f"{k} {_words(v)}" for k, v in value.items()) or "-"
    if isinstance(value, list | tuple | set | frozenset):
        items = list(value)
        if items and all(isinstance(v, str) for v in items):
            return "(" + " ".join(items) + ")"
        return "[" + ", ".join(_words(v) for v in items) + "]" if items else "-"
    return str(value)
