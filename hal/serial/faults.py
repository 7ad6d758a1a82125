"""Link faults injected on a device's side of a link, for the fault matrix and `vigil bench hil`."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum

from .endpoint import V2_HEADER_LEN, V2_MARKER, frame_size
from .transport import Transport


class Fault(StrEnum):
    NOMINAL = "nominal"
    CORRUPT_CRC = "corrupted_crc"  # every frame's checksum is damaged, both ways
    TRUNCATE = "truncated_frames"  # every frame loses its second half, both ways
    SILENT = "silent_device"  # the device stops transmitting (it still hears)
    DISCONNECT = "disconnect"  # the device's port goes away (pty hung up, UDP socket closed)
    BAD_SIGNATURE = "bad_signature"  # the device holds a different signing key


@dataclass(frozen=True)
class Framing:
    """Where a protocol's frames start, how long they are and where their checksum lies."""

    marker: bytes
    header: int  # bytes needed to know a frame's size
    size: Callable[[bytes], int]  # frame size from its first `header` bytes, 0 if they start none
    checksum_at: Callable[[bytes], int]  # index of a checksum byte in a whole frame


MAVLINK2 = Framing(bytes([V2_MARKER]), 3, frame_size, lambda frame: V2_HEADER_LEN + frame[1])


def split_frames(buffer: bytearray, framing: Framing = MAVLINK2) -> tuple[list[bytes], bytearray]:
    """Cut a byte stream into frames and stretches of other bytes; keeps the incomplete tail."""
    pieces: list[bytes] = []
    i = 0
    while i < len(buffer):
        framed = buffer.startswith(framing.marker, i)
        if framed and len(buffer) - i < framing.header:
            break
        size = framing.size(bytes(buffer[i:i + framing.header])) if framed else 0
        if not size:  # other bytes, or a marker whose header starts no frame, up to the next marker
            j = buffer.find(framing.marker, i + 1)
            j = len(buffer) if j < 0 else j
            pieces.append(bytes(buffer[i:j]))
            i = j
            continue
        if len(buffer) - i < size:
            break
        pieces.append(bytes(buffer[i:i + size]))
        i += size
    return pieces, buffer[i:]


def damage(frame: bytes, fault: Fault, framing: Framing = MAVLINK2) -> bytes:
    """The frame as the fault delivers it (other bytes pass unchanged)."""
    if not frame.startswith(framing.marker):
        return frame
    if fault is Fault.CORRUPT_CRC:
        at = framing.checksum_at(frame)
        return frame[:at] + bytes([frame[at] ^ 0xFF]) + frame[at + 1:]
    if fault is Fault.TRUNCATE:
        return frame[:len(frame) // 2]
    return frame


class FaultyTransport(Transport):
    """Wraps a transport and applies the current `fault` to the frames in both directions."""

    def __init__(self, inner: Transport, framing: Framing = MAVLINK2) -> None:
        self.inner = inner
        self.framing = framing
        self.name = inner.name
        self.fault = Fault.NOMINAL
        self.damaged = 0  # frames damaged or dropped so far
        self._pending = {"in": bytearray(), "out": bytearray()}

    def read(self, timeout: float) -> bytes:
        return self._filter("in", self.inner.read(timeout))

    def write(self, data: bytes) -> None:
        if self.fault is Fault.SILENT:
            self.damaged += 1
            return
        data = self._filter("out", data)
        if data:
            self.inner.write(data)

    def close(self) -> None:
        self.inner.close()

    def _filter(self, direction: str, data: bytes) -> bytes:
        pending = self._pending[direction]
        if self.fault not in (Fault.CORRUPT_CRC, Fault.TRUNCATE):
            out = bytes(pending) + data
            pending.clear()
            return out
        pending.extend(data)
        pieces, rest = split_frames(pending, self.framing)
        self._pending[direction] = rest
        self.damaged += sum(1 for p in pieces if p.startswith(self.framing.marker))
        return b"".join(damage(p, self.fault, self.framing) for p in pieces)
