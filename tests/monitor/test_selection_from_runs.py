"""The plan selector learned from task runs' event logs, kept as a model file naming its logs."""

from __future__ import annotations

import json

import pytest

from vigil.cli import main
from vigil.monitor.selection import (
    SCRATCH,
    SelectorError,
    examples_from_log,
    load_selector,
    read_log,
    rule_label,
    save_selector,
)
from vigil.monitor.tasks import ROBOT, TOOLBOX

pytestmark = pytest.mark.fast

CUP = "cup_0"
FETCH = [["holding", ROBOT, CUP]]


def _state(lid: bool) -> list[list[str]]:
    lid_open = [["lid_open", TOOLBOX]] if lid else []
    return [["hand_free", ROBOT], ["inside", CUP, TOOLBOX], ["away", ROBOT], *lid_open]


def _run(lid: bool) -> list[dict]:
    """A fetch from the toolbox: from a shut one the template's plan fails and scratch reaches it."""
    template = {"event": "plan", "subgoal": 0, "template": "fetch_from_container", "goal": FETCH,
                "state": _state(lid), "actions": []}
    if lid:
        return [template, {"event": "subgoal_reached", "subgoal": 0}]
    return [template, {"event": "failure", "phase": "precondition"},
            {**template, "template": SCRATCH}, {"event": "subgoal_reached", "subgoal": 0}]


def test_each_reached_subgoal_gives_the_plan_that_reached_it_and_its_state():
    [(label, goal, state)] = examples_from_log(_run(lid=False))
    assert label == SCRATCH and goal == {("holding", ROBOT, CUP)} and ("lid_open", TOOLBOX) not in state
    assert examples_from_log([{"event": "plan", "subgoal": 0, "template": "x", "actions": []}]) == []


def test_learned_from_runs_the_selector_beats_the_rule_and_its_file_names_its_logs(tmp_path):
    for k, lid in enumerate([True, False] * 3):
        (tmp_path / f"run_{k}.jsonl").write_text("".join(json.dumps(e) + "\n" for e in _run(lid)))
    model = tmp_path / "selector.json"
    assert main(["train-selector", str(tmp_path), "--out", str(model)]) == 0
    selector, trained_on = load_selector(model)
    assert sorted(trained_on) == sorted(str(p) for p in tmp_path.glob("run_*.jsonl"))
    cases = [e for lid in (True, False) for e in examples_from_log(_run(lid))]
    assert [selector.label(g, s) for _, g, s in cases] == ["fetch_from_container", SCRATCH]
    assert [rule_label(g, s) for _, g, s in cases] == ["fetch_from_container"] * 2  # the rule cannot tell


def test_cross_validated_over_runs_the_selector_scores_above_the_rule(tmp_path):
    from vigil.benchmarks.plan_selection import learned_from_runs

    for k, lid in enumerate([True, False] * 6):
        (tmp_path / f"run_{k:02d}.jsonl").write_text("".join(json.dumps(e) + "\n" for e in _run(lid)))
    scores = learned_from_runs([tmp_path], folds=3)
    assert scores["runs"] == 12 and scores["held_out_examples"] == 12 and scores["training_runs"] == 8
    assert scores["selector_accuracy"] == 1.0 and scores["rule_baseline_accuracy"] == 0.5


def test_bad_model_files_and_logs_are_named(tmp_path):
    broken = tmp_path / "selector.json"
    broken.write_text("{")
    with pytest.raises(SelectorError, match="selector.json: not a selector model file"):
        load_selector(broken)
    save_selector(broken, examples_from_log(_run(lid=True)), ["one.jsonl"])
    with pytest.raises(SelectorError, match="needs examples of two labels"):
        load_selector(broken)
    log = tmp_path / "events.jsonl"
    log.write_text("not json\n")
    with pytest.raises(SelectorError, match="events.jsonl: not a readable event log"):
        read_log(log)
    assert main(["train-selector", str(tmp_path / "absent"), "--out", str(broken)]) == 2
