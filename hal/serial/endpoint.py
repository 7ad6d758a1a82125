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
V1_MARKER, V2_MARKER = 0xFE, 0xFD
V1_HEADER_LEN, V2_HEADER_LEN, CRC_LEN, SIGNATURE_LEN = 6, 10, 2, 13
IFLAG_SIGNED = 0x01


def frame_size(buffer: bytes | bytearray, at: int = 0) -> int | None:
    """Length of the MAVLink frame whose marker is at `at`: None until enough header bytes are
    in, 0 when the header cannot start a frame (unknown incompatibility flags)."""
    if buffer[at] == V1_MARKER:
        return V1_HEADER_LEN + buffer[at + 1] + CRC_LEN if len(buffer) - at >= 2 else None
    if len(buffer) - at < 3:
        return None
    length, flags = buffer[at + 1], buffer[at + 2]
    if flags & ~IFLAG_SIGNED:
        return 0
    return V2_HEADER_LEN + length + CRC_LEN + (SIGNATURE_LEN if flags & IFLAG_SIGNED else 0)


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


def _next_marker(buffer: bytearray, start: int) -> int:
    """Index of the first frame marker at or after `start`, or -1."""
    found = [i for i in (buffer.find(V2_MARKER, start), buffer.find(V1_MARKER, start)) if i >= 0]
    return min(found, default=-1)


class MavEndpoint:
    """Encodes and sends messages, and parses received bytes into accepted messages.

    Framing is done here rather than by pymavlink's parser, which skips a whole claimed frame
    length after a damaged one and can stay out of step with a periodic stream for good: after a
    damaged frame the search restarts one byte past its marker, so no intact frame is skipped.
    """

    def __init__(self, dialect: ModuleType, transport: Transport, system_id: int,
                 component_id: int, key: bytes | None = None, link_id: int = 0) -> None:
        self.dialect = dialect
        self.transport = transport
        self.counters = FrameCounters()
        self._lock = threading.Lock()
        self.mav = dialect.MAVLink(self, srcSystem=system_id, srcComponent=component_id)
        self._buffer = bytearray()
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
        """Messages accepted from `data` and the bytes held back from earlier calls."""
        buffer = self._buffer
        buffer.extend(data)
        accepted, i = [], 0
        while (i := _next_marker(buffer, i)) >= 0:
            size = frame_size(buffer, i)
            if size is None or len(buffer) - i < size:
                later = self._intact_after(buffer, i)
                if later is None:
                    break  # most likely a frame still arriving: wait for the rest
                self.counters.bad_frames += 1  # a stray marker claimed more bytes than came
                i = later
                continue
            if size == 0:  # a header no frame can have
                self.counters.bad_frames += 1
                message = None
            else:
                message = self._decode(buffer[i:i + size])
            if message is None:
                i += 1  # not a frame after all: look for one from the next byte on
                continue
            accepted.append(message)
            i += size
        del buffer[:len(buffer) if i < 0 else i]
        return accepted

    def _intact_after(self, buffer: bytearray, start: int) -> int | None:
        """Where the first whole frame with a good checksum after `start` begins, or None. Such
        a frame cannot lie inside one still arriving, so the marker at `start` was a stray one,
        and waiting on the length it claims would hold intact frames back."""
        i = start + 1
        while (i := _next_marker(buffer, i)) >= 0:
            size = frame_size(buffer, i)
            if size is None:
                return None
            if size and len(buffer) - i >= size and self._checksum_ok(buffer[i:i + size]):
                return i
            i += 1
        return None

    def _checksum_ok(self, frame: bytearray) -> bool:
        """Whether a whole frame's checksum matches its message's (without decoding it)."""
        v1 = frame[0] == V1_MARKER
        header = V1_HEADER_LEN if v1 else V2_HEADER_LEN
        msg_id = frame[5] if v1 else frame[7] | frame[8] << 8 | frame[9] << 16
        kind = self.dialect.mavlink_map.get(msg_id)
        if kind is None:
            return False
        end = header + frame[1]
        crc = self.dialect.x25crc(bytes(frame[1:end]) + bytes([kind.crc_extra])).crc
        return crc == frame[end] | frame[end + 1] << 8

    def _decode(self, frame: bytearray):
        """The accepted message in one whole frame, or None (counted as a bad frame unless it was a
        message this dialect does not know). A frame that fails its checksum or signature leaves
        the signing state as it was: pymavlink records a stream's timestamp before it checks the
        signature, and a forged one would lock the stream out."""
        signing = self.mav.signing
        streams, rejected_before = dict(signing.stream_timestamps), signing.reject_count
        try:
            message = self.mav.decode(frame)
        except self.dialect.MAVError as exc:
            message, reason = None, str(exc)
            if "CRC" in reason:
                self.counters.bad_crc += 1
            elif "signature" not in reason:
                self.counters.bad_frames += 1
        self.counters.rejected_signature += signing.reject_count - rejected_before
        if message is None or not getattr(message, "_signed", False):
            signing.stream_timestamps = streams
        if message is None or isinstance(message, self.dialect.MAVLink_unknown):
            return None
        self.counters.received += 1
        return message
