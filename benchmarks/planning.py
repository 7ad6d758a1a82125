"""Planning time per sub-goal of the task protocol: Fast Downward called directly beside the
same planner through Unified Planning, on the same problems in one run (cache off, so every
call plans). The problems are the plan library's solvable example states with their
sub-goals.
Run alone on the machine: `vigil bench planning`."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from vigil.bench import RESULTS_DIR, write_result


def problems(count: int) -> list:
    """`count` solvable problems spread evenly over the library's example states, each the
    planning problem of its sub-goal's template."""
    from vigil.monitor.library import TEMPLATES, example_states
    from vigil.monitor.planner import Planner, PlanningError

    screen = Planner()
    solvable = []
    for name, goal, state in example_states():
        case = TEMPLATES[name].problem(goal, state)
        try:
            screen.solve(*case)
        except PlanningError:
            continue
        solvable.append(case)
    return [solvable[i] for i in np.linspace(0, len(solvable) - 1, min(count, len(solvable))).astype(int)]


def time_engine(engine: str, cases: list) -> tuple[list[float], list[int]]:
    from vigil.monitor.planner import Planner

    planner = Planner(engine=engine, cache_size=0)
    planner.solve(*cases[0])  # parse the domain, warm the engine
    times, lengths = [], []
    for case in cases:
        start = time.perf_counter()
        plan = planner.solve(*case)
        times.append(1000.0 * (time.perf_counter() - start))
        lengths.append(len(plan.steps))
    return times, lengths


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, default=RESULTS_DIR, help="results folder")
    parser.add_argument("--problems", type=int, default=40, help="sub-goal problems timed per engine")


def run(args: argparse.Namespace) -> int:
    cases = problems(args.problems)
    direct, direct_len = time_engine("downward", cases)
    through_up, up_len = time_engine("fast-downward", cases)
    result = {
        "problems": len(cases),
        "direct_ms": {"mean": float(np.mean(direct)), "p95": float(np.percentile(direct, 95))},
        "unified_planning_ms": {"mean": float(np.mean(through_up)),
                                "p95": float(np.percentile(through_up, 95))},
        "speedup": float(np.mean(through_up) / np.mean(direct)),
        "same_plan_lengths": direct_len == up_len,
        "mean_plan_length": float(np.mean(direct_len)),
    }
    path = write_result("planning", result, args.out)
    print(f"{'engine':>34} {'mean ms':>8} {'p95 ms':>8}")
    baseline = "Fast Downward through UP (baseline)"
    print(f"{baseline:>34} {np.mean(through_up):>8.1f} {np.percentile(through_up, 95):>8.1f}")
    print(f"{'Fast Downward called directly':>34} {np.mean(direct):>8.1f} {np.percentile(direct, 95):>8.1f}")
    print(f"speed-up {result['speedup']:.2f}x; same plan lengths: {result['same_plan_lengths']}")
    print(f"wrote {path}")
    return 0
