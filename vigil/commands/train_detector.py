"""`vigil train-detector`: render the lab with domain randomisation, train the Faster R-CNN
detector, report mAP@0.5 per class, export the weights; `--resume` continues a killed run,
`--init` trains on from exported weights (the shipped detector) in a new run."""

from __future__ import annotations

import argparse
from pathlib import Path

from .overrides import add_set_argument, parse_overrides
from .runs import open_run


def register(subparsers) -> None:
    parser = subparsers.add_parser("train-detector", help="train the learned object detector",
                                   description=__doc__)
    parser.add_argument("--config", default="perception/detector", help="built-in config or YAML path")
    parser.add_argument("--run-dir", type=Path, default=Path("outputs/runs/detector"),
                        help="renders, checkpoints and log")
    parser.add_argument("--weights", type=Path, default=None,
                        help="where to export the trained weights (default perception/weights/detector.pt)")
    parser.add_argument("--resume", action="store_true", help="continue from RUN_DIR/checkpoint.pt")
    parser.add_argument("--init", type=Path, default=None, metavar="WEIGHTS",
                        help="start a new run from exported weights, e.g. perception/weights/detector.pt")
    add_set_argument(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from vigil.perception.detector_training import DetectorTrainer, load_detector_config
    from vigil.perception.learned_detector import DEFAULT_WEIGHTS, LearnedDetector

    config = load_detector_config(args.config, parse_overrides(args.overrides))
    trainer = DetectorTrainer(config, args.run_dir)
    if args.resume and args.init:
        print("--resume continues RUN_DIR's own checkpoint; --init starts a new run: pass one of them")
        return 2
    if not open_run(trainer, args.resume):
        return 2
    if args.resume:
        print(f"resumed at iteration {trainer.iteration} of {config.train.iterations}")
    if args.init:
        if not args.init.is_file():
            print(f"--init: no weights at {args.init}")
            return 2
        trainer.start_from(args.init)
        print(f"starting from {args.init} ({trainer.started_from['iterations']} iterations, held-out mAP@0.5 "
              f"{trainer.started_from['holdout_map50']})")
    weights = trainer.train(args.weights or DEFAULT_WEIGHTS)
    metrics = LearnedDetector(weights).metrics
    print(f"trained {metrics['iterations']} iterations; weights in {weights}")
    for split in ("validation", "holdout"):
        print(f"{split}: mAP@0.5 {metrics[split]['map50']:.3f}  " + "  ".join(
            f"{k} {v:.2f}" for k, v in metrics[split]["ap50"].items() if v is not None))
    return 0
