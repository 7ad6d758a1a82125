"""`vigil experiment tasks`: the paper's task experiment in simulation: collect (spray bottle,
screwdriver, hammer, cup; from the table and from the shelf) and put away (screwdriver,
hammer, spanner), seeded runs of each with a fault injected in every run. Writes
benchmarks/results/tasks.json and tasks.png; per-run rows go to a resumable runs file."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from .overrides import add_set_argument, parse_overrides


def register(subparsers) -> None:
    parser = subparsers.add_parser("experiment", help="whole-framework experiments", description=__doc__)
    kinds = parser.add_subparsers(dest="experiment", metavar="EXPERIMENT", required=True)
    tasks = kinds.add_parser("tasks", help="the paper's task protocol with faults injected",
                             description=__doc__)
    tasks.add_argument("--runs", type=int, default=35, help="seeded runs per task (the paper: 35)")
    tasks.add_argument("--config", default="tasks/default", help="run config name or YAML path")
    tasks.add_argument("--workers", type=int, default=1, help="runs in parallel, one process each")
    tasks.add_argument("--out", type=Path, default=None, help="results folder (default benchmarks/results)")
    add_set_argument(tasks)
    tasks.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from vigil.bench import RESULTS_DIR, write_result
    from vigil.config import ConfigError
    from vigil.monitor.experiment import plot, protocol_tasks, run_protocol, statistics
    from vigil.monitor.runner import load_run_config

    if args.runs < 1 or args.workers < 1:
        raise ConfigError(f"--runs ({args.runs}) and --workers ({args.workers}) must be >= 1")
    out = args.out or RESULTS_DIR
    out.mkdir(parents=True, exist_ok=True)
    config = load_run_config(args.config, parse_overrides(args.overrides))
    bar = tqdm(total=args.runs * len(protocol_tasks()), desc="task runs", unit="run")

    def progress(row) -> None:
        bar.update(1)
        bar.set_postfix_str(f"{row['key'][:40]}: {'ok' if row['success'] else 'failed'}")

    done_file = out / f"tasks_runs_{args.runs}.json"
    bar.update(len(json.loads(done_file.read_text())) if done_file.is_file() else 0)
    rows = run_protocol(config, args.runs, done_file, args.workers, progress)
    bar.close()
    stats = statistics(rows)
    write_result("tasks", {**stats, "runs_per_task": args.runs, "config": args.config}, out)
    plot(stats, out / "tasks.png")
    print(f"{stats['runs']} runs: task success {stats['task_success_rate']:.1%}, "
          f"planning {stats['planning_ms_per_subgoal']:.0f} ms per sub-goal")
    for task, rate in stats["success_by_task"].items():
        print(f"  {rate:6.1%}  {task}")
    for action, rate in stats["recovery_rate"].items():
        print(f"  recovery {rate:6.1%}  {action}")
    return 0
