"""The main job for real, in simulation: the spray bottle slips from the gripper on the way to
the person; perception notices, the visual search finds it and the monitor re-plans."""

from __future__ import annotations

import json

import pytest

from vigil.cli import main


def test_main_job_recovers_from_the_drop_and_writes_its_report(tmp_path, capsys):
    assert main(["run-task", "--out", str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["success"] and summary["faults"] == ["drop"]
    detected = [f for f in summary["failures"] if f["object"] == "spray_bottle_0"]
    assert detected and all(f["recovered"] for f in summary["failures"])
    events = [json.loads(line) for line in (tmp_path / "events.jsonl").read_text().splitlines()]
    kinds = [e["event"] for e in events]
    dropped = kinds.index("fault")
    noticed = [e for e in events[dropped:] if e["event"] == "failure" and e["item"] == "spray_bottle_0"]
    assert noticed and kinds[-1] == "done"  # the monitor saw the bottle was gone, and finished
    assert any(e["event"] == "search" and e["reason"] == "recovery" for e in events)
    page = (tmp_path / "report.html").read_text()
    assert "spray_bottle_0" in page and "data:image/png;base64," in page
    assert "succeeded" in capsys.readouterr().out


def test_unknown_tasks_and_objects_are_refused_clearly(tmp_path):
    with pytest.raises(SystemExit, match="known tasks: collect <object>"):
        main(["run-task", "fetch me a coffee", "--out", str(tmp_path)])
    with pytest.raises(SystemExit, match="valid objects: spray_bottle"):
        main(["run-task", "collect the teapot from the table and hand it to the person",
              "--out", str(tmp_path)])
