"""The `vigil` command: one sub-command per module in `vigil.commands`."""

from __future__ import annotations

import argparse
import importlib
import sys

from vigil.config import ConfigError

# Each module defines `register(subparsers)`, which adds its parser with `func` as default.
COMMAND_MODULES = (
    "vigil.commands.sim_check",
    "vigil.commands.run_task",
    "vigil.commands.experiment",
    "vigil.commands.train_selector",
    "vigil.commands.emulate",
    "vigil.commands.bench_hil",
    "vigil.commands.train_search",
    "vigil.commands.eval_search",
    "vigil.commands.train_detector",
    "vigil.commands.calibrate_detector",
    "vigil.commands.bench_perception",
    "vigil.commands.bench_sim",
    "vigil.commands.results",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="vigil", description="Vision-grounded task execution and monitoring.")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    from vigil.hal.errors import HardwareError

    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ConfigError, HardwareError) as exc:
        print(f"vigil {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
