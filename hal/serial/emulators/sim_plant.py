"""The SAPIEN world behind the emulators (`vigil emulate --mode sapien`): hardware-in-the-loop
with simulated physics. One simulated robot is stepped in real time on its own thread; the
emulators' motion models read and drive its joints, and its camera renders into a one-frame
RGB-D sequence that the serial camera driver re-reads on every capture."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np

from vigil.config import replace

from ...config import RobotConfig
from ..recording import write_frame
from .motion import Slew, Unicycle


class SimPlant:
    """A connected simulated robot, stepped in real time; every access holds `lock`."""

    def __init__(self, config: RobotConfig, camera_dir: Path, camera_hz: float = 5.0) -> None:
        from ...sim.robot import build_sim_robot

        self.robot = build_sim_robot(replace(config, {"backend": "sim"})).connect()
        self.world = self.robot.world
        self.lock = threading.RLock()
        self.camera_dir = Path(camera_dir)
        self._camera_period = 1.0 / camera_hz
        self._depth_scale = config.serial.camera.depth_scale
        self._stop = threading.Event()
        self.render()  # the first frame compiles shaders (seconds): before any driver connects
        self._thread = threading.Thread(target=self._run, name="sim-plant", daemon=True)
        self._thread.start()

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)
        with self.lock:
            self.robot.close()

    def render(self) -> None:
        """Write the camera's current view as the sequence's only frame."""
        with self.lock:
            frame = self.robot.camera.read()
        write_frame(self.camera_dir, 0, frame.rgb, frame.depth, self._depth_scale)

    def _run(self) -> None:
        last = next_frame = time.monotonic()
        while not self._stop.wait(0.002):
            now = time.monotonic()
            with self.lock:
                self.robot.clock.sleep(now - last)  # simulated time follows wall time
            last = now
            if now >= next_frame:
                self.render()
                next_frame = now + self._camera_period


class SimUnicycle(Unicycle):
    """The watchdog of `Unicycle`; the pose comes from the simulated base."""

    def __init__(self, plant: SimPlant, command_timeout: float) -> None:
        super().__init__(command_timeout)
        self.plant = plant

    def advance(self, dt: float) -> None:
        with self.plant.lock:
            self.plant.robot.base.set_velocity(self.v, self.omega)
            odometry = self.plant.robot.base.odometry()
        self.x, self.y, self.yaw = odometry.x, odometry.y, odometry.yaw


class SimJoints(Slew):
    """Joint targets go to simulated position drives; positions are read back."""

    def __init__(self, plant: SimPlant, device: str, tolerance: float) -> None:
        self.plant, self.device, self.tolerance = plant, device, tolerance
        super().__init__(self._read(), 0.0)
        self._sent = self.target.copy()

    def _read(self) -> np.ndarray:
        with self.plant.lock:
            if self.device == "pan_tilt":
                return np.array(self.plant.robot.pan_tilt.angles())
            return self.plant.robot.arm.joint_positions()

    @property
    def moving(self) -> bool:
        return bool(np.max(np.abs(self.target - self.position)) > self.tolerance)

    def step(self, dt: float) -> None:
        if np.any(self.target != self._sent):
            with self.plant.lock:
                if self.device == "pan_tilt":
                    self.plant.robot.pan_tilt.set_angles(*self.target, wait=False)
                else:
                    self.plant.robot.arm.move_joints(self.target, wait=False)
            self._sent = self.target.copy()
        previous, self.position = self.position, self._read()
        self.velocity = (self.position - previous) / dt if dt > 0 else np.zeros_like(previous)


class SimFingers(Slew):
    """Open or close the simulated gripper (a grasp constraint); the opening is read back."""

    def __init__(self, plant: SimPlant, max_opening: float) -> None:
        self.plant, self.max_opening = plant, max_opening
        with plant.lock:
            state = plant.robot.arm.gripper_state()
        super().__init__([state.opening], 0.0)
        self._state = state
        self._sent_close: bool | None = None

    @property
    def holding(self) -> bool:
        return self._state.holding

    @property
    def moving(self) -> bool:
        return bool(np.abs(self.velocity[0]) > 1e-3)

    def hold(self) -> None:
        """The simulated gripper holds by itself."""

    def step(self, dt: float) -> None:
        close = bool(self.target[0] < self.max_opening / 2)
        with self.plant.lock:
            arm = self.plant.robot.arm
            if close != self._sent_close:
                (arm.close_gripper if close else arm.open_gripper)(wait=False)
                self._sent_close = close
            self._state = arm.gripper_state()
        previous, self.position = self.position, np.array([self._state.opening])
        self.velocity = (self.position - previous) / dt if dt > 0 else np.zeros(1)
