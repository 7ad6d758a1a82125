"""The paper's whole-framework experiment: collect tasks (from the table and from the shelf)
and put-away tasks, seeded runs of each with one fault injected per run, and the statistics
the paper reports: task success, failures per action and object, recovery per action type."""

from __future__ import annotations

import hashlib
import json
import multiprocessing
from collections import Counter, defaultdict
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from vigil.bench import git_commit
from vigil.config import ConfigError, replace
from vigil.io import write_json_atomic

from .runner import RunConfig, run_task, summary

COLLECT = ("spray_bottle", "screwdriver", "hammer", "cup")
PUT_AWAY = ("screwdriver", "hammer", "spanner")
COLLECT_FAULTS = ("drop", "grasp_miss", "displace", "person_moves", "detector_miss")
PUT_AWAY_FAULTS = ("drop", "grasp_miss", "displace", "detector_miss")


@dataclass(frozen=True)
class Trial:
    task: str
    index: int  # run number within the task
    seed: int  # first layout seed tried
    fault: str

    @property
    def key(self) -> str:
        return f"{self.task}#{self.index}"

    @property
    def slug(self) -> str:
        words = self.task.replace(" and hand it to the person", "").replace(" in the toolbox", "")
        return "_".join(w for w in words.split() if w != "the") + f"_{self.index:03d}"


def protocol_tasks() -> list[tuple[str, tuple[str, ...]]]:
    """Every task of the protocol in words, with the faults its runs cycle through."""
    tasks = [(f"collect the {o.replace('_', ' ')} from the {s} and hand it to the person", COLLECT_FAULTS)
             for o in COLLECT for s in ("table", "shelf")]
    return tasks + [(f"put away the {o} in the toolbox", PUT_AWAY_FAULTS) for o in PUT_AWAY]


def trials(runs: int) -> list[Trial]:
    """`runs` seeded trials of each task, run number by run number across the tasks: an
    experiment stopped part-way has run every task about as often."""
    return [Trial(text, k, 1000 * j + 7 * k, faults[k % len(faults)])
            for k in range(runs) for j, (text, faults) in enumerate(protocol_tasks())]


def trial_config(base: RunConfig, trial: Trial) -> RunConfig:
    """The run of `trial`: its layout seed and its fault (a put-away's toolbox starts shut)."""
    return replace(base, {"seed": trial.seed, "faults.inject": [trial.fault]})


def run_trial(base: RunConfig, trial: Trial, events_dir: Path | None = None) -> dict[str, Any]:
    """One run's summary (its event log under `events_dir`); a run that crashes counts as
    failed, with its error kept."""
    events = events_dir / f"{trial.slug}.jsonl" if events_dir else None
    try:
        row = summary(run_task(trial.task, trial_config(base, trial), events))
    except Exception as exc:
        row = {"success": False, "reason": f"{type(exc).__name__}: {exc}", "failures": [], "planning_ms": [],
               "duration_s": 0.0, "faults": [trial.fault], "crashed": True}
    return {**row, "key": trial.key, "text": trial.task, "fault": trial.fault}


def _run_trial_args(args: tuple[RunConfig, Trial, Path]) -> dict[str, Any]:
    return run_trial(*args)


def rerun_selection(rows: list[dict[str, Any]], runs: int, control_every: int) -> list[Trial]:
    """The protocol trials that failed in `rows`, then every `control_every`-th one that
    passed: a control, where what a change breaks shows."""
    by_key = {r["key"]: r for r in rows}
    done = [t for t in trials(runs) if t.key in by_key]
    failed = [t for t in done if not by_key[t.key]["success"]]
    passed = [t for t in done if by_key[t.key]["success"]]
    return failed + passed[::control_every]


def compare_rerun(before: list[dict[str, Any]], after: list[dict[str, Any]]) -> dict[str, Any]:
    """The rerun trials' statistics beside the same trials' earlier rows, and which trials
    changed outcome."""
    old = {r["key"]: r for r in before}
    earlier = [old[r["key"]] for r in after]
    outcome = {r["key"]: (bool(old[r["key"]]["success"]), bool(r["success"])) for r in after}
    return {
        "before": statistics(earlier),
        "after": statistics(after),
        "failed_before": sum(not was for was, _ in outcome.values()),
        "control_runs": sum(was for was, _ in outcome.values()),
        "fixed": sorted(k for k, (was, now) in outcome.items() if now and not was),
        "broken": sorted(k for k, (was, now) in outcome.items() if was and not now),
        "still_failing": sorted(k for k, (was, now) in outcome.items() if not (was or now)),
    }


def run_protocol(base: RunConfig, selected: list[Trial], results_path: Path, workers: int = 1,
                 progress: Callable[[dict], None] | None = None) -> list[dict[str, Any]]:
    """Run every trial of `selected` not yet in `results_path` (a JSON list, rewritten
    atomically after each run, so a killed experiment resumes where it stopped) on `workers`
    processes; returns all run summaries, each new one stamped with the commit it ran on (a
    resumed experiment may mix versions, not run configs). Each run's event log goes to a
    folder beside `results_path`."""
    done = json.loads(results_path.read_text()) if results_path.is_file() else []
    config = config_digest(base)
    others = sorted({r["config"] for r in done if r.get("config", config) != config})
    if others:
        listed = ", ".join(others)
        raise ConfigError(f"{results_path} holds runs of another run config ({listed}; this one is "
                          f"{config}): give the experiment another name, or remove the file to start over")
    commit = git_commit()
    keys = {r["key"] for r in done}
    events_dir = results_path.with_suffix("")
    events_dir.mkdir(parents=True, exist_ok=True)
    if workers > 1:  # a learned detector's torch threads, one per process sharing the cores
        base = replace(base, {"detector_threads": 1})
    pending = [(base, t, events_dir) for t in selected if t.key not in keys]
    for row in _finished(pending, workers):
        done.append({**row, "commit": commit, "config": config})
        write_json_atomic(results_path, done)
        if progress:
            progress(done[-1])
    return done


