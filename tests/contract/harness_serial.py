"""Contract-suite harness for the serial backend: the drivers against the kinematic emulators
over pseudo-terminals. Scenes with objects need the SAPIEN-backed emulator mode, not built yet,
so the tests that stage them skip here."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest

from vigil.hal import Pose, Robot, load_robot_config, make_robot
from vigil.hal.serial.emulators import loopback_config, make_emulators

NO_WORLD = "needs the SAPIEN-backed emulator mode (kinematic emulators have no objects)"


class SerialHarness:
    """Starts every device emulator on a pty pair, then builds and connects the serial robot."""

    name = "serial"

    def __init__(self) -> None:
        self._folder = tempfile.TemporaryDirectory(prefix="vigil-contract-")
        config = loopback_config(load_robot_config("backend/serial"), "pty", Path(self._folder.name))
        self.emulators = make_emulators(config).start()
        self.robot: Robot = make_robot(config).connect()

    def close(self) -> None:
        try:
            self.robot.close()
        finally:
            self.emulators.stop()
            self._folder.cleanup()

    def place_marker(self, point: np.ndarray) -> int:
        pytest.skip(NO_WORLD)

    def stage_grasp(self, label: str) -> tuple[Pose, Pose]:
        pytest.skip(NO_WORLD)

    def object_height(self, label: str) -> float:
        pytest.skip(NO_WORLD)
