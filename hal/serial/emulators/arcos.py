"""Kinematic Pioneer 3-DX behind ARCOS: SYNC handshake, OPEN/CLOSE, ENABLE, VEL/RVEL, SIPs."""

from __future__ import annotations

import math

from ...errors import HardwareError
from ..arcos import (
    ANGLE_UNIT,
    ARCOS_FRAMING,
    CLOSE,
    OPEN,
    OPEN_COMMANDS,
    ROBOT_NAME,
    SYNC,
    ArcosCodec,
    ArcosPacket,
    Sip,
    argument,
    packet,
)
from ..config import BaseLinkConfig, EmulatorConfig
from ..transport import Transport
from .device import DeviceEmulator
from .motion import Unicycle

WHEEL_TRACK = 0.33  # m between the Pioneer 3-DX wheels, for the SIP's wheel speeds


class ArcosEmulator(DeviceEmulator):
    """An ARCOS server: SIPs every telemetry period once open; the `Unicycle` watchdog stops the
    base `command_timeout` after the last VEL or RVEL, and the base stops when the host goes
    quiet for `link_timeout`."""

    framing = ARCOS_FRAMING
    keepalive_kind = "PULSE"

    def __init__(self, link: BaseLinkConfig, emulator: EmulatorConfig, name: str = "base") -> None:
        super().__init__(name, link, emulator)
        self.body = Unicycle(link.command_timeout)
        self.synced = 0  # SYNC steps completed
        self.opened = False
        self.motors = False

    def _make_codec(self, transport: Transport) -> ArcosCodec:
        return ArcosCodec(transport, client=False)

    def _classify(self, message: ArcosPacket) -> str:
        number = message.data[0]
        if not self.opened and self.synced < len(SYNC) and number == SYNC[self.synced]:
            return f"SYNC{number}"
        if not self.opened and number != OPEN and number != CLOSE:
            return "IGNORED"  # ARCOS ignores commands before it is open
        return OPEN_COMMANDS.get(number, f"COMMAND_{number}")

    def _set_wrong_key(self, wrong: bool) -> None:
        if wrong:
            raise HardwareError(self.name, "ARCOS has no signing, so no bad-signature fault")

    def handle(self, kind: str, message: ArcosPacket, now: float) -> None:
        if kind.startswith("SYNC"):
            self.synced += 1
            reply = bytes([SYNC[self.synced - 1]])
            self.send(packet(reply + b"".join(n + b"\0" for n in ROBOT_NAME) if self.synced == 3 else reply))
        elif kind == "OPEN" and self.synced == len(SYNC):
            self.opened = True
        elif kind == "CLOSE":
            self.opened, self.synced, self.motors = False, 0, False
            self.halt("closed", now)
        elif kind == "ENABLE":
            self.motors = argument(message.data) != 0
            if not self.motors:
                self.halt("motors disabled", now)
        elif kind in ("STOP", "E_STOP"):
            self.halt(kind.lower(), now)
        elif kind in ("VEL", "RVEL") and self.motors:
            value = argument(message.data)
            if kind == "VEL":
                self.body.command(value / 1000.0, self.body.omega, now)
            else:
                self.body.command(self.body.v, math.radians(value), now)

    def halt(self, reason: str, now: float) -> None:
        self.body.set_motion(0.0, 0.0, now, reason)

    def deadline(self) -> float:
        return self.body.deadline()

    def step(self, dt: float, now: float) -> None:
        self.body.step(dt, now)

    def telemetry(self, now: float) -> list:
        if not self.opened:
            return []
        b = self.body
        left = round((b.v - b.omega * WHEEL_TRACK / 2) * 1000.0)
        right = round((b.v + b.omega * WHEEL_TRACK / 2) * 1000.0)
        sip = Sip(b.moving, round(b.x * 1000.0), round(b.y * 1000.0), round(b.yaw / ANGLE_UNIT), left, right)
        return [packet(sip.encode())]
