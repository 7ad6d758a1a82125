"""Fault injection is configured by name, refuses robots it cannot fault, and injects each
configured fault once, at its moment."""

from __future__ import annotations

import pytest

from vigil.config import ConfigError
from vigil.hal import load_robot_config, make_robot
from vigil.monitor.events import EventLog
from vigil.monitor.faults import FaultConfig, FaultInjector, MissableDetector
from vigil.monitor.planner import Step
from vigil.monitor.tasks import ROBOT
from vigil.perception.detection import Detection


class Detector:
    """Reports the same 100 cups on every frame."""

    classes = ("cup",)

    def detect(self, frame):
        return [Detection("cup", 0.9, (k, 0, k + 1, 1)) for k in range(100)]


class Skills:
    def __init__(self):
        self.done = []

    def execute(self, step):
        self.done.append(step.name)


def _step(name, *args):
    return Step((name, ROBOT, *args), frozenset(), frozenset(), frozenset(), frozenset())


def test_unknown_faults_are_named_with_the_valid_ones():
    with pytest.raises(ConfigError, match="unknown fault.*earthquake.*valid: drop, grasp_miss"):
        FaultConfig(inject=("earthquake",))


def test_faults_need_a_simulated_robot():
    with pytest.raises(ValueError, match="needs a simulated robot"):
        FaultInjector(FaultConfig(inject=("drop",)), make_robot(load_robot_config("backend/serial")), None,
                      Skills(), [], EventLog(), 0)


def test_the_detector_misses_more_until_the_robot_first_acts():
    detectors = [MissableDetector(Detector(), 0), MissableDetector(Detector(), 1)]
    log, skills = EventLog(), Skills()
    robot = type("SimRobot", (), {"world": object()})()  # the detector's fault never touches the world
    injector = FaultInjector(FaultConfig(inject=("detector_miss",), detector_miss_rate=0.6), robot, None,
                             skills, detectors, log, 0)
    assert log.of("fault") and detectors[0].classes == ("cup",)
    assert all(25 <= len(d.detect(None)) <= 55 for d in detectors)  # about 40 of the 100 kept
    injector.execute(_step("open_hand"))
    assert all(len(d.detect(None)) == 100 for d in detectors) and skills.done == ["open_hand"]
