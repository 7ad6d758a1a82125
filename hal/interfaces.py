"""Device interfaces every backend implements, with one lifecycle and one error path.

Lifecycle (after ros2_control): DISCONNECTED -connect()-> ACTIVE -estop()-> ESTOPPED
-reset_estop()-> ACTIVE; close() -> DISCONNECTED from any state. A lost link, a device that
stops answering (DeviceLostError) or a failed connect() puts the device in FAULT, where it
refuses every command and read (stop(), estop() and close() still stop it as far as they can)
and only reconnect() leaves it: that re-opens the link and re-checks the device, back to ACTIVE
(ESTOPPED if it was e-stopped). reset_estop() does not clear a fault. A motion the world holds
back (BlockedError) leaves the device ACTIVE.
Limits are checked here, before any backend sees a command, so every backend rejects the
same commands with the same errors.
"""

from __future__ import annotations

import contextlib
import functools
import time
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import replace
from enum import StrEnum
from typing import TYPE_CHECKING

import numpy as np

from .body_model import BodyModel
from .config import ArmConfig, BaseConfig, GripperConfig, PanTiltConfig
from .errors import (
    BlockedError,
    DeviceLostError,
    EmergencyStopError,
    HardwareError,
    LimitError,
    NotConnectedError,
)
from .geometry import Pose
from .types import Frame, GripperState, Intrinsics, Odometry

if TYPE_CHECKING:
    from .sim.world import SimWorld


class Clock(ABC):
    """Time source for waits: wall time on hardware, simulated time in simulation."""

    @abstractmethod
    def now(self) -> float:
        """Seconds since an arbitrary origin."""

    @abstractmethod
    def sleep(self, seconds: float) -> None:
        """Let `seconds` pass (in simulation: step the physics)."""


class WallClock(Clock):
    def now(self) -> float:
        return time.monotonic()

    def sleep(self, seconds: float) -> None:
        time.sleep(max(0.0, seconds))


class DeviceState(StrEnum):
    DISCONNECTED = "disconnected"
    ACTIVE = "active"
    ESTOPPED = "estopped"
    FAULT = "fault"


def faults_on_loss(method):
    """A device command that raises DeviceLostError for this device puts it in FAULT."""

    @functools.wraps(method)
    def guarded(self, *args, **kwargs):
        try:
            return method(self, *args, **kwargs)
        except DeviceLostError as exc:
            if exc.device == self.name:
                self._enter_fault(exc)
            raise

    return guarded


