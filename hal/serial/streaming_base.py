"""Differential bases whose device needs a steady stream of velocity commands (MAVLink, ARCOS)."""

from __future__ import annotations

import contextlib
import threading
import time
from abc import abstractmethod
from collections.abc import Callable

from ..config import BaseConfig
from ..errors import DeviceLostError
from ..interfaces import Clock, DifferentialBase
from .config import BaseLinkConfig
from .link import DeviceLink


class StreamingBase(DifferentialBase):
    """Streams the current (v, omega) setpoint at `setpoint_hz` while the link is healthy.

    The device stops by itself `command_timeout` after the last setpoint it accepted, so a
    crashed host, a cut cable or rejected frames all stop the base. When the link is lost the
    driver zeroes its setpoint and the base goes to FAULT; motion resumes only on a new command
    after reconnect(), once the link is back.
    """

    telemetry_kind: str  # the message that carries odometry

    def __init__(self, name: str, clock: Clock, config: BaseConfig, link: BaseLinkConfig,
                 poll_period: float = 0.01) -> None:
        super().__init__(name, clock, config, poll_period)
        self.link_config = link
        self.link = self._make_link(self._tick, self._on_lost)
        self._setpoint = (0.0, 0.0)
        self._setpoint_lock = threading.Lock()
        self._next_stream = 0.0

    @abstractmethod
    def _make_link(self, on_tick: Callable[[], None], on_lost: Callable[[str], None]) -> DeviceLink: ...

    @abstractmethod
    def setpoint_frames(self, v: float, omega: float) -> list:
        """The frames that command forward speed `v` (m/s) and yaw rate `omega` (rad/s, z up)."""

    @abstractmethod
    def _at_rest(self, telemetry) -> bool:
        """Whether an odometry message reports zero velocity."""

    def _command_velocity(self, v: float, omega: float) -> None:
        with self._setpoint_lock:
            self._setpoint = (v, omega)
        if v == 0.0 and omega == 0.0:
            self._stop_and_settle()
            return
        self.link.require_healthy()
        for frame in self.setpoint_frames(v, omega):
            self.link.send(frame)
        self._next_stream = time.monotonic() + 1.0 / self.link_config.setpoint_hz

    def _stop_and_settle(self) -> None:
        """Send a zero setpoint even on a bad link; on a good one, wait (briefly, without raising)
        for odometry taken at rest, so that odometry() right after stop() is final."""
        sent = time.monotonic()
        if not self._try_send_setpoint(0.0, 0.0) or not self.link.healthy:
            return

        def at_rest() -> bool:
            message = self.link.received_after(self.telemetry_kind, sent)
            return message is not None and self._at_rest(message)

        with contextlib.suppress(DeviceLostError):
            self.link.wait_for(at_rest, 3.0 / self.link_config.telemetry_hz,
                               f"{self.telemetry_kind} at rest")

    def _try_send_setpoint(self, v: float, omega: float) -> bool:
        return all([self.link.try_send(frame) for frame in self.setpoint_frames(v, omega)])

    def _tick(self) -> None:
        """Link worker tick: re-send the current setpoint at setpoint_hz."""
        now = time.monotonic()
        if now < self._next_stream:
            return
        self._next_stream = now + 1.0 / self.link_config.setpoint_hz
        with self._setpoint_lock:
            v, omega = self._setpoint
        self._try_send_setpoint(v, omega)

    def _on_lost(self, reason: str) -> None:
        with self._setpoint_lock:
            self._setpoint = (0.0, 0.0)
        self._try_send_setpoint(0.0, 0.0)
        self._link_lost(self.link.down_error())
