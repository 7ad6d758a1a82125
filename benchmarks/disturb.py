"""The `disturb` fault under both monitoring modes: during one action, what a later step needs
changes (the lid falls shut as the robot moves off to fetch the tool, the person walks away as
the item is brought); the same seeded trials run with state-sequence monitoring and with
step-local checks. Reports the detection delay in actions (actions begun after the disturbed
one before a failure naming what was disturbed, the toolbox or the person, or a sub-goal left
with no plan naming it, showed it) and the recovery rate (disturbed runs that still succeed,
by ground truth).
`vigil bench disturb --runs 6 --workers 2`; per-run rows and event logs go under
outputs/experiments/disturb/."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from vigil.bench import RESULTS_DIR, write_result

MODES = ("state_sequence", "step_local")
TASKS = (  # the lid: a put-away's; the person: a collect's
    "put away the hammer in the toolbox",
    "collect the cup from the table and hand it to the person",
    "put away the screwdriver in the toolbox",
    "collect the hammer from the shelf and hand it to the person",
    "put away the spanner in the toolbox",
    "collect the spray bottle from the table and hand it to the person",
)
RUNS_DIR = Path("outputs/experiments/disturb")
DISTURBED = {"lid_shut": "toolbox_0", "person_leaves": "person_0"}  # what each disturbance changes


def _names(event: dict[str, Any], name: str) -> bool:
    """The failure's missing or lingering atoms, or the no-plan error, name `name`."""
    if event["event"] == "no_plan":
        return name in event.get("error", "")
    return any(name in atom for atom in event.get("missing", []) + event.get("lingering", []))


def detection_delay(events: list[dict[str, Any]]) -> int | None:
    """Actions begun after the disturbed one before a failure, or a sub-goal with no plan,
    named what was disturbed; None when the run had no disturbance or nothing showed it."""
    kept = [e for e in events if e["event"] in ("action", "fault", "failure", "no_plan")]
    fault = next((i for i, e in enumerate(kept) if e["event"] == "fault" and e["fault"] == "disturb"), None)
    if fault is None:
        return None
    name = DISTURBED[kept[fault]["what"]]
    caught = next((i for i, e in enumerate(kept)
                   if i > fault and e["event"] in ("failure", "no_plan") and _names(e, name)), None)
    return None if caught is None else sum(e["event"] == "action" for e in kept[fault + 1:caught])


def summarise(runs: dict[str, list[dict[str, Any]]]) -> dict[str, Any]:
    """Per mode: mean detection delay over the disturbed runs where it was shown, the share shown
    at once, and recovery; `runs` maps a mode to its rows, each with `delay` and `disturbed`."""
    def mean(values: list[float]) -> float | None:
        return float(np.mean(values)) if values else None

    delays = {m: [r["delay"] for r in rows if r["delay"] is not None] for m, rows in runs.items()}
    disturbed = {m: [r for r in rows if r["disturbed"]] for m, rows in runs.items()}
    return {
        "runs": {m: len(rows) for m, rows in runs.items()},
        "disturbed_runs": {m: len(rows) for m, rows in disturbed.items()},
        "undetected_runs": {m: sum(r["delay"] is None for r in rows) for m, rows in disturbed.items()},
        "detection_delay_actions": {m: mean(d) for m, d in delays.items()},
        "delay_zero_fraction": mean([d == 0 for d in delays.get("state_sequence", [])]),
        "delay_zero_fraction_by_mode": {m: mean([x == 0 for x in d]) for m, d in delays.items()},
        "recovery_rate": {m: mean([bool(r["success"]) for r in rows]) for m, rows in disturbed.items()},
        "by_disturbance": {m: {what: {"runs": len(sel), "mean_delay": mean([r["delay"] for r in sel
                                                                            if r["delay"] is not None]),
                                      "recovered": mean([bool(r["success"]) for r in sel])}
                               for what in sorted({r["what"] for r in rows})
                               for sel in [[r for r in rows if r["what"] == what]]}
                           for m, rows in disturbed.items()},
    }


def run_mode(mode: str, trials: list, config: str, workers: int) -> list[dict[str, Any]]:
    """The trials under `mode` (resumable), each row with its detection delay from its log."""
    from vigil.config import replace
    from vigil.monitor.experiment import run_protocol
    from vigil.monitor.runner import load_run_config

    base = replace(load_run_config(config), {"monitor.monitoring": mode})
    done_file = RUNS_DIR / f"{mode}_runs_{len(trials)}.json"
    done_file.parent.mkdir(parents=True, exist_ok=True)
    rows = run_protocol(base, trials, done_file, workers)
    slugs = {t.key: t.slug for t in trials}
    for row in rows:
        log = done_file.with_suffix("") / f"{slugs[row['key']]}.jsonl"
        events = [json.loads(line) for line in log.read_text().splitlines()] if log.is_file() else []
        faults = [e for e in events if e["event"] == "fault" and e["fault"] == "disturb"]
        row.update(delay=detection_delay(events), disturbed=bool(faults),
                   what=faults[0]["what"] if faults else None)
    return rows


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--runs", type=int, default=6, help="disturbed runs per mode (tasks cycled)")
    parser.add_argument("--config", default="tasks/default", help="run config name or YAML path")
    parser.add_argument("--workers", type=int, default=1, help="runs in parallel, one process each")
    parser.add_argument("--out", type=Path, default=RESULTS_DIR, help="results folder")


def run(args: argparse.Namespace) -> int:
    from vigil.config import ConfigError
    from vigil.monitor.experiment import Trial

    if args.runs < 1 or args.workers < 1:
        raise ConfigError(f"--runs ({args.runs}) and --workers ({args.workers}) must be >= 1")
    trials = [Trial(TASKS[k % len(TASKS)], k, 20000 + 7 * k, "disturb") for k in range(args.runs)]
    runs = {mode: run_mode(mode, trials, args.config, args.workers) for mode in MODES}
    result = {**summarise(runs), "config": args.config, "tasks": sorted({t.task for t in trials}),
              "rows": {m: [{k: r.get(k) for k in ("key", "seed", "success", "delay", "what", "reason")}
                           for r in rows] for m, rows in runs.items()}}
    path = write_result("disturb", result, args.out)
    for mode in MODES:
        print(f"{mode:>15}: delay {result['detection_delay_actions'][mode]} actions, "
              f"recovery {result['recovery_rate'][mode]}, undetected {result['undetected_runs'][mode]}")
    print(f"wrote {path}")
    return 0