class Device(ABC):
    """Lifecycle and waiting shared by every device."""

    def __init__(self, name: str, clock: Clock, poll_period: float = 0.01) -> None:
        self.name = name
        self.clock = clock
        self.poll_period = poll_period
        self._state = DeviceState.DISCONNECTED
        self._fault: HardwareError | None = None  # what put the device in FAULT
        self._estop_latched = False  # e-stopped and not reset: a reconnect comes back ESTOPPED

    @property
    def state(self) -> DeviceState:
        return self._state

    @property
    def fault(self) -> HardwareError | None:
        """The error that put the device in FAULT (None outside FAULT)."""
        return self._fault if self._state is DeviceState.FAULT else None

    def connect(self) -> None:
        """DISCONNECTED -> ACTIVE; FAULT if it fails. On a device in FAULT this is reconnect()."""
        if self._state in (DeviceState.ACTIVE, DeviceState.ESTOPPED):
            return
        if self._state is DeviceState.FAULT:
            self.reconnect()
            return
        try:
            self._connect()
        except HardwareError as exc:
            self._enter_fault(exc)
            raise
        self._state = DeviceState.ESTOPPED if self._estop_latched else DeviceState.ACTIVE
        self._fault = None

    def reconnect(self) -> None:
        """Leave FAULT the only way there is: stop what can be stopped, release the link, open it
        again and re-check the device (handshake, arming, first telemetry). Back to ACTIVE, or to
        ESTOPPED if the device was e-stopped and not reset; in FAULT again, raising, if the
        device is still not there. A device that is not in FAULT is left as it is (one that is
        DISCONNECTED is connected)."""
        if self._state is DeviceState.DISCONNECTED:
            self.connect()
            return
        if self._state is not DeviceState.FAULT:
            return
        with contextlib.suppress(HardwareError):
            self._halt()
        try:
            self._disconnect()
        finally:
            self._state = DeviceState.DISCONNECTED
        self.connect()

    def close(self) -> None:
        """Stop safely and release the device; safe to call twice."""
        if self._state is DeviceState.DISCONNECTED:
            return
        try:
            if self._state is DeviceState.FAULT:
                with contextlib.suppress(HardwareError):
                    self._halt()
            else:
                self._halt()
        finally:
            self._disconnect()
            self._state, self._fault, self._estop_latched = DeviceState.DISCONNECTED, None, False

    def estop(self) -> None:
        """Stop all motion now and refuse motion commands until reset_estop(). A device in FAULT
        is stopped as far as it can be and stays in FAULT."""
        if self._state is DeviceState.DISCONNECTED:
            return
        self._estop_latched = True
        if self._state is DeviceState.FAULT:
            with contextlib.suppress(HardwareError):
                self._halt()
            return
        self._halt()
        self._state = DeviceState.ESTOPPED

    def reset_estop(self) -> None:
        """ESTOPPED -> ACTIVE. A device in FAULT stays there: this raises, saying reconnect() is
        needed (as in ros2_control, only the error path's own transition leaves the error state)."""
        if self._state is DeviceState.FAULT:
            raise self._fault_error("reset_estop() does not clear a fault")
        self._estop_latched = False
        if self._state is DeviceState.ESTOPPED:
            self._state = DeviceState.ACTIVE

    def _link_lost(self, error: DeviceLostError) -> None:
        """A driver's link worker lost the device: FAULT, unless the device is not connected (its
        link closing, or being opened, where connect() reports what fails)."""
        if self._state is not DeviceState.DISCONNECTED:
            self._enter_fault(error)

    def _enter_fault(self, error: HardwareError) -> None:
        """Go to FAULT because of `error`; the first cause is kept."""
        if self._state is not DeviceState.FAULT:
            self._fault = error
        self._state = DeviceState.FAULT

    def _fault_error(self, what: str = "") -> HardwareError:
        """The error a command on a device in FAULT raises: the cause and the way out."""
        cause = self._fault
        lost = cause is None or isinstance(cause, DeviceLostError)
        reason = cause.reason if cause is not None else "unknown cause"
        way_out = ("call reconnect() once the device is back" if lost
                   else "fix the cause, then call reconnect()")
        message = f"in FAULT: {reason}; {what + '; ' if what else ''}{way_out}"
        return DeviceLostError(self.name, message) if lost else HardwareError(self.name, message)

    def _require_connected(self) -> None:
        if self._state is DeviceState.DISCONNECTED:
            raise NotConnectedError(self.name, "not connected: call connect() first")
        if self._state is DeviceState.FAULT:
            raise self._fault_error()

    def _require_active(self) -> None:
        self._require_connected()
        if self._state is DeviceState.ESTOPPED:
            raise EmergencyStopError(self.name, "e-stopped: call reset_estop() before moving")

    def _wait_until(self, done: Callable[[], bool], timeout: float, what: str) -> None:
        """Poll `done` on the device clock; on timeout halt the device and raise BlockedError (it
        answers, so what holds it back is the world); in FAULT meanwhile, raise its fault."""
        deadline = self.clock.now() + timeout
        while not done():
            if self._state is DeviceState.FAULT:
                raise self._fault_error()
            if self.clock.now() >= deadline:
                self._halt()
                raise BlockedError(self.name, f"{what} not reached within {timeout:.2f} s")
            self.clock.sleep(self.poll_period)

    @abstractmethod
    def _connect(self) -> None: ...

    @abstractmethod
    def _disconnect(self) -> None: ...

    @abstractmethod
    def _halt(self) -> None:
        """Bring the device to a safe stop (zero velocity, hold position)."""


