"""The run report is one self-contained HTML page: task, sub-goals, plans, verified atoms,
failures and recoveries in words, frames with their detections drawn, the base's path on a map,
and mental maps inline."""

from __future__ import annotations

import base64
import re

import cv2
import numpy as np
import pytest

from vigil.monitor.events import EventLog
from vigil.monitor.loop import Failure, MonitorResult
from vigil.monitor.report import ReportConfig, write_report
from vigil.monitor.runner import RunRecord
from vigil.monitor.tasks import ROBOT, parse_task

pytestmark = pytest.mark.fast


def _view(estimated: tuple[float, float], true: tuple[float, float] | None) -> dict:
    """A perceived batch: a grey 320 x 240 frame with the cup detected at (80, 60)-(160, 140)."""
    mask = np.zeros((240, 320), bool)
    mask[80:120, 100:140] = True
    return {"kind": "view", "rgb": np.full((240, 320, 3), 100, np.uint8), "attend": ["cup_0"],
            "objects": ["cup_0"], "forgotten": [],
            "detections": [{"name": "cup_0", "label": "cup", "score": 0.91, "box": (80.0, 60.0, 160.0, 140.0),
                            "mask": np.packbits(mask)}],
            "estimated": np.array(estimated), "true": None if true is None else np.array(true),
            "memory": {"table_0": (np.array([1.0, -0.5]), np.array([1.8, 0.5]))}}


def _record(snapshots: list[dict], log: EventLog | None = None) -> RunRecord:
    task = parse_task("collect the cup from the table and hand it to the person")
    return RunRecord(task, MonitorResult(True, []), log or EventLog(), 12.0, 3, snapshots)


def _images(page: str) -> list[np.ndarray]:
    """The page's inline PNGs, decoded to RGB."""
    return [cv2.cvtColor(cv2.imdecode(np.frombuffer(base64.b64decode(data), np.uint8), cv2.IMREAD_COLOR),
                         cv2.COLOR_BGR2RGB)
            for data in re.findall(r'src="data:image/png;base64,([^"]+)"', page)]


def test_report_shows_plans_checks_failures_and_images(tmp_path):
    log = EventLog()
    log.emit("plan", subgoal=0, attempt=0, template="fetch_from_surface",
             actions=[["approach", ROBOT, "table_0"]], planning_ms=12.5)
    log.emit("postcondition_check", action=["approach", ROBOT, "table_0"],
             expected=[("close_to", ROBOT, "table_0")], missing=[("close_to", ROBOT, "table_0")],
             lingering=[])
    log.emit("fault", fault="drop", item="cup_0", offset={"x": 0.1, "y": 0.2})
    log.emit("failure", action=["approach", ROBOT, "table_0"], after=0, phase="prediction", item=None,
             expected=[("close_to", ROBOT, "table_0")], missing=[], lingering=[], perceived=[])
    log.emit("search", object="cup_0", reason="not seen", found=True)
    log.emit("done", failures=1)
    failure = Failure(("approach", ROBOT, "table_0"), None, "postcondition",
                      frozenset({("close_to", ROBOT, "table_0")}), frozenset(), recovered=True)
    snapshots = [_view((0.0, 0.0), (0.0, 0.0)),
                 {"kind": "search", "object": "cup_0", "found": True, "steps": 7,
                  "mental_map": np.zeros((15, 84, 84), np.uint8)}]
    record = RunRecord(_record([]).task, MonitorResult(True, [failure]), log, 12.0, 3, snapshots)
    page = write_report(tmp_path / "report.html", record).read_text()
    assert "fetch_from_surface" in page and "mismatch" in page and "drop" in page
    assert page.count("data:image/png;base64,") == 1 + 1 + 5  # the map, one frame, five mental maps
    assert "search for cup_0" in page and "succeeded" in page and "src=\"http" not in page
    rows = re.findall(r"<tr[^>]*>.*?</tr>", page, re.S)
    assert not any("{'" in row or "&#x27;" in row for row in rows)  # no dict or list repr
    assert "fault: fault drop, item cup_0, offset x 0.1; y 0.2" in page
    assert f"failure: action (approach {ROBOT} table_0), after 0, phase prediction" in page
    assert "search: object cup_0, reason not seen, found True" in page and "done: failures 1" in page


def test_frames_show_detection_boxes_labels_and_tinted_masks(tmp_path):
    config = ReportConfig()
    page = write_report(tmp_path / "report.html", _record([_view((0.0, 0.0), None)]), config).read_text()
    frame = _images(page)[1]  # after the map
    assert frame.shape == (180, config.frame_width, 3)  # at 3/4 scale: the box at (60, 45)-(120, 105)
    colour = np.array(config.box_colour)
    for y, x in ((75, 60), (75, 120), (45, 90), (105, 90)):  # the middle of each side of the outline
        assert (frame[y, x] == colour).all()
    tint = np.round(100 * (1 - config.mask_alpha) + colour * config.mask_alpha)
    assert np.abs(frame[75, 90].astype(int) - tint).max() <= 1  # inside the mask (rows 60-90, columns 75-105)
    assert (frame[95, 70] == 100).all()  # inside the box, outside the mask: untouched
    assert (frame[5, 5] == 100).all()
    label = frame[20:45, 60:160]
    assert (np.abs(label.astype(int) - colour).max(axis=2) < 60).sum() > 20  # "cup_0 cup 0.91" drawn


def _path_pixels(image: np.ndarray, colour: tuple[int, int, int]) -> np.ndarray:
    """The (row, column) of every pixel of `colour` in the map, legend rows left out."""
    rows, cols = np.nonzero((image == np.array(colour)).all(axis=2))
    keep = cols > 40  # the legend's swatches sit at columns 6-26
    return np.stack([rows[keep], cols[keep]], axis=1)


def test_map_draws_the_estimated_and_true_path_apart_when_odometry_drifts(tmp_path):
    config = ReportConfig()
    drifting = [_view((0.1 * i, 0.0), (0.1 * i, 0.05 * i)) for i in range(10)]
    page = write_report(tmp_path / "drift.html", _record(drifting), config).read_text()
    assert "Where the robot went" in page
    image = _images(page)[0]
    assert max(image.shape[:2]) >= config.map_size
    estimated, true = (_path_pixels(image, c) for c in (config.estimated_colour, config.true_colour))
    assert len(estimated) > 50 and len(true) > 50
    assert estimated[:, 0].std() < 3 < true[:, 0].std()  # the true path climbs, the estimate stays level
    assert true[:, 0].mean() < estimated[:, 0].mean() - 20  # above it on the map (y up)
    assert (image == np.array(config.memory_colour)).all(axis=2).sum() > 50  # the table's extent

    exact = [_view((0.1 * i, 0.0), (0.1 * i, 0.0)) for i in range(10)]
    image = _images(write_report(tmp_path / "exact.html", _record(exact), config).read_text())[0]
    estimated, true = (_path_pixels(image, c) for c in (config.estimated_colour, config.true_colour))
    assert len(estimated) > 50 and len(true) > 50  # the true path edges the estimate, both in view
    assert abs(true[:, 0].mean() - estimated[:, 0].mean()) < 1.5
