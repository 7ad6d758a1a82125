"""The run's Rerun recording: a few synthetic batches and events written, read back from the file."""

from __future__ import annotations

import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

from vigil.cli import main
from vigil.hal.geometry import Pose
from vigil.hal.types import Frame, Intrinsics
from vigil.monitor.events import EventLog
from vigil.monitor.recording import RunRecorder
from vigil.perception.detection import Detection
from vigil.perception.localisation import ObjectGeometry
from vigil.perception.pipeline import PerceivedObject

pytestmark = pytest.mark.fast

WIDTH, HEIGHT = 64, 48


def _batch(step: int) -> tuple[Frame, list[PerceivedObject]]:
    """A frame 2 m from a wall with a cup's box and mask in it."""
    rgb = np.full((HEIGHT, WIDTH, 3), 40 + step, dtype=np.uint8)
    frame = Frame(rgb, np.full((HEIGHT, WIDTH), 2.0, dtype=np.float32),
                  Intrinsics.from_fovy(WIDTH, HEIGHT, 0.8), float(step), Pose())
    mask = np.zeros((HEIGHT, WIDTH), dtype=bool)
    mask[10:20, 30:40] = True
    cup = ObjectGeometry(np.array([0.1, -0.2, 2.0]), np.array([0.05, -0.3, 1.95]),
                         np.array([0.15, -0.1, 2.05]))
    detection = Detection("cup", 0.87, (30, 10, 40, 20))
    return frame, [PerceivedObject("cup_0", "cup", 0.87, detection, 9, mask, cup)]


def _read(path: Path) -> dict[str, dict[str, list]]:
    """Every entity's logged columns (timestamps left out), rows in logging order."""
    import pyarrow as pa
    from rerun.chunk import RrdReader

    columns: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    for chunk in RrdReader(path).stream().to_chunks():
        batch = chunk.to_record_batch()
        for field in batch.schema:
            if not pa.types.is_timestamp(field.type):
                columns[chunk.entity_path][field.name] += batch.column(field.name).to_pylist()
    return columns


def test_a_recording_holds_the_batches_poses_and_events(tmp_path):
    pytest.importorskip("rerun")
    path = tmp_path / "run.rrd"
    with RunRecorder(path) as recorder:
        log = EventLog(listeners=[recorder.event])
        log.emit("plan", subgoal=0, attempt=0, template="grasp_from_surface", goal=[], state=[],
                 actions=[["approach", "robot_0", "table_0"], ["grasp", "robot_0", "cup_0", "table_0"]],
                 planning_ms=12.5)
        for step in range(3):
            frame, objects = _batch(step)
            memory = {"cup_0": objects[0].geometry}
            recorder.view(frame, objects, memory, Pose.from_xyz_rpy((step * 0.5, 0.0, 0.0)),
                          Pose.from_xyz_rpy((step * 0.5 + 0.1, 0.0, 0.0)))
        log.emit("failure", action=["grasp", "robot_0", "cup_0", "table_0"], phase="end", item="cup_0",
                 expected=[("holding", "robot_0", "cup_0")], perceived=[("on", "cup_0", "table_0")])
    data = _read(path)
    assert len(data["/world/camera/rgb"]["Image:buffer"]) == 3
    assert len(data["/world/camera/depth"]["DepthImage:buffer"]) == 3
    assert len(data["/world/camera/masks"]["SegmentationImage:buffer"]) == 3
    assert data["/world/camera/detections"]["Boxes2D:labels"][0] == ["cup_0 (cup 0.87)"]
    points = np.array(data["/world/seen/cup_0"]["Points3D:positions"][-1])
    assert len(points) == 100 and np.allclose(points[:, 2], 2.0)  # the mask's pixels at their depth
    assert data["/world/memory"]["Boxes3D:labels"][-1] == ["cup_0"]
    assert np.allclose(data["/world/robot/estimated"]["Transform3D:translation"][-1], [1.0, 0.0, 0.0])
    assert np.allclose(data["/world/robot/true"]["Transform3D:translation"][-1], [1.1, 0.0, 0.0])
    assert data["/plan"]["TextLog:text"] == [[
        "plan for sub-goal 0 (attempt 0, grasp_from_surface, 12.5 ms): "
        "approach robot_0 table_0; grasp robot_0 cup_0 table_0"]]
    assert data["/events"]["TextLog:text"] == [[
        "failure: action (grasp robot_0 cup_0 table_0), phase end, item cup_0, "
        "expected [(holding robot_0 cup_0)]"]]
    assert data["/events"]["TextLog:level"] == [["WARN"]]
    assert data["/world/robot/true"]["step"] == [1, 2, 3]  # after the plan, before the failure


def test_without_rerun_the_run_stops_at_once_naming_the_extra(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "rerun", None)  # as if rerun-sdk were not installed
    with pytest.raises(SystemExit, match=r"pip install 'vigil\[rerun\]'"):
        main(["run-task", "--out", str(tmp_path), "--rerun", str(tmp_path / "run.rrd")])
    assert not (tmp_path / "events.jsonl").exists()
