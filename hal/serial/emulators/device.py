"""The far side of one device link, as firmware would run it: commands, telemetry, a host-link
watchdog, and fault injection on its own port; the MAVLink flavour adds heartbeats and signing."""

from __future__ import annotations

import logging
import threading
import time
from abc import ABC, abstractmethod
from types import ModuleType
from typing import Any

from ..config import EmulatorConfig, LinkConfig
from ..endpoint import FrameCounters, MavEndpoint
from ..faults import MAVLINK2, Fault, FaultyTransport, Framing
from ..link import Codec
from ..transport import Transport, open_device_transport

log = logging.getLogger(__name__)

MAV_STATE_ACTIVE = 4
MAV_AUTOPILOT_GENERIC = 0
WRONG_KEY = bytes(range(32))  # what a device holding another network's key would sign with


class DeviceEmulator(ABC):
    """Runs a device's protocol on a worker thread; subclasses add kinematics and messages.

    Any accepted frame from the host shows it is alive; `halt()` runs when none has come for
    `link_timeout` (link-lost failsafe). `keepalive()` goes out every heartbeat period and
    `telemetry()` every telemetry period.
    """

    framing: Framing = MAVLINK2
    keepalive_kind = "HEARTBEAT"  # host messages that only show it is alive
    halts_on_host_loss = True  # False for devices that, like the PTU-46, have no such failsafe

    def __init__(self, name: str, link: LinkConfig, emulator: EmulatorConfig) -> None:
        self.name, self.link = name, link
        self.tick = 1.0 / emulator.tick_hz
        self.pace = emulator.emulate_line_rate
        self.telemetry_period = 1.0 / link.telemetry_hz
        self.fault = Fault.NOMINAL
        self.fault_at: float | None = None
        self.counters = FrameCounters()  # totals of the ports already closed
        self.damaged = 0
        self.host_seen = 0.0
        self.host_lost = True
        self._transport: FaultyTransport | None = None
        self._codec: Codec | None = None
        self._lock = threading.RLock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    # lifecycle ---------------------------------------------------------------------------

    def start(self) -> DeviceEmulator:
        self._open()
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name=f"{self.name}-emulator", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=1.0)
        with self._lock:
            self._close()

    def __enter__(self) -> DeviceEmulator:
        return self.start()

    def __exit__(self, *exc_info) -> None:
        self.stop()

    # faults ------------------------------------------------------------------------------

    def inject(self, fault: Fault) -> None:
        """Start `fault` now (NOMINAL clears it: the port reopens and the key is restored)."""
        with self._lock:
            self.fault = fault
            self.fault_at = time.monotonic()
            if fault is Fault.DISCONNECT:
                self._close()
                return
            if self._transport is None:
                self._open()
            self._transport.fault = fault
            self._set_wrong_key(fault is Fault.BAD_SIGNATURE)

    def clear_fault(self) -> None:
        self.inject(Fault.NOMINAL)

    @abstractmethod
    def _set_wrong_key(self, wrong: bool) -> None:
        """Hold another signing key, or the right one again."""

    # protocol ----------------------------------------------------------------------------

    def send(self, message: Any) -> None:
        codec = self._codec
        if codec is not None:
            try:
                codec.send(message)
            except OSError as exc:
                log.debug("%s: send failed: %s", self.name, exc)

    @abstractmethod
    def _make_codec(self, transport: Transport) -> Codec: ...

    @abstractmethod
    def _classify(self, message: Any) -> str | None:
        """The kind of a message from the host, or None to ignore it."""

    def keepalive(self, now: float) -> Any | None:
        """The device's heartbeat, sent every heartbeat period (None: nothing)."""
        return None

    @abstractmethod
    def handle(self, kind: str, message: Any, now: float) -> None:
        """Act on one accepted message from the host (keep-alives excluded)."""

    @abstractmethod
    def step(self, dt: float, now: float) -> None:
        """Advance the kinematics by `dt` and apply the device's own watchdogs."""

    @abstractmethod
    def telemetry(self, now: float) -> list:
        """Messages sent every telemetry period."""

    @abstractmethod
    def halt(self, reason: str, now: float) -> None:
        """Stop all motion (link lost, watchdog)."""

    def deadline(self) -> float:
        """Monotonic time of the next watchdog expiry, so the worker wakes for it exactly."""
        return float("inf")

    # worker ------------------------------------------------------------------------------

    def _open(self) -> None:
        transport = open_device_transport(self.link.port, self.link.baud, self.pace)
        self._transport = FaultyTransport(transport, self.framing)
        self._codec = self._make_codec(self._transport)

    def _close(self) -> None:
        transport, codec = self._transport, self._codec
        self._transport = self._codec = None
        if codec is not None:
            self.counters = self.counters + codec.counters
            self.damaged += transport.damaged
            transport.close()

    def frames_damaged(self) -> int:
        """Frames the injected faults damaged or swallowed so far."""
        with self._lock:
            return self.damaged + (self._transport.damaged if self._transport is not None else 0)

    def frame_counters(self) -> FrameCounters:
        """Totals including the port open now."""
        with self._lock:
            codec = self._codec
            return self.counters + codec.counters if codec is not None else self.counters

    def _run(self) -> None:
        last = time.monotonic()
        next_keepalive = next_telemetry = 0.0
        while not self._stop.is_set():
            with self._lock:
                codec = self._codec
            messages = []
            if codec is None:
                self._stop.wait(self.tick)
            else:
                try:
                    messages = codec.receive(min(self.tick, max(0.0, self.deadline() - time.monotonic())))
                except OSError as exc:
                    log.debug("%s: read failed: %s", self.name, exc)
                    self._stop.wait(self.tick)
            now = time.monotonic()
            with self._lock:
                for message in messages:
                    kind = self._classify(message)
                    if kind is None:
                        continue
                    self.host_seen, self.host_lost = now, False
                    if kind != self.keepalive_kind:
                        self.handle(kind, message, now)
                if not self.host_lost and now - self.host_seen > self.link.link_timeout:
                    self.host_lost = True
                    if self.halts_on_host_loss:
                        self.halt("host link lost", now)
                self.step(now - last, now)
                last = now
                if now >= next_keepalive:
                    keepalive = self.keepalive(now)
                    if keepalive is not None:
                        self.send(keepalive)
                    next_keepalive = now + self.link.heartbeat_period
                if now >= next_telemetry:
                    for message in self.telemetry(now):
                        self.send(message)
                    next_telemetry = now + self.telemetry_period


