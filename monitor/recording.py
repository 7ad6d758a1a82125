"""A Rerun recording of a task run (`vigil run-task --rerun FILE.rrd`, opened with `rerun FILE.rrd`).

On one timeline (`step`, and the wall clock as `time`): every perceived batch, its last frame's
colour and depth, the camera's pose and intrinsics, the detections (box, class, score) and their
masks, each localised object's points and extent, the world model's remembered extents, the
robot's estimated and (in simulation) true base pose; the plans and every other monitor event
as text logs. rerun-sdk is an optional extra (`pip install 'vigil[rerun]'`), imported here only.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .events import describe

if TYPE_CHECKING:  # the command checks for rerun-sdk before anything slow is imported
    from vigil.hal import Robot
    from vigil.hal.geometry import Pose
    from vigil.hal.types import Frame
    from vigil.perception.localisation import ObjectGeometry
    from vigil.perception.pipeline import PerceivedObject

INSTALL_HINT = "pip install 'vigil[rerun]'"
WARNINGS = ("fault", "failure", "skill_error", "give_up", "no_plan", "template_failed")  # logged as WARN


class RecordingUnavailable(RuntimeError):
    """rerun-sdk is not installed."""


def true_base_pose(robot: Robot) -> Pose | None:
    """The base's pose in the simulated world; None without a simulator behind the robot."""
    return None if robot.world is None else robot.world.base_pose()


class RunRecorder:
    """Streams a run to an .rrd file as it happens; `close()` (or the `with` block) finishes it."""

    def __init__(self, path: str | Path, max_points: int = 2000) -> None:
        """`max_points`: the most points kept of each object's point cloud per batch."""
        try:
            import rerun
        except ImportError:
            raise RecordingUnavailable(f"a Rerun recording needs rerun-sdk: {INSTALL_HINT}") from None
        self.rr, self.path, self.max_points = rerun, Path(path), max_points
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.stream = rerun.RecordingStream("vigil")
        self.stream.save(self.path)
        self.stream.log("world", rerun.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self.step = 0
        self.seen: set[str] = set()  # the objects of the last batch

    def __enter__(self) -> RunRecorder:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

    def close(self) -> None:
        self.stream.flush()
        self.stream.disconnect()

    def _tick(self, t: float) -> None:
        self.stream.set_time("step", sequence=self.step)
        self.stream.set_time("time", timestamp=t)
        self.step += 1

    def event(self, record: Mapping[str, Any]) -> None:
        """One monitor event (an `EventLog` listener): plans under `plan`, the rest under `events`."""
        rr = self.rr
        self._tick(record["t"])
        level = "WARN" if record["event"] in WARNINGS else "INFO"
        path = "plan" if record["event"] == "plan" else "events"
        self.stream.log(path, rr.TextLog(describe(record), level=level))

    def view(self, frame: Frame, objects: Sequence[PerceivedObject], memory: Mapping[str, ObjectGeometry],
             estimated: Pose, true: Pose | None) -> None:
        """One perceived batch: its last `frame`, what perception made of it, the world model's
        `memory` after it, and the base's estimated and true pose."""
        rr, log = self.rr, self.stream.log
        self._tick(time.time())
        height, width = frame.depth.shape
        log("world/camera", _transform(rr, frame.pose),
            rr.Pinhole(image_from_camera=frame.intrinsics.matrix(), width=width, height=height))
        log("world/camera/rgb", rr.Image(frame.rgb))
        log("world/camera/depth", rr.DepthImage(frame.depth, meter=1.0))
        labels = [f"{o.name} ({o.label} {o.detection.score:.2f})" for o in objects]
        ids = list(range(1, len(objects) + 1))
        boxes = np.array([o.detection.box for o in objects], dtype=np.float32).reshape(-1, 4)
        log("world/camera/detections", rr.Boxes2D(array=boxes, array_format=rr.Box2DFormat.XYXY,
                                                  labels=labels, class_ids=ids))
        masks = np.zeros((height, width), dtype=np.uint16)
        for i, o in zip(ids, objects, strict=True):
            masks[o.mask & (masks == 0)] = i
        log("world/camera/masks", rr.AnnotationContext(list(zip(ids, labels, strict=True))),
            rr.SegmentationImage(masks))
        for name in self.seen - {o.name for o in objects}:  # only this batch's objects stay in view
            log(f"world/seen/{name}", rr.Clear(recursive=False))
        self.seen = {o.name for o in objects}
        for o in objects:
            g = o.geometry
            log(f"world/seen/{o.name}", rr.Points3D(frame.points_world(o.mask, self.max_points)),
                rr.Boxes3D(mins=[g.low], sizes=[g.size], labels=[o.name]))
        names = sorted(memory)
        log("world/memory", rr.Boxes3D(mins=np.array([memory[n].low for n in names]).reshape(-1, 3),
                                       sizes=np.array([memory[n].size for n in names]).reshape(-1, 3),
                                       labels=names))
        log("world/robot/estimated", _transform(rr, estimated))
        if true is not None:
            log("world/robot/true", _transform(rr, true))


def _transform(rr: Any, pose: Pose) -> Any:
    w, x, y, z = pose.quaternion
    return rr.Transform3D(translation=pose.position, quaternion=rr.Quaternion(xyzw=[x, y, z, w]))