def check_limit(device: str, quantity: str, value: float, low: float, high: float,
                unit: str = "") -> None:
    """Raise LimitError naming the limit when `value` is outside [low, high]."""
    if not np.isfinite(value) or not low <= value <= high:
        raise LimitError(device, quantity, float(value), low, high, unit)


def _planar(x: float, y: float, yaw: float) -> np.ndarray:
    """The planar pose (x, y, yaw) as a 3x3 homogeneous matrix."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


class DifferentialBase(Device):
    """Unicycle base: forward speed v (m/s) along x and yaw rate omega (rad/s)."""

    def __init__(self, name: str, clock: Clock, config: BaseConfig, poll_period: float = 0.01):
        super().__init__(name, clock, poll_period)
        self.config = config
        self._map_from_odometry: np.ndarray | None = None  # planar 3x3, set by relocalise()

    @faults_on_loss
    def set_velocity(self, v: float, omega: float) -> None:
        self._require_active()
        check_limit(self.name, "v", v, -self.config.max_linear_speed,
                    self.config.max_linear_speed, "m/s")
        check_limit(self.name, "omega", omega, -self.config.max_angular_speed,
                    self.config.max_angular_speed, "rad/s")
        self._command_velocity(float(v), float(omega))

    def stop(self) -> None:
        """Zero velocity; on a base in FAULT a best-effort stop that does not raise."""
        if self._state is DeviceState.FAULT:
            with contextlib.suppress(HardwareError):
                self._command_velocity(0.0, 0.0)
            return
        self._require_connected()
        self._command_velocity(0.0, 0.0)

    @faults_on_loss
    def odometry(self) -> Odometry:
        self._require_connected()
        return self._relocated(self._read_odometry())

    def relocalise(self, x: float, y: float, yaw: float) -> None:
        """Make the odometry read (x, y, yaw) now, a pose found by localisation against a map;
        later readings move on from it by the wheels' motion."""
        self._require_connected()
        raw = self._read_odometry()
        self._map_from_odometry = _planar(x, y, yaw) @ np.linalg.inv(_planar(raw.x, raw.y, raw.yaw))

    def forget_relocalisation(self) -> None:
        """Read the wheels' odometry as it is again (the base was placed at a known pose)."""
        self._map_from_odometry = None

    def _relocated(self, raw: Odometry) -> Odometry:
        if self._map_from_odometry is None:
            return raw
        pose = self._map_from_odometry @ _planar(raw.x, raw.y, raw.yaw)
        yaw = float(np.arctan2(pose[1, 0], pose[0, 0]))
        return Odometry(float(pose[0, 2]), float(pose[1, 2]), yaw, raw.t)

    def drive(self, v: float, omega: float, duration: float) -> Odometry:
        """Drive at (v, omega) for `duration` seconds, then stop; returns the final odometry."""
        self.set_velocity(v, omega)
        try:
            self.clock.sleep(duration)
        finally:
            self.stop()
        return self.odometry()

    def _halt(self) -> None:
        self._command_velocity(0.0, 0.0)

    @abstractmethod
    def _command_velocity(self, v: float, omega: float) -> None: ...

    @abstractmethod
    def _read_odometry(self) -> Odometry: ...


