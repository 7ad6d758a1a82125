"""`vigil calibrate-detector`: fit the simulated detector's calibrated score model to the learned
detector's reports on search frames of seeded layouts (by default the training side of the seeds,
which no evaluation reaches), and write it where `detector.sim.score_model: calibrated` reads it."""

from __future__ import annotations

import argparse
from pathlib import Path

from vigil.config import ConfigError

FIRST_SEED = 4_100_000  # even seeds from here: training side, apart from `bench detector-scores`'
FLOOR = 0.1  # the search's reporting floor: the score a glimpse counts from


def register(subparsers) -> None:
    from vigil.perception.score_calibration import DEFAULT_CALIBRATION

    parser = subparsers.add_parser("calibrate-detector", help="fit the simulated detector to the learned one",
                                   description=__doc__)
    parser.add_argument("--layouts", type=int, default=300, help="seeded layouts")
    parser.add_argument("--views", type=int, default=20, help="frames per layout, one random action apart")
    parser.add_argument("--first-seed", type=int, default=FIRST_SEED, help="seed of the first layout")
    parser.add_argument("--weights", type=Path, default=None,
                        help="learned detector weights (default: the shipped ones)")
    parser.add_argument("--out", type=Path, default=DEFAULT_CALIBRATION, help="calibration file to write")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from vigil.config import replace
    from vigil.envs.config import SearchEnvConfig
    from vigil.envs.detector_sightings import record_sightings
    from vigil.perception.score_calibration import fit_calibration

    if args.layouts < 1 or args.views < 1:
        raise ConfigError("--layouts and --views must be at least 1")
    config = replace(SearchEnvConfig(), {"detector.weights": str(args.weights)} if args.weights else {})
    log = record_sightings(args.first_seed, args.layouts, args.views, FLOOR, config)
    source = {"weights": str(args.weights or "shipped"), "first_seed": args.first_seed,
              "layouts": args.layouts, "views": args.views, "frames": log.frames,
              "objects": len(log.sightings)}
    calibration = fit_calibration(log.sightings, log.unmatched, log.frames, FLOOR, source=source)
    calibration.save(args.out)
    print(f"{len(log.sightings)} objects in view on {log.frames} frames; calibration written to {args.out}")
    for label, model in calibration.classes.items():
        print(f"  {label:13s} false positives/frame {model.false_positives_per_frame:.3f}  "
              f"score sigma {model.score_sigma:.2f}")
    return 0