class MavlinkDeviceEmulator(DeviceEmulator):
    """A MAVLink 2 device: heartbeats, signing with the network key, COMMAND_ACK replies."""

    mav_type: int = 0  # MAV_TYPE sent in heartbeats

    def __init__(self, name: str, link: LinkConfig, dialect: ModuleType, emulator: EmulatorConfig,
                 key: bytes | None = None, link_id: int = 0) -> None:
        super().__init__(name, link, emulator)
        self.dialect = dialect
        self._key, self._link_id = key, link_id

    def _make_codec(self, transport: Transport) -> MavEndpoint:
        return MavEndpoint(self.dialect, transport, self.link.target_system, self.link.target_component,
                           self._key, self._link_id)

    def _classify(self, message) -> str | None:
        return message.get_type() if message.get_srcSystem() == self.link.system_id else None

    def _set_wrong_key(self, wrong: bool) -> None:
        self._codec.set_key(WRONG_KEY if wrong and self._key else self._key, self._link_id)

    def keepalive(self, now: float):
        return self.dialect.MAVLink_heartbeat_message(
            self.mav_type, MAV_AUTOPILOT_GENERIC, self.base_mode(), 0, MAV_STATE_ACTIVE, 3)

    def base_mode(self) -> int:
        """MAV_MODE_FLAG bits for heartbeats."""
        return 0

    def ack(self, command: int, result: int) -> None:
        self.send(self.dialect.MAVLink_command_ack_message(
            command, result, target_system=self.link.system_id, target_component=self.link.component_id))
