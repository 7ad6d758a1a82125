"""Host side of one device link: a worker thread for keep-alives, link-lost detection,
reconnection with back-off, replies in a bounded queue and the latest telemetry; the MAVLink
flavour adds heartbeats, signing and COMMAND_LONG."""

from __future__ import annotations

import logging
import threading
import time
from abc import ABC, abstractmethod
from collections import deque
from collections.abc import Callable
from types import ModuleType
from typing import Any, Protocol

from ..errors import CommunicationError, DeviceLostError
from .config import LinkConfig
from .endpoint import FrameCounters, MavEndpoint
from .transport import Transport, open_transport

log = logging.getLogger(__name__)

MAV_TYPE_GCS = 6
MAV_AUTOPILOT_INVALID = 8
MAV_RESULT_ACCEPTED = 0


class Codec(Protocol):
    """Framing of one protocol on an open transport."""

    transport: Transport
    counters: FrameCounters

    def send(self, message: Any) -> None: ...

    def receive(self, timeout: float) -> list: ...


class DeviceLink(ABC):
    """One device's link. `on_tick` runs on the worker every poll period while the link is healthy;
    `on_lost` runs once each time the link is lost (keep-alive or telemetry too old, or I/O failed).

    The link is healthy while `alive_kind` (the device's heartbeat) is fresh, and `telemetry`
    too once it has been seen on the current connection.
    """

    alive_kind: str
    reply_kinds: tuple[str, ...] = ()

    def __init__(self, device: str, config: LinkConfig, telemetry: str,
                 on_tick: Callable[[], None] | None = None,
                 on_lost: Callable[[str], None] | None = None) -> None:
        self.device, self.config = device, config
        self.telemetry = telemetry
        self._on_tick, self._on_lost = on_tick, on_lost
        self._codec: Codec | None = None
        self._latest: dict[str, tuple[float, object]] = {}
        self._replies: deque = deque(maxlen=config.queue_size)
        self._changed = threading.Condition()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._healthy = False
        self._fault = "not connected"
        self.counters = FrameCounters()  # totals of the connections already closed
        self.reconnects = 0

    @abstractmethod
    def _make_codec(self, transport: Transport) -> Codec: ...

    @abstractmethod
    def _keepalive(self) -> Any | None:
        """The message sent every heartbeat period (None: nothing)."""

    @abstractmethod
    def _classify(self, message: Any) -> str | None:
        """The kind of a received message, or None to ignore it."""

    @abstractmethod
    def _on_open(self) -> None:
        """Runs on each (re)opened port before anything else is sent: a handshake, if any."""

    # lifecycle -----------------------------------------------------------------------------

    def open(self) -> None:
        """Open the port and start the worker; waits for the device's first heartbeat."""
        self._open_endpoint()
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name=f"{self.device}-link", daemon=True)
        self._thread.start()
        try:
            self.wait_for(lambda: self._healthy, self.config.connect_timeout,
                          f"first {self.alive_kind} from {self.config.port}")
        except DeviceLostError:
            self.close()
            raise

    def close(self) -> None:
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=1.0)
        self._thread = None
        self._close_endpoint()
        self._healthy, self._fault = False, "closed"

    # state ---------------------------------------------------------------------------------

    @property
    def healthy(self) -> bool:
        return self._healthy

    @property
    def worker_alive(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def require_healthy(self) -> None:
        """Raise DeviceLostError naming the device, the port and the fault when the link is down."""
        if not self._healthy:
            raise self.down_error()

    def down_error(self) -> DeviceLostError:
        """What a lost link reports: the device, the port, the fault and the frame counters."""
        return DeviceLostError(self.device, f"link to {self.config.port} is down: {self._fault} "
                               f"({self.describe_counters()})")

    def frame_counters(self) -> FrameCounters:
        """Totals over every connection, the open one included."""
        codec = self._codec
        return self.counters + codec.counters if codec is not None else self.counters

    def describe_counters(self) -> str:
        c = self.frame_counters()
        return (f"{c.bad_crc} bad CRC, {c.bad_frames} bad frames, "
                f"{c.rejected_signature} rejected signatures, {self.reconnects} reconnects")

    def age(self, message_type: str) -> float:
        """Seconds since the last accepted `message_type` (infinite if none yet)."""
        entry = self._latest.get(message_type)
        return time.monotonic() - entry[0] if entry else float("inf")

    def received_after(self, message_type: str, since: float):
        """The newest `message_type` if it arrived after monotonic time `since`, else None."""
        entry = self._latest.get(message_type)
        return entry[1] if entry and entry[0] > since else None

    def latest(self, message_type: str, timeout: float | None = None):
        """The newest accepted `message_type`, waiting up to `timeout` (reply_timeout) for the first."""
        self.wait_for(lambda: message_type in self._latest,
                      self.config.reply_timeout if timeout is None else timeout, message_type)
        return self._latest[message_type][1]

    def wait_for(self, done: Callable[[], bool], timeout: float, what: str) -> None:
        deadline = time.monotonic() + timeout
        with self._changed:
            while not done():
                left = deadline - time.monotonic()
                if left <= 0:  # the device does not answer
                    raise DeviceLostError(
                        self.device, f"no {what} within {timeout:.2f} s on {self.config.port} "
                        f"({self._fault if not self._healthy else 'link up'}; "
                        f"{self.describe_counters()})")
                self._changed.wait(left)

    # sending -------------------------------------------------------------------------------

    def send(self, message) -> None:
        """Send one message; DeviceLostError when the port is closed or failing."""
        codec = self._codec
        if codec is None:
            raise DeviceLostError(self.device, f"port {self.config.port} is not open: {self._fault}")
        try:
            codec.send(message)
        except OSError as exc:
            raise DeviceLostError(self.device, f"write to {self.config.port} failed: {exc}") from exc

    def try_send(self, message) -> bool:
        """Best-effort send for stop commands: never raises, says whether it went out."""
        try:
            self.send(message)
        except CommunicationError:
            return False
        return True

    # worker --------------------------------------------------------------------------------

    def _open_endpoint(self) -> None:
        try:
            transport = open_transport(self.config.port, self.config.baud)
        except (OSError, ValueError) as exc:
            self._fault = f"cannot open {self.config.port}: {exc}"
            raise DeviceLostError(self.device, self._fault) from exc
        self._codec = self._make_codec(transport)
        self._latest.clear()
        try:
            self._on_open()
        except OSError as exc:
            self._close_endpoint()
            self._fault = f"handshake on {self.config.port} failed: {exc}"
            raise DeviceLostError(self.device, self._fault) from exc

    def _close_endpoint(self) -> None:
        codec, self._codec = self._codec, None
        if codec is not None:
            self.counters = self.counters + codec.counters
            codec.transport.close()

    def _run(self) -> None:
        next_heartbeat = 0.0
        backoff = self.config.reconnect_backoff[0]
        while not self._stop.is_set():
            if self._codec is None:
                if self._stop.wait(backoff):
                    return
                try:
                    self._open_endpoint()
                    self.reconnects += 1
                    backoff = self.config.reconnect_backoff[0]
                except CommunicationError:
                    backoff = min(2 * backoff, self.config.reconnect_backoff[1])
                continue
            try:
                messages = self._codec.receive(self.config.poll_period)
                now = time.monotonic()
                if now >= next_heartbeat:
                    keepalive = self._keepalive()
                    if keepalive is not None:
                        self._codec.send(keepalive)
                    next_heartbeat = now + self.config.heartbeat_period
            except OSError as exc:
                self._lose(f"I/O error on {self.config.port}: {exc}")
                self._close_endpoint()
                continue
            self._dispatch(messages, now)
            self._check_health(now)
            if self._healthy and self._on_tick is not None:
                self._on_tick()

    def _dispatch(self, messages: list, now: float) -> None:
        if not messages:
            return
        with self._changed:
            for message in messages:
                kind = self._classify(message)
                if kind is None:
                    continue
                self._latest[kind] = (now, message)
                if kind in self.reply_kinds:
                    self._replies.append(message)
            self._changed.notify_all()

    def _check_health(self, now: float) -> None:
        # Telemetry counts once it has been seen on this connection; keep-alives always do.
        stale = [kind for kind in dict.fromkeys((self.alive_kind, self.telemetry))
                 if self.age(kind) > self.config.link_timeout
                 and (kind == self.alive_kind or kind in self._latest)]
        if not stale:
            if not self._healthy:
                log.info("%s: link to %s is up", self.device, self.config.port)
                with self._changed:
                    self._healthy = True
                    self._changed.notify_all()
        elif self._healthy:
            self._lose(f"no {' or '.join(stale)} for more than {self.config.link_timeout:.2f} s")

    def _lose(self, reason: str) -> None:
        was_healthy = self._healthy
        self._healthy, self._fault = False, reason
        if was_healthy:
            log.warning("%s: link lost: %s", self.device, reason)
            if self._on_lost is not None:
                self._on_lost(reason)


class MavlinkLink(DeviceLink):
    """MAVLink 2 link: heartbeats both ways, optional signing, COMMAND_LONG with COMMAND_ACK."""

    alive_kind = "HEARTBEAT"
    reply_kinds = ("COMMAND_ACK",)

    def __init__(self, device: str, config: LinkConfig, dialect: ModuleType, telemetry: str,
                 key: bytes | None = None, link_id: int = 0,
                 on_tick: Callable[[], None] | None = None,
                 on_lost: Callable[[str], None] | None = None) -> None:
        super().__init__(device, config, telemetry, on_tick, on_lost)
        self.dialect = dialect
        self._key, self._link_id = key, link_id

    def _make_codec(self, transport: Transport) -> MavEndpoint:
        return MavEndpoint(self.dialect, transport, self.config.system_id, self.config.component_id,
                           self._key, self._link_id)

    def _keepalive(self):
        return self.dialect.MAVLink_heartbeat_message(MAV_TYPE_GCS, MAV_AUTOPILOT_INVALID, 0, 0, 0, 3)

    def _classify(self, message) -> str | None:
        return message.get_type() if message.get_srcSystem() == self.config.target_system else None

    def _on_open(self) -> None:
        """No handshake: the device's heartbeats bring the link up."""

    def command_message(self, command: int, *params: float):
        """COMMAND_LONG to this link's device; missing params are 0."""
        values = (list(params) + [0.0] * 7)[:7]
        return self.dialect.MAVLink_command_long_message(
            self.config.target_system, self.config.target_component, command, 0, *values)

    def command_long(self, command: int, *params: float) -> None:
        """Send COMMAND_LONG and wait for its COMMAND_ACK; raise when refused or unanswered."""
        self.require_healthy()
        with self._changed:
            self._replies.clear()
        self.send(self.command_message(command, *params))
        ack = []

        def acked() -> bool:
            ack.extend(r for r in self._replies if r.command == command)
            return bool(ack)

        self.wait_for(acked, self.config.reply_timeout, f"COMMAND_ACK for command {command}")
        if ack[0].result != MAV_RESULT_ACCEPTED:
            raise CommunicationError(self.device, f"command {command} refused with MAV_RESULT "
                                     f"{ack[0].result} by {self.config.port}")
