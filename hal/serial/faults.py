"""Link faults injected on a device's side of a link, for the fault matrix and `vigil bench hil`."""

from __future__ import annotations

from enum import StrEnum

from .transport import Transport

MAVLINK2_MARKER = 0xFD
HEADER_LEN = 10
CRC_LEN = 2
SIGNATURE_LEN = 13


class Fault(StrEnum):
    NOMINAL = "nominal"
    CORRUPT_CRC = "corrupted_crc"  # every frame's checksum is damaged, both ways
    TRUNCATE = "truncated_frames"  # every frame loses its second half, both ways
    SILENT = "silent_device"  # the device stops transmitting (it still hears)
    DISCONNECT = "disconnect"  # the device's port goes away (pty hung up, UDP socket closed)
    BAD_SIGNATURE = "bad_signature"  # the device holds a different signing key


def split_frames(buffer: bytearray) -> tuple[list[bytes], bytearray]:
    """Cut a byte stream into MAVLink 2 frames and stretches of other bytes; keeps the incomplete tail."""
    pieces: list[bytes] = []
    i = 0
    while i < len(buffer):
        if buffer[i] != MAVLINK2_MARKER:
            j = buffer.find(MAVLINK2_MARKER, i)
            j = len(buffer) if j < 0 else j
            pieces.append(bytes(buffer[i:j]))
            i = j
            continue
        if len(buffer) - i < 3:
            break
        size = HEADER_LEN + buffer[i + 1] + CRC_LEN + (SIGNATURE_LEN if buffer[i + 2] & 1 else 0)
        if len(buffer) - i < size:
            break
        pieces.append(bytes(buffer[i:i + size]))
        i += size
    return pieces, buffer[i:]


def damage(frame: bytes, fault: Fault) -> bytes:
    """The frame as the fault delivers it (other bytes pass unchanged)."""
    if not frame or frame[0] != MAVLINK2_MARKER:
        return frame
    if fault is Fault.CORRUPT_CRC:
        crc_at = HEADER_LEN + frame[1]
        return frame[:crc_at] + bytes([frame[crc_at] ^ 0xFF]) + frame[crc_at + 1:]
    if fault is Fault.TRUNCATE:
        return frame[:len(frame) // 2]
    return frame


class FaultyTransport(Transport):
    """Wraps a transport and applies the current `fault` to the frames in both directions."""

    def __init__(self, inner: Transport) -> None:
        self.inner = inner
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
        pieces, rest = split_frames(pending)
        self._pending[direction] = rest
        frames = sum(1 for p in pieces if p and p[0] == MAVLINK2_MARKER)
        self.damaged += frames
        return b"".join(damage(p, self.fault) for p in pieces)
