"""Robot description as config dataclasses: device limits, tolerances and the backend."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from vigil.config import check, from_dict, load_yaml, resolve_config_path

from .serial.config import SerialConfig
from .sim.config import SimConfig


def _check_range(name: str, pair: tuple[float, float]) -> None:
    check(pair[0] < pair[1], f"{name}: low {pair[0]} must be below high {pair[1]}")


@dataclass(frozen=True)
class BaseConfig:
    """Differential base (Pioneer 3-DX class): speed limits and footprint."""

    max_linear_speed: float = 0.7  # m/s
    max_angular_speed: float = 1.75  # rad/s
    length: float = 0.45  # m, the footprint from back to front
    width: float = 0.38  # m, the footprint from side to side

    def __post_init__(self) -> None:
        check(self.max_linear_speed > 0, "max_linear_speed must be > 0")
        check(self.max_angular_speed > 0, "max_angular_speed must be > 0")
        check(self.length > 0 and self.width > 0, "length and width (the base's footprint) must be > 0")

    @property
    def half_size(self) -> tuple[float, float]:
        """Half the footprint's length and width: from the base's centre to its front and side."""
        return self.length / 2, self.width / 2


@dataclass(frozen=True)
class ArmConfig:
    """6-DoF arm (Kinova Jaco 2 class): joint limits in rad and motion tolerances."""

    joint_limits: tuple[tuple[float, float], ...] = (
        (-math.pi, math.pi),
        (-2.2, 2.2),
        (-2.6, 2.6),
        (-math.pi, math.pi),
        (-2.6, 2.6),
        (-math.pi, math.pi),
    )
    home: tuple[float, ...] = (0.35, -1.2, 2.5, 0.0, 0.8, 0.0)  # folded back, out of the camera view
    joint_tolerance: float = 0.002  # rad
    ik_tolerance: float = 0.002  # m
    timeout: float = 10.0  # s

    def __post_init__(self) -> None:
        check(len(self.joint_limits) == 6, f"joint_limits: need 6 pairs, got {len(self.joint_limits)}")
        check(len(self.home) == 6, f"home: need 6 values, got {len(self.home)}")
        for i, pair in enumerate(self.joint_limits):
            _check_range(f"joint_limits[{i}]", pair)
            check(pair[0] <= self.home[i] <= pair[1], f"home[{i}]={self.home[i]} is outside {pair}")
        check(self.joint_tolerance > 0, "joint_tolerance must be > 0")
        check(self.timeout > 0, "timeout must be > 0")


@dataclass(frozen=True)
class GripperConfig:
    """Two-finger gripper: opening between the pads in m."""

    max_opening: float = 0.16  # Kinova KG-3 class (0.175 m)
    timeout: float = 3.0  # s

    def __post_init__(self) -> None:
        check(self.max_opening > 0, "max_opening must be > 0")


@dataclass(frozen=True)
class BodyFilterConfig:
    """Which of the robot's links its frames mark as its own body (`Frame.body`)."""

    enabled: bool = True
    links: tuple[str, ...] = ("base_link", "arm_base_link", "arm_link_1", "arm_link_2", "arm_link_3",
                              "arm_link_4", "arm_link_5", "hand_link", "finger_left_link",
                              "finger_right_link")
    margin: float = 0.015  # m between measured and model depth still taken for the robot

    def __post_init__(self) -> None:
        check(self.margin >= 0, f"margin: {self.margin} must be >= 0")


@dataclass(frozen=True)
class CameraConfig:
    """RGB-D camera (Asus Xtion PRO Live class)."""

    width: int = 320
    height: int = 240
    fovy_deg: float = 45.0
    near: float = 0.05  # m
    far: float = 10.0  # m
    min_depth: float = 0.15  # m; closer returns read as 0 (no depth)
    max_depth: float = 8.0  # m; farther returns read as 0 (no depth)
    body_filter: BodyFilterConfig = field(default_factory=BodyFilterConfig)

    def __post_init__(self) -> None:
        check(16 <= self.width <= 4096, f"width: {self.width} is outside [16, 4096]")
        check(16 <= self.height <= 4096, f"height: {self.height} is outside [16, 4096]")
        check(1.0 < self.fovy_deg < 170.0, f"fovy_deg: {self.fovy_deg} is outside (1, 170)")
        check(0 < self.near < self.far, "need 0 < near < far")
        check(0 <= self.min_depth < self.max_depth, "need 0 <= min_depth < max_depth")


@dataclass(frozen=True)
class PanTiltConfig:
    """Pan-tilt unit (PTU-46-17.5): limits in degrees; positive pan turns left, tilt looks up."""

    pan_limits_deg: tuple[float, float] = (-159.0, 159.0)
    tilt_limits_deg: tuple[float, float] = (-47.0, 31.0)
    tolerance_deg: float = 0.2
    timeout: float = 5.0  # s

    def __post_init__(self) -> None:
        _check_range("pan_limits_deg", self.pan_limits_deg)
        _check_range("tilt_limits_deg", self.tilt_limits_deg)
        check(self.tolerance_deg > 0, "tolerance_deg must be > 0")


@dataclass(frozen=True)
class RobotConfig:
    """Everything needed to build a `hal.Robot`; `backend` picks the implementation."""

    backend: Literal["sim", "serial"] = "sim"
    base: BaseConfig = field(default_factory=BaseConfig)
    arm: ArmConfig = field(default_factory=ArmConfig)
    gripper: GripperConfig = field(default_factory=GripperConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    pan_tilt: PanTiltConfig = field(default_factory=PanTiltConfig)
    poll_period: float = 0.01  # s between checks while waiting for a motion
    sim: SimConfig = field(default_factory=SimConfig)
    serial: SerialConfig = field(default_factory=SerialConfig)


def load_robot_config(name_or_path: str | Path = "backend/sim",
                      overrides: dict[str, Any] | None = None) -> RobotConfig:
    """Load a robot config from a built-in name or a YAML path, then apply dotted overrides."""
    from vigil.config import replace

    config = from_dict(RobotConfig, load_yaml(resolve_config_path(name_or_path)))
    return replace(config, overrides) if overrides else config
