"""Fault injection is configured by name, refuses robots it cannot fault, and injects each
configured fault once, at its moment."""

from __future__ import annotations

import pytest

from vigil.config import ConfigError
from vigil.monitor.events import EventLog
from vigil.monitor.faults import FaultConfig, FaultInjector
from vigil.monitor.planner import Step
from vigil.monitor.tasks import ROBOT


class Detector:
    def __init__(self):
        from vigil.perception.sim_detector import SimDetectorConfig

        self.config = SimDetectorConfig()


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
        FaultInjector(FaultConfig(inject=("drop",)), object(), None, Skills(), [], EventLog(), 0)


def test_the_detector_misses_more_until_the_robot_first_acts():
    detectors, log, skills = [Detector(), Detector()], EventLog(), Skills()
    robot = type("SimRobot", (), {"world": None})()
    injector = FaultInjector(FaultConfig(inject=("detector_miss",), detector_miss_rate=0.6), robot, None,
                             skills, detectors, log, 0)
    assert all(d.config.miss_rate == 0.6 for d in detectors) and log.of("fault")
    injector.execute(_step("open_hand"))
    assert all(d.config.miss_rate == 0.05 for d in detectors) and skills.done == ["open_hand"]
