"""Native driver for the paper's PTU-46 pan-tilt unit over its ASCII command set."""

from __future__ import annotations

import math

import numpy as np

from ..config import PanTiltConfig
from ..errors import HardwareError
from ..interfaces import Clock, PanTilt
from .config import PanTiltLinkConfig
from .ptu46 import Ptu46Link

ARC_SECONDS = math.pi / (180 * 3600)  # rad per arc-second


class Ptu46PanTilt(PanTilt):
    """PP/TP position targets in resolution steps (read with PR/TR on connect), PS/TS speeds, H to
    halt; angles from position queries. Positive pan turns left and positive tilt looks up, as the
    unit is mounted on this robot. The unit has no link watchdog: on a lost link the driver sends
    H, which stops it if it still hears, and goes to FAULT until reconnect()."""

    def __init__(self, name: str, clock: Clock, config: PanTiltConfig, link: PanTiltLinkConfig,
                 poll_period: float = 0.01) -> None:
        super().__init__(name, clock, config, poll_period)
        self.link_config = link
        self.link = Ptu46Link(name, link, on_lost=self._on_lost)
        self._step = (0.0, 0.0)  # rad per position step, pan and tilt

    def _connect(self) -> None:
        self.link.open()
        self._step = (self.link.query("PR").value * ARC_SECONDS, self.link.query("TR").value * ARC_SECONDS)
        for axis, (low_token, high_token), step, (low, high) in (
                ("pan", ("PN", "PX"), self._step[0], self.pan_limits),
                ("tilt", ("TN", "TX"), self._step[1], self.tilt_limits)):
            device_low = self.link.query(low_token).value * step
            device_high = self.link.query(high_token).value * step
            slack = np.deg2rad(self.config.tolerance_deg)
            if low < device_low - slack or high > device_high + slack:
                self.link.close()
                configured = f"[{np.rad2deg(low):.1f}, {np.rad2deg(high):.1f}]"
                unit = f"[{np.rad2deg(device_low):.1f}, {np.rad2deg(device_high):.1f}]"
                raise HardwareError(self.name, f"configured {axis} limits {configured} deg exceed the "
                                    f"unit's {unit} deg")
        speed = math.radians(self.link_config.speed_deg_s)
        self.link.command(f"PS{round(speed / self._step[0])}", f"TS{round(speed / self._step[1])}")

    def _disconnect(self) -> None:
        self.link.close()

    def _on_lost(self, reason: str) -> None:
        self._halt()
        self._link_lost(self.link.down_error())

    def _command_angles(self, pan: float, tilt: float) -> None:
        self.link.command(f"PP{round(pan / self._step[0])}", f"TP{round(tilt / self._step[1])}")

    def _read_angles(self) -> tuple[float, float]:
        return (self.link.latest("PP").value * self._step[0], self.link.latest("TP").value * self._step[1])

    def _halt(self) -> None:
        self.link.try_send("H")
