"""`vigil train-selector`: the naive Bayes plan selector from task runs' event logs: for every
sub-goal a plan reached, the template that reached it (or scratch) and the state it was
planned from. Writes a model file that keeps those examples and names the logs; a run uses it
with `--set selector=PATH`."""

from __future__ import annotations

import argparse
from pathlib import Path

DEFAULT_OUT = Path("outputs/selector.json")


def register(subparsers) -> None:
    parser = subparsers.add_parser("train-selector", help="train the plan selector from task runs' logs",
                                   description=__doc__)
    parser.add_argument("logs", nargs="+", type=Path, help="event logs (.jsonl) or folders of them")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="model file to write")
    parser.set_defaults(func=run)


def log_files(paths: list[Path]) -> list[Path]:
    """The .jsonl files named, or found in the folders named."""
    from vigil.config import ConfigError

    files = sorted(f for p in paths for f in (p.rglob("*.jsonl") if p.is_dir() else [p]))
    missing = [str(f) for f in files if not f.is_file()]
    if missing or not files:
        raise ConfigError(f"no event logs at {', '.join(missing or map(str, paths))}")
    return files


def run(args: argparse.Namespace) -> int:
    from collections import Counter

    from vigil.config import ConfigError
    from vigil.monitor.selection import (
        SelectorError,
        examples_from_log,
        load_selector,
        read_log,
        save_selector,
    )

    files = log_files(args.logs)
    try:
        examples = [e for f in files for e in examples_from_log(read_log(f))]
        save_selector(args.out, examples, [str(f) for f in files])
        load_selector(args.out)
    except SelectorError as exc:
        raise ConfigError(str(exc)) from None
    counts = Counter(label for label, _, _ in examples)
    print(f"{len(examples)} examples from {len(files)} logs: "
          + ", ".join(f"{n} {label}" for label, n in counts.most_common()))
    print(f"wrote {args.out}")
    return 0
