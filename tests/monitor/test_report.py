"""The run report is one self-contained HTML page: task, sub-goals, plans, verified atoms,
failures and recoveries, frames and mental maps inline."""

from __future__ import annotations

import numpy as np
import pytest

from vigil.monitor.events import EventLog
from vigil.monitor.loop import Failure, MonitorResult
from vigil.monitor.report import write_report
from vigil.monitor.runner import RunRecord
from vigil.monitor.tasks import ROBOT, parse_task

pytestmark = pytest.mark.fast


def test_report_shows_plans_checks_failures_and_images(tmp_path):
    task = parse_task("collect the cup from the table and hand it to the person")
    log = EventLog()
    log.emit("plan", subgoal=0, attempt=0, template="fetch_from_surface",
             actions=[["approach", ROBOT, "table_0"]], planning_ms=12.5)
    log.emit("postcondition_check", action=["approach", ROBOT, "table_0"],
             expected=[("close_to", ROBOT, "table_0")], missing=[("close_to", ROBOT, "table_0")],
             lingering=[])
    log.emit("fault", fault="drop", item="cup_0")
    failure = Failure(("approach", ROBOT, "table_0"), None, "postcondition",
                      frozenset({("close_to", ROBOT, "table_0")}), frozenset(), recovered=True)
    snapshots = [
        {"kind": "view", "rgb": np.zeros((240, 320, 3), np.uint8), "attend": ["cup_0"], "objects": ["cup_0"],
         "forgotten": []},
        {"kind": "search", "object": "cup_0", "found": True, "steps": 7,
         "mental_map": np.zeros((15, 84, 84), np.uint8)},
    ]
    record = RunRecord(task, MonitorResult(True, [failure]), log, 12.0, 3, snapshots)
    page = write_report(tmp_path / "report.html", record).read_text()
    assert "fetch_from_surface" in page and "mismatch" in page and "drop" in page
    assert page.count("data:image/png;base64,") == 1 + 5  # one frame, five mental maps
    assert "search for cup_0" in page and "succeeded" in page and "src=\"http" not in page
