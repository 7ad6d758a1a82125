"""Device emulators: each device's far side on a pseudo-terminal or a loopback UDP port.

Two modes: kinematic (each emulator integrates its own motion model, for fast tests) and
SAPIEN-backed (`SimPlant`: the same emulators drive a simulated robot stepped in real time,
and the camera serves its rendered frames), which makes `backend: serial` against them
hardware-in-the-loop with simulated physics.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from vigil.config import replace

from ...config import RobotConfig
from ...errors import HardwareError
from ..endpoint import read_signing_key
from ..faults import Fault
from ..recording import synthetic_frames, write_sequence
from .arcos import ArcosEmulator
from .arm import ArmEmulator
from .base import BaseEmulator
from .device import DeviceEmulator
from .pan_tilt import PanTiltEmulator
from .ptu46 import Ptu46Emulator
from .sim_plant import SimFingers, SimJoints, SimPlant, SimUnicycle

DEVICES = ("base", "pan_tilt", "arm")
LinkKind = Literal["pty", "udp"]


@dataclass
class Emulators:
    """The emulated far side of every serial device of one robot."""

    base: BaseEmulator | ArcosEmulator
    pan_tilt: PanTiltEmulator | Ptu46Emulator
    arm: ArmEmulator
    plant: SimPlant | None = None  # the simulated robot behind them, in the SAPIEN-backed mode

    @property
    def devices(self) -> tuple[DeviceEmulator, ...]:
        return (self.base, self.pan_tilt, self.arm)

    def start(self) -> Emulators:
        try:
            for device in self.devices:
                device.start()
        except BaseException:
            self.stop()
            raise
        return self

    def stop(self) -> None:
        for device in self.devices:
            device.stop()
        if self.plant is not None:
            self.plant.close()

    def inject(self, fault: Fault) -> None:
        for device in self.devices:
            device.inject(fault)

    def __enter__(self) -> Emulators:
        return self.start()

    def __exit__(self, *exc_info) -> None:
        self.stop()


def make_base_emulator(config: RobotConfig, key: bytes | None) -> BaseEmulator | ArcosEmulator:
    """The base emulator for the protocol `config.serial.base.driver` names."""
    serial = config.serial
    if serial.base.driver == "arcos":
        return ArcosEmulator(serial.base, serial.emulator)
    return BaseEmulator(serial.base, serial.emulator, key, serial.signing_link_id)


def make_emulators(config: RobotConfig, sapien_camera_dir: Path | None = None) -> Emulators:
    """Emulators for the links of `config.serial` (the ports the drivers will open): kinematic,
    or, with `sapien_camera_dir`, driving a simulated robot whose camera renders there."""
    serial = config.serial
    if sapien_camera_dir is not None and serial.pan_tilt.driver == "ptu46":
        raise HardwareError("emulate", "the SAPIEN-backed mode emulates the MAVLink gimbal only")
    key = read_signing_key(serial.signing_key_file) if serial.signing_key_file else None
    link_id, emulator = serial.signing_link_id, serial.emulator
    made = Emulators(
        make_base_emulator(config, key),
        (Ptu46Emulator(serial.pan_tilt, emulator) if serial.pan_tilt.driver == "ptu46"
         else PanTiltEmulator(serial.pan_tilt, emulator, key, link_id)),
        ArmEmulator(serial.arm, emulator, config.arm.home, key, link_id))
    if sapien_camera_dir is not None:
        plant = made.plant = SimPlant(config, sapien_camera_dir)
        made.base.body = SimUnicycle(plant, serial.base.command_timeout)
        made.pan_tilt.axes = SimJoints(plant, "pan_tilt", np.deg2rad(config.pan_tilt.tolerance_deg))
        made.arm.joints = SimJoints(plant, "arm", config.arm.joint_tolerance)
        made.arm.fingers = SimFingers(plant, serial.emulator.max_opening)
    return made


def loopback_config(config: RobotConfig, transport: LinkKind, directory: Path,
                    udp_port: int = 14600, camera_frames: int = 30) -> RobotConfig:
    """`config` with every link on loopback, as `make_emulators` then serves it: pty links named
    after the devices in `directory`, or UDP ports `udp_port`, `udp_port` + 1, ...; and the
    camera on a synthetic RGB-D sequence written to `directory`/camera."""
    directory = Path(directory)
    overrides: dict = {}
    for index, device in enumerate(DEVICES):
        overrides[f"serial.{device}.port"] = (str(directory / device) if transport == "pty"
                                              else f"udpout:127.0.0.1:{udp_port + index}")
    if camera_frames:
        frames = synthetic_frames(config.camera.width, config.camera.height, camera_frames,
                                  np.deg2rad(config.camera.fovy_deg))
        overrides["serial.camera.sequence"] = str(write_sequence(directory / "camera", frames))
    return replace(config, overrides)
