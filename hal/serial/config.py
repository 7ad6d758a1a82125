"""Configuration of the serial-driver backend: one link per device (no pymavlink import here)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from vigil.config import check

UDP_PREFIXES = ("udpin:", "udpout:")


@dataclass(frozen=True)
class LinkConfig:
    """One MAVLink 2 link to one device and the host-side safety timings."""

    port: str = "/dev/ttyUSB0"  # serial device path, or udpin:HOST:PORT / udpout:HOST:PORT
    baud: int = 115200
    system_id: int = 255  # this host
    component_id: int = 190  # MAV_COMP_ID_MISSIONPLANNER
    target_system: int = 1
    target_component: int = 1
    heartbeat_period: float = 0.1  # s between heartbeats, both ways
    link_timeout: float = 0.35  # s without a heartbeat or telemetry: link lost
    reply_timeout: float = 1.0  # s to wait for a COMMAND_ACK or the first telemetry
    connect_timeout: float = 3.0  # s to wait for the device's first heartbeat
    reconnect_backoff: tuple[float, float] = (0.05, 1.0)  # s: first and longest retry wait
    telemetry_hz: float = 20.0  # rate requested with SET_MESSAGE_INTERVAL
    queue_size: int = 64  # bound on queued replies
    poll_period: float = 0.01  # s the link worker waits for bytes

    def __post_init__(self) -> None:
        check(bool(self.port), "port must not be empty")
        if self.port.startswith(UDP_PREFIXES):
            host, _, number = self.port.partition(":")[2].rpartition(":")
            check(bool(host) and number.isdigit(), f"port {self.port!r}: expected udpin:HOST:PORT")
        check(self.baud > 0, "baud must be > 0")
        for name in ("system_id", "component_id", "target_system", "target_component"):
            value = getattr(self, name)
            check(0 <= value <= 255, f"{name}: {value} is outside [0, 255]")
        check(0 < self.heartbeat_period < self.link_timeout,
              "need 0 < heartbeat_period < link_timeout")
        check(self.reply_timeout > 0 and self.connect_timeout > 0, "timeouts must be > 0")
        check(0 < self.reconnect_backoff[0] <= self.reconnect_backoff[1],
              "reconnect_backoff: need 0 < first <= longest")
        check(self.telemetry_hz > 0, "telemetry_hz must be > 0")
        check(self.queue_size > 0, "queue_size must be > 0")
        check(0 < self.poll_period < self.heartbeat_period, "need 0 < poll_period < heartbeat_period")


@dataclass(frozen=True)
class BaseLinkConfig(LinkConfig):
    """Base over MAVLink (an autopilot) or ARCOS (the Pioneer's own protocol, unsigned):
    velocity commands streamed while the link is healthy. For ARCOS the ids are unused and
    telemetry_hz should match the robot's SIP cycle (10 Hz)."""

    port: str = "/dev/ttyUSB0"
    target_component: int = 1  # MAV_COMP_ID_AUTOPILOT1
    driver: Literal["mavlink", "arcos"] = "mavlink"
    setpoint_hz: float = 20.0  # rate the current setpoint is re-sent at
    command_timeout: float = 0.5  # s: the device stops when no setpoint arrives for this long

    def __post_init__(self) -> None:
        super().__post_init__()
        check(self.setpoint_hz * self.command_timeout >= 3,
              "setpoint_hz * command_timeout must be >= 3 (a lost frame must not stop the base)")


@dataclass(frozen=True)
class PanTiltLinkConfig(LinkConfig):
    """Pan-tilt over the MAVLink gimbal protocol v2, or the PTU-46's own ASCII commands (unsigned;
    the ids are unused, and the unit is polled for its angles every heartbeat period)."""

    port: str = "/dev/ttyUSB1"
    target_component: int = 154  # MAV_COMP_ID_GIMBAL
    driver: Literal["mavlink", "ptu46"] = "mavlink"
    speed_deg_s: float = 60.0  # PTU-46 slew speed of both axes, set on connect

    def __post_init__(self) -> None:
        super().__post_init__()
        check(self.speed_deg_s > 0, "speed_deg_s must be > 0")


@dataclass(frozen=True)
class ArmLinkConfig(LinkConfig):
    """Arm and gripper over the project dialect (dialect/vigil_arm.xml)."""

    port: str = "/dev/ttyUSB2"
    target_component: int = 25  # MAV_COMP_ID_USER1
    max_speed: float = 1.0  # rad/s joint speed requested from the arm


@dataclass(frozen=True)
class CameraSourceConfig:
    """RGB-D source read through OpenCV.

    `source` is "openni2" (an OpenNI2 RGB-D device, where the OpenCV build supports it), or a
    device index ("0"), a stream URL or a video file for RGB only; `sequence` is a recorded
    RGB-D directory (rgb/NNNNNN.png and depth/NNNNNN.png, 16-bit depth) and wins
    when both are set. A frame's pose comes from the base odometry and the pan-tilt angles
    through the robot URDF.
    """

    source: str = "0"
    sequence: Path | None = None
    depth_scale: float = 0.001  # m per depth unit (16-bit PNG in mm)
    loop: bool = True  # restart a recorded sequence or file at its end
    read_timeout: float = 1.0  # s

    def __post_init__(self) -> None:
        check(bool(self.source) or self.sequence is not None, "need a source or a sequence")
        check(self.depth_scale > 0, "depth_scale must be > 0")
        check(self.read_timeout > 0, "read_timeout must be > 0")


@dataclass(frozen=True)
class EmulatorConfig:
    """Kinematic device emulators (`vigil emulate`): rates of the simulated far side."""

    tick_hz: float = 100.0  # kinematics and watchdog rate
    emulate_line_rate: bool = False  # on a pty, pace bytes at the link's baud rate
    pan_tilt_speed: float = 2.0  # rad/s slew rate of each axis
    joint_speed: float = 1.0  # rad/s of each arm joint when a target gives no speed
    gripper_speed: float = 0.2  # m/s of the finger opening
    max_opening: float = 0.16  # m between the finger pads when open

    def __post_init__(self) -> None:
        check(self.tick_hz > 0, "tick_hz must be > 0")
        check(min(self.pan_tilt_speed, self.joint_speed, self.gripper_speed) > 0, "speeds must be > 0")
        check(self.max_opening > 0, "max_opening must be > 0")


@dataclass(frozen=True)
class SerialConfig:
    """Serial-driver backend: per-device links, MAVLink 2 signing, camera source, emulators.

    With `signing_key_file` set (32 raw bytes or 64 hex digits), every frame is signed and
    unsigned or wrongly signed frames are rejected, except heartbeats.
    """

    base: BaseLinkConfig = field(default_factory=BaseLinkConfig)
    pan_tilt: PanTiltLinkConfig = field(default_factory=PanTiltLinkConfig)
    arm: ArmLinkConfig = field(default_factory=ArmLinkConfig)
    camera: CameraSourceConfig = field(default_factory=CameraSourceConfig)
    signing_key_file: Path | None = None
    signing_link_id: int = 0
    emulator: EmulatorConfig = field(default_factory=EmulatorConfig)

    def __post_init__(self) -> None:
        check(0 <= self.signing_link_id <= 255, "signing_link_id must be in [0, 255]")
