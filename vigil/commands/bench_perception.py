"""`vigil bench perception`: predicate grounding accuracy per predicate of L for Full, BB, GT
masks and no depth on randomised scenes from unseen seeds, beside the paper's ablation table;
detector mAP@0.5 and the latency per 320x240 frame."""

from __future__ import annotations

import argparse
from pathlib import Path

from .bench import bench_subparsers


def register(subparsers) -> None:
    parser = bench_subparsers(subparsers).add_parser("perception", help="predicate grounding accuracy",
                                                     description=__doc__)
    parser.add_argument("--scenes", type=int, default=200, help="scenes (viewpoints) to score")
    parser.add_argument("--detector", choices=("auto", "sim", "learned"), default="auto",
                        help="auto: the learned detector when its weights exist, else the simulator's")
    parser.add_argument("--weights", type=Path, default=None, help="learned detector weights")
    parser.add_argument("--config", default="perception/default", help="perception config or YAML path")
    parser.add_argument("--score-threshold", type=float, default=None,
                        help="learned detector: report detections from this score on (default: the "
                             "threshold stored with its weights); pair with --config perception/learned")
    parser.add_argument("--out", type=Path, default=None,
                        help="JSON path (default benchmarks/results/perception.json)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from vigil.benchmarks import perception
    from vigil.config import ConfigError
    from vigil.perception.learned_detector import DEFAULT_WEIGHTS, LearnedDetector
    from vigil.perception.pipeline import load_perception_config
    from vigil.perception.sim_detector import SimDetector

    if args.scenes < 1:
        raise ConfigError(f"--scenes: {args.scenes} must be >= 1")
    weights = args.weights or DEFAULT_WEIGHTS
    if args.detector == "learned" and not weights.is_file():
        raise ConfigError(f"--detector learned: no weights at {weights}; run `vigil train-detector` first")
    detectors = {"sim": SimDetector()}
    metrics = None
    if weights.is_file():
        detectors["learned"] = LearnedDetector(weights, score_threshold=args.score_threshold)
        metrics = detectors["learned"].metrics
    scored = "sim" if args.detector == "sim" or "learned" not in detectors else "learned"
    config = perception.BenchConfig(scenes=args.scenes)
    kwargs = {"out": args.out} if args.out else {}
    settings = {"config": args.config, "score_threshold": args.score_threshold}
    result = perception.run(detectors, scored, load_perception_config(args.config), config, metrics,
                            settings=settings, **kwargs)
    print(perception.table(result))
    return 0
