"""`vigil bench hal-sim`, `search-env`, `search-physics`, `planning`, `detector-scores`,
`floor-items`, `plan-selection`, `disturb` and `ray-scaling`: throughput, timing and
physics-rate benchmarks, the detectors' scores side by side (on search frames, on items dropped
on the floor), plans from templates against plans from scratch, the monitor's detection of a
disturbance under both monitoring modes, and search training on a Ray cluster of one and two
nodes."""

from __future__ import annotations

import argparse
import importlib

from .bench import bench_subparsers

BENCHMARKS = {
    "hal-sim": ("hal_sim", "HAL step rate and frame capture time per resolution"),
    "search-env": ("search_env", "visual-search environment steps per second"),
    "search-physics": ("search_physics", "the search actions and the shipped policy at 60 Hz and the search "
                                         "robot's physics rate"),
    "planning": ("planning", "planning time per sub-goal, Fast Downward direct and through UP"),
    "detector-scores": ("detector_scores", "the learned detector's scores beside the simulated one's, "
                                           "per class and distance, on search frames"),
    "plan-selection": ("plan_selection", "planning time and sub-goals reached by the library's templates "
                                         "against planning from scratch"),
    "floor-items": ("floor_items", "items dropped on the floor seen from 0.8-3 m: reported by the shipped "
                                   "detector and a candidate's, side by side"),
    "disturb": ("disturb", "the disturb fault's detection delay and recovery, state-sequence monitoring "
                           "against step-local checks"),
    "ray-scaling": ("ray_scaling", "search training with its Ray collector actors on one node and spread "
                                   "over two (raylets on loopback)"),
}


def register(subparsers) -> None:
    group = bench_subparsers(subparsers)
    for name, (module, summary) in BENCHMARKS.items():
        parser = group.add_parser(name, help=summary, description=summary)
        importlib.import_module(f"vigil.benchmarks.{module}").add_arguments(parser)
        parser.set_defaults(func=run, module=module)


def run(args: argparse.Namespace) -> int:
    return importlib.import_module(f"vigil.benchmarks.{args.module}").run(args)