class Arm(Device):
    """6-DoF arm with a two-finger gripper; poses are in the robot base frame."""

    dof = 6

    def __init__(self, name: str, clock: Clock, config: ArmConfig, gripper: GripperConfig,
                 poll_period: float = 0.01) -> None:
        super().__init__(name, clock, poll_period)
        self.config = config
        self.gripper_config = gripper

    @property
    def joint_limits(self) -> np.ndarray:
        """(6, 2) array of [low, high] joint limits in rad."""
        return np.asarray(self.config.joint_limits, dtype=np.float64)

    @faults_on_loss
    def joint_positions(self) -> np.ndarray:
        self._require_connected()
        return self._read_joints()

    @faults_on_loss
    def move_joints(self, q, wait: bool = True, timeout: float | None = None) -> None:
        self._require_active()
        target = np.asarray(q, dtype=np.float64).reshape(-1)
        if target.shape != (self.dof,):
            raise ValueError(f"[{self.name}] move_joints needs {self.dof} joint values, "
                             f"got {target.shape[0]}")
        for i, (value, (low, high)) in enumerate(zip(target, self.joint_limits, strict=True)):
            check_limit(self.name, f"joint {i + 1}", value, low, high, "rad")
        self._command_joints(target)
        if wait:
            tolerance = self.config.joint_tolerance
            self._wait_until(
                lambda: bool(np.max(np.abs(self._read_joints() - target)) < tolerance),
                timeout or self.config.timeout, "joint target")

    def end_effector_pose(self) -> Pose:
        """Grasp-centre pose in the base frame."""
        return self.forward_kinematics(self.joint_positions())

    def move_to_pose(self, pose: Pose, wait: bool = True, timeout: float | None = None) -> np.ndarray:
        """Move the grasp centre to `pose` (base frame) by inverse kinematics; returns the joints."""
        q = self.inverse_kinematics(pose, self.joint_positions())
        self.move_joints(q, wait=wait, timeout=timeout)
        return q

    @faults_on_loss
    def open_gripper(self, wait: bool = True) -> GripperState:
        self._require_active()
        self._command_gripper(close=False)
        return self._settle_gripper(wait)

    @faults_on_loss
    def close_gripper(self, wait: bool = True) -> GripperState:
        self._require_active()
        self._command_gripper(close=True)
        return self._settle_gripper(wait)

    @faults_on_loss
    def gripper_state(self) -> GripperState:
        self._require_connected()
        return self._read_gripper()

    def _settle_gripper(self, wait: bool) -> GripperState:
        if wait:
            self._wait_until(self._gripper_settled, self.gripper_config.timeout, "gripper target")
        return self._read_gripper()

    def _halt(self) -> None:
        self._command_joints(self._read_joints())

    @abstractmethod
    def forward_kinematics(self, q: np.ndarray) -> Pose:
        """Grasp-centre pose in the base frame for joint values `q`."""

    @abstractmethod
    def inverse_kinematics(self, pose: Pose, seed: np.ndarray) -> np.ndarray:
        """Joint values that put the grasp centre at `pose`; raises UnreachablePoseError."""

    @abstractmethod
    def _read_joints(self) -> np.ndarray: ...

    @abstractmethod
    def _command_joints(self, q: np.ndarray) -> None: ...

    @abstractmethod
    def _command_gripper(self, close: bool) -> None: ...

    @abstractmethod
    def _gripper_settled(self) -> bool: ...

    @abstractmethod
    def _read_gripper(self) -> GripperState: ...


class RGBDCamera(Device):
    """RGB-D camera; `read()` returns the latest frame with its pose in the world frame."""

    @property
    @abstractmethod
    def intrinsics(self) -> Intrinsics: ...

    body: BodyModel | None = None  # the robot's self filter, attached by the robot's builder

    @faults_on_loss
    def read(self, timeout: float | None = None) -> Frame:
        self._require_connected()
        frame = self._capture(timeout)
        if self.body is None:
            return frame
        return replace(frame, body=self.body.mask(frame.pose, frame.intrinsics, frame.depth))

    def _halt(self) -> None:
        """A camera has nothing to stop."""

    @abstractmethod
    def _capture(self, timeout: float | None) -> Frame: ...


