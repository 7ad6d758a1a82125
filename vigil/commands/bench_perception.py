"""`vigil bench perception`: predicate grounding accuracy per predicate of L for Full, BB, GT
masks and no depth on randomised scenes from unseen seeds, beside the paper's ablation table;
recognition of an item held by the robot, by the person and free; detector mAP@0.5 and the
latency per 320x240 frame."""

from __future__ import annotations

import argparse
from pathlib import Path

from .bench import bench_subparsers
from .overrides import add_set_argument, parse_overrides


def register(subparsers) -> None:
    parser = bench_subparsers(subparsers).add_parser("perception", help="predicate grounding accuracy",
                                                     description=__doc__)
    parser.add_argument("--scenes", type=int, default=200, help="scenes (viewpoints) to score")
    parser.add_argument("--recognition-scenes", type=int, default=60,
                        help="scenes per condition of the recognition figure (an item held by the robot, "
                             "held by the person, free)")
    parser.add_argument("--first-seed", type=int, default=None,
                        help="seed of the first scene (default 20000, the benchmark's unseen scenes; "
                             "tuning runs use 30000, which neither the benchmark nor the detector's "
                             "renders reach)")
    parser.add_argument("--detector", choices=("sim", "learned"), default=None,
                        help="the detector scored (default: the config's detector.backend); both are timed "
                             "when the learned detector's weights exist")
    parser.add_argument("--weights", type=Path, default=None, help="learned detector weights")
    parser.add_argument("--config", default="perception/default",
                        help="perception config or YAML path; perception/learned runs the learned "
                             "detector at its operating point")
    parser.add_argument("--rgb-noise", type=float, default=None,
                        help="standard deviation of the camera's pixel noise, in grey levels (default 3; "
                             "0: none, and the ten frames of a batch show one image)")
    parser.add_argument("--out", type=Path, default=None,
                        help="JSON path (default benchmarks/results/perception.json)")
    add_set_argument(parser)  # perception config values, e.g. --set segmentation.seed=1
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from vigil.benchmarks import perception
    from vigil.config import ConfigError
    from vigil.config import replace as override
    from vigil.perception.detector_config import learned_weights, make_detector
    from vigil.perception.pipeline import load_perception_config

    if args.scenes < 1:
        raise ConfigError(f"--scenes: {args.scenes} must be >= 1")
    if args.recognition_scenes < 1:
        raise ConfigError(f"--recognition-scenes: {args.recognition_scenes} must be >= 1")
    bench = perception.BenchConfig(scenes=args.scenes, recognition_scenes=args.recognition_scenes)
    if args.first_seed is not None:
        if args.first_seed < 0:
            raise ConfigError(f"--first-seed: {args.first_seed} must be >= 0")
        bench = replace(bench, first_seed=args.first_seed)
    if args.rgb_noise is not None:
        if not 0.0 <= args.rgb_noise <= 64.0:
            raise ConfigError(f"--rgb-noise: {args.rgb_noise} grey levels is outside [0, 64]")
        bench = replace(bench, rgb_noise=args.rgb_noise)
    overrides = parse_overrides(args.overrides)
    config = override(load_perception_config(args.config), overrides)
    scored = args.detector or config.detector.backend
    learned_config = replace(config.detector, backend="learned",
                             weights=str(args.weights) if args.weights else config.detector.weights)
    detectors = {"sim": make_detector(replace(config.detector, backend="sim"))}
    if scored == "learned" or learned_weights(learned_config).is_file():
        detectors["learned"] = make_detector(learned_config)
    learned = detectors.get("learned")
    settings = {"config": args.config, "overrides": overrides, "detector": scored,
                "score_threshold": learned.config.score_threshold if scored == "learned" else None}
    kwargs = {"out": args.out} if args.out else {}
    result = perception.run(detectors, scored, config, bench,
                            learned.metrics if learned else None, settings=settings, **kwargs)
    print(perception.table(result))
    return 0
