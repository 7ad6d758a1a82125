"""MAVLink 2 framing over a transport: encoding, parsing, signing and frame counters."""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

from vigil.config import ConfigError

from .transport import Transport

SIGNING_EPOCH = 1420070400  # 2015-01-01 UTC, MAVLink signing timestamps count 10 us from here
HEARTBEAT_ID = 0


def read_signing_key(path: Path) -> bytes:
    """A 32-byte MAVLink signing key from a file of 32 raw bytes or 64 hex digits."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise ConfigError(f"signing_key_file: cannot read {path}: {exc.strerror}") from None
    text = data.strip()
    if len(text) == 64:
        try:
            return bytes.fromhex(text.decode("ascii"))
        except (UnicodeDecodeError, ValueError):
            pass
    if len(data) == 32:
        return data
    raise ConfigError(f"signing_key_file: {path} must hold 32 raw bytes or 64 hex digits")


def signing_timestamp() -> int:
    return int((time.time() - SIGNING_EPOCH) * 100_000)


@dataclass
class FrameCounters:
    """Frames seen on one endpoint since it was made."""

    sent: int = 0
    received: int = 0
    bad_crc: int = 0  # checksum failures
    bad_frames: int = 0  # other framing errors: bad prefix, length, truncation
    rejected_signature: int = 0  # unsigned or wrongly signed frames refused

    def as_dict(self) -> dict[str, int]:
        return dict(vars(self))

    def __add__(self, other: FrameCounters) -> FrameCounters:
        return FrameCounters(**{k: v + getattr(other, k) for k, v in vars(self).items()})


class MavEndpoint:
    """Encodes and sends messages, and parses received bytes into accepted messages."""

    def __init__(self, dialect: ModuleType, transport: Transport, system_id: int,
                 component_id: int, key: bytes | None = None, link_id: int = 0) -> None:
        self.dialect = dialect
        self.transport = transport
        self.counters = FrameCounters()
        self._lock = threading.Lock()
        self.mav = dialect.MAVLink(self, srcSystem=system_id, srcComponent=component_id)
        self.mav.robust_parsing = True
        self.set_key(key, link_id)

    def set_key(self, key: bytes | None, link_id: int = 0) -> None:
        """Sign outgoing frames with `key` and accept only frames signed with it (or heartbeats)."""
        signing = self.mav.signing
        signing.secret_key = key
        signing.sign_outgoing = key is not None
        signing.link_id = link_id
        signing.timestamp = max(signing.timestamp, signing_timestamp())
        signing.allow_unsigned_callback = (lambda _mav, msg_id: msg_id == HEARTBEAT_ID) if key else None

    def write(self, data: bytes) -> None:
        """File interface for pymavlink: frames go straight to the transport."""
        self.transport.write(data)

    def send(self, message) -> None:
        with self._lock:
            self.mav.send(message)
            self.counters.sent += 1

    def receive(self, timeout: float) -> list:
        """Messages accepted from the bytes that arrive within `timeout` (may be empty)."""
        data = self.transport.read(timeout)
        return self.parse(data) if data else []

    def parse(self, data: bytes) -> list:
        rejected_before = self.mav.signing.reject_count
        accepted = []
        for message in self.mav.parse_buffer(data) or []:
            if message.get_type() != "BAD_DATA":
                self.counters.received += 1
                accepted.append(message)
            elif "CRC" in message.reason:
                self.counters.bad_crc += 1
            elif "signature" not in message.reason:
                self.counters.bad_frames += 1
        self.counters.rejected_signature += self.mav.signing.reject_count - rejected_before
        return accepted