class PanTilt(Device):
    """Pan-tilt head; angles in rad, positive pan turns left, positive tilt looks up."""

    def __init__(self, name: str, clock: Clock, config: PanTiltConfig, poll_period: float = 0.01):
        super().__init__(name, clock, poll_period)
        self.config = config

    @property
    def pan_limits(self) -> tuple[float, float]:
        low, high = np.deg2rad(self.config.pan_limits_deg)
        return float(low), float(high)

    @property
    def tilt_limits(self) -> tuple[float, float]:
        low, high = np.deg2rad(self.config.tilt_limits_deg)
        return float(low), float(high)

    @faults_on_loss
    def set_angles(self, pan: float, tilt: float, wait: bool = True,
                   timeout: float | None = None) -> None:
        self._require_active()
        check_limit(self.name, "pan", pan, *self.pan_limits, "rad")
        check_limit(self.name, "tilt", tilt, *self.tilt_limits, "rad")
        self._command_angles(float(pan), float(tilt))
        if wait:
            tolerance = np.deg2rad(self.config.tolerance_deg)
            target = np.array([pan, tilt])
            self._wait_until(
                lambda: bool(np.max(np.abs(np.array(self._read_angles()) - target)) < tolerance),
                timeout or self.config.timeout, "pan-tilt target")

    @faults_on_loss
    def angles(self) -> tuple[float, float]:
        self._require_connected()
        return self._read_angles()

    def _halt(self) -> None:
        self._command_angles(*self._read_angles())

    @abstractmethod
    def _command_angles(self, pan: float, tilt: float) -> None: ...

    @abstractmethod
    def _read_angles(self) -> tuple[float, float]: ...


class Robot:
    """A mobile manipulator: base, arm with gripper, RGB-D camera on a pan-tilt unit."""

    # the simulator behind the robot (ground truth, fault injection); None on hardware
    world: SimWorld | None = None

    def __init__(self, base: DifferentialBase, arm: Arm, camera: RGBDCamera, pan_tilt: PanTilt,
                 clock: Clock) -> None:
        self.base, self.arm, self.camera, self.pan_tilt = base, arm, camera, pan_tilt
        self.clock = clock

    @property
    def devices(self) -> tuple[Device, ...]:
        return (self.base, self.arm, self.pan_tilt, self.camera)

    def connect(self) -> Robot:
        """Connect every device; if one fails, close those already connected and re-raise."""
        connected: list[Device] = []
        try:
            for device in self.devices:
                device.connect()
                connected.append(device)
        except BaseException:
            for device in reversed(connected):
                device.close()
            raise
        return self

    def close(self) -> None:
        _on_each(self.devices, "close")

    @property
    def state(self) -> DeviceState:
        """The robot's lifecycle state: FAULT if a device is in FAULT, else DISCONNECTED if one is
        not connected, else ESTOPPED if one is e-stopped, else ACTIVE."""
        states = {device.state for device in self.devices}
        order = (DeviceState.FAULT, DeviceState.DISCONNECTED, DeviceState.ESTOPPED)
        return next((state for state in order if state in states), DeviceState.ACTIVE)

    def reconnect(self) -> Robot:
        """Reconnect every device in FAULT (see Device.reconnect); raises the first that fails,
        after trying them all."""
        _on_each([d for d in self.devices if d.state is DeviceState.FAULT], "reconnect")
        return self

    def estop(self) -> None:
        """E-stop every device, each one even when stopping another raised (raised after)."""
        _on_each(self.devices, "estop")

    def sleep(self, seconds: float) -> None:
        self.clock.sleep(seconds)

    def __enter__(self) -> Robot:
        return self.connect()

    def __exit__(self, *exc_info) -> None:
        self.close()


def _on_each(devices: list[Device], method: str) -> None:
    """Call `method` on every device, even after one raised; then raise the first HardwareError."""
    errors = []
    for device in devices:
        try:
            getattr(device, method)()
        except HardwareError as exc:
            errors.append(exc)
    if errors:
        raise errors[0]
