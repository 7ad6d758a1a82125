"""The task experiment's protocol, statistics and resume, without running the simulator."""

from __future__ import annotations

import contextlib
import json

import pytest

from vigil.config import ConfigError
from vigil.monitor import experiment
from vigil.monitor.experiment import COLLECT_FAULTS, PUT_AWAY_FAULTS, protocol_tasks, statistics, trials
from vigil.monitor.runner import RunConfig


def _row(text, success, failures, fault="drop", planning=(40.0, 60.0)):
    return {"key": f"{text}#0", "text": text, "success": success, "fault": fault, "duration_s": 10.0,
            "planning_ms": list(planning), "failures": failures}


def test_protocol_covers_the_papers_tasks_and_cycles_faults():
    tasks = [t for t, _ in protocol_tasks()]
    assert len(tasks) == 11 and sum(t.startswith("collect") for t in tasks) == 8
    runs = trials(35)
    assert len(runs) == 11 * 35 and len({(t.task, t.seed) for t in runs}) == len(runs)
    assert [t.task for t in runs[:11]] == tasks  # every task before any twice
    collect = [t.fault for t in runs if t.task == tasks[0]]
    assert collect[: len(COLLECT_FAULTS)] == list(COLLECT_FAULTS)
    put_away = [t.fault for t in runs if t.task == tasks[-1]]
    assert set(put_away) == set(PUT_AWAY_FAULTS)  # the person does not move in a put-away task


def test_statistics_count_failures_and_recoveries():
    rows = [
        _row("collect the cup from the table and hand it to the person", True,
             [{"action": "grasp_start", "object": "cup_0", "phase": "skill", "recovered": True}]),
        _row("collect the cup from the table and hand it to the person", False,
             [{"action": "grasp_start", "object": "cup_0", "phase": "skill", "recovered": False},
              {"action": "hand_over_start", "object": "cup_0", "phase": "precondition", "recovered": False}]),
        _row("put away the hammer in the toolbox", True, []),
    ]
    stats = statistics(rows)
    assert stats["runs"] == 3 and abs(stats["task_success_rate"] - 2 / 3) < 1e-9
    assert stats["failures"] == {"grasp_start": {"cup_0": 2}, "hand_over_start": {"cup_0": 1}}
    assert stats["recovery_rate"] == {"grasp_start": 0.5, "hand_over_start": 0.0}
    assert stats["planning_ms_per_subgoal"] == (6 * 50.0) / (2 + 2 + 3)


def test_a_killed_experiment_resumes_where_it_stopped(tmp_path, monkeypatch):
    calls, killed = [], []

    def fake_trial(base, trial, events_dir):
        calls.append(trial.key)
        if len(calls) == 3 and not killed:
            killed.append(trial.key)
            raise RuntimeError("killed")  # the process dies during the third run
        return _row(trial.task, True, []) | {"key": trial.key, "fault": trial.fault}

    monkeypatch.setattr(experiment, "run_trial", fake_trial)
    monkeypatch.setattr(experiment, "git_commit", lambda: "aaa1111")
    path = tmp_path / "runs.json"
    with contextlib.suppress(RuntimeError):
        experiment.run_protocol(RunConfig(), trials(1), path)
    assert len(json.loads(path.read_text())) == 2
    calls.clear()
    monkeypatch.setattr(experiment, "git_commit", lambda: "bbb2222+changes")  # resumed on other code
    rows = experiment.run_protocol(RunConfig(), trials(1), path)
    assert len(rows) == 11 and len(calls) == 9 and len({r["key"] for r in rows}) == 11
    assert statistics(rows)["runs_by_commit"] == {"aaa1111": 2, "bbb2222+changes": 9}
    assert experiment.run_protocol(RunConfig(detector_threads=4), trials(1), path) == rows  # same config
    calls.clear()
    with pytest.raises(ConfigError, match="runs.json holds runs of another run config.*another name"):
        experiment.run_protocol(RunConfig(search_steps=10), trials(1), path)
    assert calls == []


def test_a_rerun_takes_the_failed_trials_and_a_control_and_tells_what_changed():
    runs = trials(1)
    before = [{**_row(t.task, t.index != 0 and k % 3 != 0, []), "key": t.key, "fault": t.fault}
              for k, t in enumerate(runs)]
    failed = [t.key for t, row in zip(runs, before, strict=True) if not row["success"]]
    selected = experiment.rerun_selection(before, 1, 4)
    assert [t.key for t in selected[: len(failed)]] == failed
    passed = [t.key for t, row in zip(runs, before, strict=True) if row["success"]]
    assert [t.key for t in selected[len(failed):]] == passed[::4]
    chosen = {t.key for t in selected}
    after = [{**row, "success": not row["success"]} for row in before if row["key"] in chosen]
    result = experiment.compare_rerun(before, after)
    assert result["fixed"] == sorted(failed) and result["broken"] == sorted(passed[::4])
    assert result["failed_before"] == len(failed) and result["control_runs"] == len(passed[::4])
    assert result["before"]["task_success_rate"] == len(passed[::4]) / len(selected)


def test_part_of_the_protocol_runs_only_into_its_own_results_folder():
    import argparse

    from vigil.commands.experiment import _only, run
    from vigil.config import ConfigError

    kept = _only(trials(2), ["put away"])
    assert len(kept) == 6 and all(t.task.startswith("put away") for t in kept)
    with pytest.raises(ConfigError, match="matches no task of the protocol: collect the spray bottle"):
        _only(trials(2), ["juggle"])
    args = argparse.Namespace(runs=2, workers=1, only=["put away"], out=None, name="tasks",
                              config="tasks/default", overrides=[])
    with pytest.raises(ConfigError, match="give --out or --name"):
        run(args)


def test_ground_truth_is_the_headline_and_every_disagreement_is_listed():
    text = "put away the hammer in the toolbox"
    believed_wrongly = {**_row(text, False, []), "key": f"{text}#1", "believed_success": True,
                        "true_success": False, "item_is": "on floor_0", "reason": "done",
                        "searches": [{"object": "hammer_0", "found": True, "by": "sweep", "steps": 61}]}
    agreed = {**_row(text, True, []), "believed_success": True, "true_success": True, "reason": "done",
              "searches": [{"object": "hammer_0", "found": True, "by": "trained", "steps": 7},
                           {"object": "toolbox_0", "found": True, "by": "trained", "steps": 3},
                           {"object": "hammer_0", "found": False, "by": "sweep", "steps": 80}]}
    stats = statistics([believed_wrongly, agreed])
    assert stats["task_success_rate"] == 0.5 and stats["believed_success_rate"] == 1.0
    assert stats["disagreements"] == [{"key": f"{text}#1", "believed": True, "true": False,
                                       "item_is": "on floor_0", "monitor_reason": "done"}]
    assert stats["search_found_by_policy"] == {"searches": 4, "found": 3, "found_by_policy": 2,
                                               "share": 2 / 3}