def config_digest(base: RunConfig) -> str:
    """A short digest of a run config, its detector's thread count left out (it follows the
    workers): what a resumed experiment must share with the runs it continues."""
    settings = asdict(replace(base, {"detector_threads": None}))
    return hashlib.sha1(json.dumps(settings, sort_keys=True, default=str).encode()).hexdigest()[:12]


def _finished(pending: list[tuple[RunConfig, Trial, Path]], workers: int) -> Iterator[dict[str, Any]]:
    """The summaries of the pending trials, as they finish, on `workers` processes."""
    if workers == 1:
        yield from map(_run_trial_args, pending)
        return
    context = multiprocessing.get_context("spawn")  # SAPIEN's renderer does not survive fork
    with context.Pool(workers) as pool:
        yield from pool.imap_unordered(_run_trial_args, pending)


def statistics(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Task success (by ground truth where judged) beside the monitor's belief, the runs where
    the two disagree, failures per action and object, recovery rate per action type, who found
    the searched objects, timing."""
    failures: dict[str, Counter] = defaultdict(Counter)
    recovered: dict[str, list[bool]] = defaultdict(list)
    for row in rows:
        for f in row["failures"]:
            failures[f["action"]][f["object"] or "-"] += 1
            recovered[f["action"]].append(bool(f["recovered"]))
    per_task: dict[str, list[bool]] = defaultdict(list)
    per_fault: dict[str, list[bool]] = defaultdict(list)
    for row in rows:
        per_task[row["text"]].append(bool(row["success"]))
        per_fault[row["fault"]].append(bool(row["success"]))
    planning = [ms for row in rows for ms in row["planning_ms"]]
    subgoals = sum(2 if row["text"].startswith("collect") else 3 for row in rows)
    return {
        "runs": len(rows),
        "task_success_rate": float(np.mean([r["success"] for r in rows])) if rows else 0.0,
        "believed_success_rate": float(np.mean([r.get("believed_success", r["success"]) for r in rows]))
        if rows else 0.0,
        "judged_runs": sum(r.get("true_success") is not None for r in rows),
        "disagreements": disagreements(rows),
        "search_found_by_policy": found_by_policy(rows),
        "success_by_task": {t: float(np.mean(v)) for t, v in per_task.items()},
        "success_by_fault": {t: float(np.mean(v)) for t, v in per_fault.items()},
        "recovery_rate": {a: float(np.mean(v)) for a, v in sorted(recovered.items())},
        "failures": {a: dict(c) for a, c in sorted(failures.items())},
        "planning_ms_per_plan": float(np.mean(planning)) if planning else 0.0,
        "planning_ms_per_subgoal": float(np.sum(planning) / subgoals) if subgoals else 0.0,
        "mean_duration_s": float(np.mean([r["duration_s"] for r in rows])) if rows else 0.0,
        "crashed_runs": sum(bool(r.get("crashed")) for r in rows),
        "runs_by_commit": dict(Counter(r.get("commit", "unrecorded") for r in rows)),
    }


def disagreements(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The runs whose ground-truth outcome is not what the monitor believed, with where the item
    really was and the monitor's reason."""
    return [{"key": r["key"], "believed": r["believed_success"], "true": r["true_success"],
             "item_is": r.get("item_is"), "monitor_reason": r["reason"]}
            for r in rows if r.get("true_success") is not None and r["true_success"] != r["believed_success"]]


def found_by_policy(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Of the searches that found their object, the share the trained policy found within its
    budget (the rest the fallback sweep found)."""
    # rows from before searches were recorded one by one hold only their count
    searches = [s for r in rows if isinstance(r.get("searches"), list) for s in r["searches"]]
    found = [s for s in searches if s["found"]]
    by_policy = sum(s["by"] == "trained" for s in found)
    return {"searches": len(searches), "found": len(found), "found_by_policy": by_policy,
            "share": by_policy / len(found) if found else None}


def plot(stats: dict[str, Any], path: Path) -> Path:
    """Success per task, failures per action, recovery per action type: one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(16, 5))
    tasks = stats["success_by_task"]
    axes[0].barh([t.replace(" and hand it to the person", "") for t in tasks], list(tasks.values()))
    axes[0].set_xlim(0, 1)
    axes[0].set_title("task success rate")
    actions = stats["failures"]
    axes[1].bar(list(actions), [sum(c.values()) for c in actions.values()])
    axes[1].set_title("failures per action")
    axes[1].tick_params(axis="x", rotation=45)
    rates = stats["recovery_rate"]
    axes[2].bar(list(rates), list(rates.values()))
    axes[2].set_ylim(0, 1)
    axes[2].set_title("recovery rate per action type")
    axes[2].tick_params(axis="x", rotation=45)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
