"""`vigil train-search`: train the visual-search DQN; `--resume` continues a killed run."""

from __future__ import annotations

import argparse
from pathlib import Path

from .overrides import add_set_argument, parse_overrides
from .runs import open_run


def register(subparsers) -> None:
    parser = subparsers.add_parser("train-search", help="train the visual-search policy", description=__doc__)
    parser.add_argument(
        "--config", default="search/fast", help="built-in config (search/fast, search/paper) or YAML"
    )
    parser.add_argument("--run-dir", type=Path, default=Path("outputs/runs/search"),
                        help="checkpoints and logs")
    parser.add_argument("--resume", action="store_true", help="continue from RUN_DIR/checkpoint.pt")
    add_set_argument(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from vigil.policies.config import load_search_config
    from vigil.policies.train import SearchTrainer

    config = load_search_config(args.config, parse_overrides(args.overrides))
    trainer = SearchTrainer(config, args.run_dir)
    if not open_run(trainer, args.resume):
        return 2
    if args.resume:
        print(f"resumed at step {trainer.steps} of {config.train.total_steps}")
    policy = trainer.train()
    print(f"trained {trainer.steps} steps ({trainer.updates} updates); policy in {policy}")
    return 0
