"""Native driver for the paper's Pioneer 3-DX base over ARCOS (pyserial or UDP)."""

from __future__ import annotations

import math
from collections.abc import Callable

from ..config import BaseConfig
from ..geometry import wrap_angle
from ..interfaces import Clock
from ..types import Odometry
from .arcos import ANGLE_UNIT, CLOSE, POSITION_WRAP, RVEL, VEL, ArcosLink, Sip, command
from .config import BaseLinkConfig
from .streaming_base import StreamingBase


class ArcosBase(StreamingBase):
    """VEL (mm/s) and RVEL (deg/s) streamed, with PULSE keep-alives; odometry from standard SIPs,
    whose 15-bit position counters are unwrapped SIP by SIP. ARCOS has no signing."""

    telemetry_kind = "SIP"

    def __init__(self, name: str, clock: Clock, config: BaseConfig, link: BaseLinkConfig,
                 poll_period: float = 0.01) -> None:
        super().__init__(name, clock, config, link, poll_period)
        self._last_sip = None
        self._position = [0.0, 0.0]  # unwrapped mm
        self._raw: tuple[int, int] | None = None

    def _make_link(self, on_tick: Callable[[], None], on_lost: Callable[[str], None]) -> ArcosLink:
        return ArcosLink(self.name, self.link_config, on_tick=on_tick, on_lost=on_lost)

    def _connect(self) -> None:
        self.link.open()  # SYNC handshake, OPEN, ENABLE, first SIP
        self._track()

    def _disconnect(self) -> None:
        if self.link.healthy:
            self.link.try_send(command(CLOSE))
        self.link.close()

    def _tick(self) -> None:
        self._track()
        super()._tick()

    def _track(self) -> None:
        """Fold the newest SIP's wrapping position counters into the unwrapped position."""
        packet = self.link.received_after("SIP", -math.inf)
        if packet is None or packet is self._last_sip:
            return
        self._last_sip = packet
        sip = Sip.decode(packet.data)
        if self._raw is not None:
            for axis, (new, old) in enumerate(zip((sip.x_mm, sip.y_mm), self._raw, strict=True)):
                self._position[axis] += (new - old + POSITION_WRAP // 2) % POSITION_WRAP - POSITION_WRAP // 2
        else:
            self._position = [float(sip.x_mm), float(sip.y_mm)]
        self._raw = (sip.x_mm, sip.y_mm)

    def _read_odometry(self) -> Odometry:
        packet = self.link.latest("SIP")
        self._track()
        sip = Sip.decode(packet.data)
        return Odometry(self._position[0] / 1000.0, self._position[1] / 1000.0,
                        wrap_angle(sip.heading * ANGLE_UNIT), packet.received)

    def _at_rest(self, telemetry) -> bool:
        sip = Sip.decode(telemetry.data)
        return not sip.moving and sip.left_mm_s == 0 and sip.right_mm_s == 0

    def setpoint_frames(self, v: float, omega: float) -> list:
        return [command(VEL, round(v * 1000.0)), command(RVEL, round(math.degrees(omega)))]
