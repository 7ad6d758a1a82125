"""`vigil experiment tasks`: the paper's task experiment in simulation: collect (spray bottle,
screwdriver, hammer, cup; from the table and from the shelf) and put away (screwdriver,
hammer, spanner), seeded runs of each with a fault injected in every run. Writes
benchmarks/results/NAME.json and NAME.png (NAME: --name, default tasks); per-run rows (the
resumable runs file) and event logs go under outputs/experiments/NAME/."""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

from .overrides import add_set_argument, parse_overrides

RERUN_DOC = """`vigil experiment rerun`: after a change, the runs that failed in the last task
experiment (outputs/experiments/NAME/tasks_runs_N.json) and a control sample of those that
passed, on the current code; writes benchmarks/results/NAME_rerun.json with both versions'
statistics on the same trials (per-run rows go to the resumable tasks_rerun_N.json beside the
experiment's)."""
RUNS_DIR = Path("outputs/experiments")


def register(subparsers) -> None:
    parser = subparsers.add_parser("experiment", help="whole-framework experiments", description=__doc__)
    kinds = parser.add_subparsers(dest="experiment", metavar="EXPERIMENT", required=True)
    tasks = kinds.add_parser("tasks", help="the paper's task protocol with faults injected",
                             description=__doc__)
    tasks.add_argument("--runs", type=int, default=35, help="seeded runs per task (the paper: 35)")
    tasks.add_argument("--config", default="tasks/default", help="run config name or YAML path")
    tasks.add_argument("--workers", type=int, default=1, help="runs in parallel, one process each")
    tasks.add_argument("--out", type=Path, default=None, help="results folder (default benchmarks/results)")
    tasks.add_argument("--name", default="tasks",
                       help="results NAME.json and NAME.png; runs under outputs/experiments/NAME/")
    tasks.add_argument("--only", action="append", default=[], metavar="WORDS",
                       help="only the tasks whose text holds WORDS, e.g. 'put away' (repeatable, with --out "
                            "or --name)")
    add_set_argument(tasks)
    tasks.set_defaults(func=run)
    rerun = kinds.add_parser("rerun", help="the protocol's failed runs again, with a control",
                             description=RERUN_DOC)
    rerun.add_argument("--runs", type=int, default=35, help="runs per task of the experiment rerun")
    rerun.add_argument("--control-every", type=int, default=16,
                       help="also rerun every Nth run that passed, as a control")
    rerun.add_argument("--config", default="tasks/default", help="run config name or YAML path")
    rerun.add_argument("--workers", type=int, default=1, help="runs in parallel, one process each")
    rerun.add_argument("--out", type=Path, default=None, help="results folder (default benchmarks/results)")
    rerun.add_argument("--name", default="tasks", help="the experiment rerun (its --name)")
    add_set_argument(rerun)
    rerun.set_defaults(func=run_rerun)


def _progress_bar(total: int, done_file: Path, desc: str):
    """A tqdm bar that starts at the runs already in `done_file`, and its update callback."""
    from tqdm import tqdm

    bar = tqdm(total=total, desc=desc, unit="run")
    bar.update(len(json.loads(done_file.read_text())) if done_file.is_file() else 0)

    def progress(row) -> None:
        bar.update(1)
        bar.set_postfix_str(f"{row['key'][:40]}: {'ok' if row['success'] else 'failed'}")

    return bar, progress


