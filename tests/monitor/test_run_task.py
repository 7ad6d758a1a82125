"""The main job for real, in simulation: the spray bottle slips from the gripper on the way to
the person; the base stops, a look at the floor where it slipped finds it and the monitor re-plans."""

from __future__ import annotations

import json

import pytest

from vigil.cli import main


def test_main_job_recovers_from_the_drop_and_writes_its_report(tmp_path, capsys):
    assert main(["run-task", "--out", str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["success"] and summary["faults"] == ["drop"]
    assert summary["true_success"] and summary["believed_success"]
    assert summary["item_is"] == "held by person_0"
    assert summary["base_position_error_m"]["max"] < 0.01  # no drift here: the odometry is the truth
    assert summary["failures"] and all(f["recovered"] for f in summary["failures"])
    events = [json.loads(line) for line in (tmp_path / "events.jsonl").read_text().splitlines()]
    kinds = [e["event"] for e in events]
    dropped = kinds.index("fault")
    # the base stopped when the hand lost the bottle, and the first look, at the floor there, finds it
    [failure] = summary["failures"]
    assert failure["phase"] == "skill" and failure["action"] == "approach"
    stopped = events[dropped + 1]
    assert stopped["event"] == "skill_error" and "lost what it carried" in stopped["error"]
    first = next(e for e in events[dropped:] if e["event"] == "search" and e["object"] == "spray_bottle_0")
    assert first["reason"].endswith("where it slipped") and first["found"]
    assert kinds[-2:] == ["done", "judged"]
    page = (tmp_path / "report.html").read_text()
    assert "spray_bottle_0" in page and "data:image/png;base64," in page and "Where the robot went" in page
    assert "succeeded" in capsys.readouterr().out


def test_unknown_tasks_and_objects_are_refused_clearly(tmp_path):
    with pytest.raises(SystemExit, match="known tasks: collect <object>"):
        main(["run-task", "fetch me a coffee", "--out", str(tmp_path)])
    with pytest.raises(SystemExit, match="valid objects: cup, spray_bottle"):
        main(["run-task", "collect the teapot from the table and hand it to the person",
              "--out", str(tmp_path)])
