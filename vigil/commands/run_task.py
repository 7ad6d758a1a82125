"""`vigil run-task`: run one task under the execution monitor, in simulation by default, and
write its event log (JSON lines), its summary (JSON) and its HTML report. The default is the
paper's example: collect the spray bottle from the table and hand it to the person, with the
bottle slipping from the gripper on the way. With `--rerun FILE.rrd` it also writes a Rerun
recording of the run (needs the `rerun` extra)."""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path
from typing import TYPE_CHECKING

from .overrides import add_set_argument, parse_overrides

if TYPE_CHECKING:
    from vigil.monitor.recording import RunRecorder

DEFAULT_OUT = Path("outputs/run-task")
DEFAULT_TASK = "collect the spray bottle from the table and hand it to the person"  # the paper's example


def register(subparsers) -> None:
    parser = subparsers.add_parser("run-task", help="run a task under the execution monitor",
                                   description=__doc__)
    parser.add_argument("task", nargs="?", default=DEFAULT_TASK,
                        help=f"the task in words (default: {DEFAULT_TASK!r})")
    parser.add_argument("--config", default="tasks/main", help="run config name or YAML path")
    parser.add_argument("--seed", type=int, default=None,
                        help="first layout seed to try (default: the config's)")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output folder")
    parser.add_argument("--rerun", type=Path, default=None, metavar="FILE.rrd",
                        help="also write a Rerun recording of the run (open it with `rerun FILE.rrd`)")
    add_set_argument(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from vigil.monitor.recording import RecordingUnavailable, RunRecorder

    try:
        recorder = RunRecorder(args.rerun) if args.rerun else None  # before anything slow: fails at once
    except RecordingUnavailable as exc:
        raise SystemExit(f"vigil run-task: {exc}") from None
    with recorder or contextlib.nullcontext():
        return _run(args, recorder)


def _run(args: argparse.Namespace, recorder: RunRecorder | None) -> int:
    from vigil.io import write_json_atomic
    from vigil.monitor.report import write_report
    from vigil.monitor.runner import load_run_config, run_task, summary
    from vigil.monitor.tasks import TaskError

    overrides = parse_overrides(args.overrides)
    if args.seed is not None:
        overrides["seed"] = args.seed
    config = load_run_config(args.config, overrides)
    args.out.mkdir(parents=True, exist_ok=True)
    try:
        record = run_task(args.task, config, args.out / "events.jsonl", recorder)
    except TaskError as exc:
        raise SystemExit(f"vigil run-task: {exc}") from None
    report = write_report(args.out / "report.html", record)
    row = summary(record)
    write_json_atomic(args.out / "summary.json", row)
    result = record.result
    print(f"task: {args.task}")
    print(f"monitor: {'succeeded' if result.success else 'failed: ' + result.reason} in "
          f"{record.duration_s:.1f} s (layout seed {record.seed}); {len(result.failures)} failure(s), "
          f"{sum(f.recovered for f in result.failures)} recovered")
    if record.truth is not None:
        print(f"ground truth: {'succeeded' if record.truth.success else 'failed'} "
              f"({record.task.item} {record.truth.where})")
    for failure in result.failures:
        print(f"  {failure.phase} failure of {' '.join(failure.action)}: "
              f"{'recovered' if failure.recovered else 'not recovered'}")
    for search in row["searches"]:
        print(f"  search for {search['object']}: {'found' if search['found'] else 'not found'} by "
              f"{search['by']} in {search['steps']} steps")
    print(f"report: {report}")
    if recorder is not None:
        print(f"recording: {recorder.path} (open it with `rerun {recorder.path}`)")
    return 0 if record.success else 1