def run(args: argparse.Namespace) -> int:
    from vigil.bench import RESULTS_DIR, write_result
    from vigil.config import ConfigError
    from vigil.monitor.experiment import plot, run_protocol, statistics, trials
    from vigil.monitor.runner import load_run_config

    if args.runs < 1 or args.workers < 1:
        raise ConfigError(f"--runs ({args.runs}) and --workers ({args.workers}) must be >= 1")
    selected = _only(trials(args.runs), args.only)
    if args.only and args.out is None and args.name == "tasks":
        raise ConfigError("--only runs part of the protocol: give --out or --name for its results, so "
                          "that the whole protocol's stay as they are")
    out = args.out or RESULTS_DIR
    out.mkdir(parents=True, exist_ok=True)
    config = load_run_config(args.config, parse_overrides(args.overrides))
    done_file = RUNS_DIR / args.name / f"tasks_runs_{args.runs}.json"
    done_file.parent.mkdir(parents=True, exist_ok=True)
    bar, progress = _progress_bar(len(selected), done_file, "task runs")
    rows = run_protocol(config, selected, done_file, args.workers, progress)
    bar.close()
    stats = statistics(rows)
    write_result(args.name, {**stats, "runs_per_task": args.runs, "config": args.config,
                             "overrides": args.overrides, "perception": _perception(config)}, out)
    plot(stats, out / f"{args.name}.png")
    print(f"{stats['runs']} runs: task success {stats['task_success_rate']:.1%}, "
          f"planning {stats['planning_ms_per_subgoal']:.0f} ms per sub-goal")
    for task, rate in stats["success_by_task"].items():
        print(f"  {rate:6.1%}  {task}")
    for action, rate in stats["recovery_rate"].items():
        print(f"  recovery {rate:6.1%}  {action}")
    return 0


def _perception(config) -> dict:
    """The detector and segmentation a run config perceives with, and its camera noise."""
    from vigil.hal import load_robot_config
    from vigil.perception.pipeline import load_perception_config

    perception = load_perception_config(config.perception)
    robot = load_robot_config(config.robot_config, config.robot_overrides)
    return {"config": config.perception, "detector": perception.detector.backend,
            "segmentation": perception.segmentation.mode,
            "camera_noise": dataclasses.asdict(robot.sim.camera_noise) if robot.backend == "sim" else None}


def _only(selected: list, words: list[str]) -> list:
    """The trials whose task text holds one of `words` (all of them without words)."""
    from vigil.config import ConfigError
    from vigil.monitor.experiment import protocol_tasks

    kept = [t for t in selected if not words or any(w in t.task for w in words)]
    if not kept:
        known = "; ".join(text for text, _ in protocol_tasks())
        raise ConfigError(f"--only {words} matches no task of the protocol: {known}")
    return kept


def run_rerun(args: argparse.Namespace) -> int:
    from vigil.bench import RESULTS_DIR, write_result
    from vigil.config import ConfigError
    from vigil.monitor.experiment import compare_rerun, rerun_selection, run_protocol
    from vigil.monitor.runner import load_run_config

    if args.runs < 1 or args.workers < 1 or args.control_every < 1:
        raise ConfigError(f"--runs ({args.runs}), --workers ({args.workers}) and --control-every "
                          f"({args.control_every}) must be >= 1")
    out = args.out or RESULTS_DIR
    baseline_file = RUNS_DIR / args.name / f"tasks_runs_{args.runs}.json"
    if not baseline_file.is_file():
        raise ConfigError(f"no experiment to rerun: {baseline_file} is missing; run "
                          f"`vigil experiment tasks --runs {args.runs} --name {args.name}` first")
    baseline = json.loads(baseline_file.read_text())
    config = load_run_config(args.config, parse_overrides(args.overrides))
    selected = rerun_selection(baseline, args.runs, args.control_every)
    done_file = baseline_file.with_name(f"tasks_rerun_{args.runs}.json")
    bar, progress = _progress_bar(len(selected), done_file, "reruns")
    rows = run_protocol(config, selected, done_file, args.workers, progress)
    bar.close()
    keys = {t.key for t in selected}
    result = compare_rerun(baseline, [r for r in rows if r["key"] in keys])
    write_result(f"{args.name}_rerun", {**result, "runs_per_task": args.runs,
                                        "control_every": args.control_every, "config": args.config}, out)
    before, after = result["before"], result["after"]
    print(f"{after['runs']} reruns ({result['failed_before']} failed before, {result['control_runs']} "
          f"controls): fixed {len(result['fixed'])}, broken {len(result['broken'])}")
    print(f"  {'measure':24s} {'before':>8s} {'after':>8s}")
    print(f"  {'task success':24s} {before['task_success_rate']:8.1%} {after['task_success_rate']:8.1%}")
    for action in sorted(set(before["recovery_rate"]) | set(after["recovery_rate"])):
        rates = [s["recovery_rate"].get(action) for s in (before, after)]
        cells = " ".join(f"{r:8.1%}" if r is not None else f"{'-':>8s}" for r in rates)
        print(f"  {'recovery ' + action:24s} {cells}")
    return 0
