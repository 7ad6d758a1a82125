"""The disturb benchmark's detection delay and summary, from event logs."""

from __future__ import annotations

import pytest

from vigil.benchmarks.disturb import detection_delay, summarise

pytestmark = pytest.mark.fast


LID = [["lid_open", "toolbox_0"]]


def _events(*names):
    made = {"fault": {"event": "fault", "fault": "disturb", "what": "lid_shut"},
            "failure": {"event": "failure", "missing": LID, "lingering": []},
            "other_failure": {"event": "failure", "missing": [["holding", "robot_0", "cup_0"]],
                              "lingering": []},
            "no_plan": {"event": "no_plan", "error": "no plan reaches the goal (inside cup_0 toolbox_0)"}}
    return [made.get(n, {"event": n}) for n in names]


def test_the_delay_counts_the_actions_begun_after_the_disturbed_one_before_it_showed():
    assert detection_delay(_events("action", "fault", "failure", "action")) == 0
    assert detection_delay(_events("action", "fault", "action", "other_failure", "action", "no_plan")) == 2
    assert detection_delay(_events("action", "fault", "action", "other_failure")) is None  # never shown
    assert detection_delay(_events("action", "failure")) is None  # never disturbed


def test_the_summary_reports_delay_per_mode_the_zero_share_and_recovery():
    row = {"disturbed": True, "what": "lid_shut"}
    runs = {"state_sequence": [{**row, "delay": 0, "success": True}, {**row, "delay": 1, "success": True}],
            "step_local": [{**row, "delay": 3, "success": False}, {**row, "delay": None, "success": True}]}
    summary = summarise(runs)
    assert summary["detection_delay_actions"] == {"state_sequence": 0.5, "step_local": 3.0}
    assert summary["delay_zero_fraction"] == 0.5
    assert summary["recovery_rate"] == {"state_sequence": 1.0, "step_local": 0.5}
    assert summary["undetected_runs"] == {"state_sequence": 0, "step_local": 1}
