"""Kinematic PTU-46 behind its ASCII command set (echo and verbose feedback at power-up)."""

from __future__ import annotations

from ...errors import HardwareError
from ..config import EmulatorConfig, PanTiltLinkConfig
from ..ptu46 import TOKEN, Ptu46DeviceCodec
from ..transport import Transport
from .device import DeviceEmulator
from .motion import Slew

RESOLUTION = 185.1428  # arc-seconds per position step (PTU-46-17.5)
LIMITS = {"P": (-3090, 3090), "T": (-914, 604)}  # position steps: +/-158.9 deg, -47..+31 deg
AXIS_NAMES = {"P": "Pan", "T": "Tilt"}
DEFAULT_SPEED = 1000  # position steps per second


class Ptu46Emulator(DeviceEmulator):
    """A PTU-46: replies to every token; keeps going if the host falls silent, as the unit does."""

    keepalive_kind = ""  # every token is a command
    halts_on_host_loss = False

    def __init__(self, link: PanTiltLinkConfig, emulator: EmulatorConfig, name: str = "pan_tilt") -> None:
        super().__init__(name, link, emulator)
        self.axes = {axis: Slew([0.0], DEFAULT_SPEED) for axis in AXIS_NAMES}
        self.echo, self.terse = True, False

    def _make_codec(self, transport: Transport) -> Ptu46DeviceCodec:
        return Ptu46DeviceCodec(transport)

    def _classify(self, message: str) -> str:
        return message.upper()

    def _set_wrong_key(self, wrong: bool) -> None:
        if wrong:
            raise HardwareError(self.name, "the PTU-46 has no signing, so no bad-signature fault")

    def handle(self, kind: str, message: str, now: float) -> None:
        if self.echo:
            self.send(message + " ")
        self.send(self._reply(kind) + "\r\n")

    def _reply(self, token: str) -> str:
        match = TOKEN.match(token)
        if match is None:
            return f"! Illegal command: {token}"
        letters, value = match.groups()
        flags = {"ED": ("echo", False), "EE": ("echo", True), "FT": ("terse", True), "FV": ("terse", False)}
        if letters in flags and value is None:
            setattr(self, *flags[letters])
            return "*"
        if letters == "H":
            self.halt("halt command", 0.0)
            return "*"
        axis, what = letters[:1], letters[1:]
        if axis not in AXIS_NAMES or what not in ("P", "S", "R", "N", "X"):
            return f"! Illegal command: {token}"
        slew, low_high = self.axes[axis], LIMITS[axis]
        if value is None:
            reading = {"P": round(float(slew.position[0])), "S": round(slew.speed), "R": RESOLUTION,
                       "N": low_high[0], "X": low_high[1]}[what]
            return f"* {reading}" if self.terse else f"* Current {AXIS_NAMES[axis]} {what} is {reading}"
        number = int(value)
        if what == "P":
            if not low_high[0] <= number <= low_high[1]:
                side = "Maximum" if number > low_high[1] else "Minimum"
                bound = low_high[1] if number > low_high[1] else low_high[0]
                return f"! {side} allowable {AXIS_NAMES[axis]} position is {bound}"
            slew.target[:] = number
            return "*"
        if what == "S" and number > 0:
            slew.speed = number
            return "*"
        return f"! Illegal argument: {token}"

    def halt(self, reason: str, now: float) -> None:
        for slew in self.axes.values():
            slew.hold()

    def step(self, dt: float, now: float) -> None:
        for slew in self.axes.values():
            slew.step(dt)

    def telemetry(self, now: float) -> list:
        return []  # the unit only answers
