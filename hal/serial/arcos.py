"""The Pioneer ARCOS client-server protocol: packets, commands, standard SIPs, and the host link.

A packet is 0xFA 0xFB, a byte count (data + 2), the data, and a 16-bit checksum sent high byte
first: the sum of the data taken as big-endian byte pairs, an odd last byte XORed in. Client
commands are a command number, optionally an argument type and a 2-byte little-endian value.
"""

from __future__ import annotations

import math
import struct
import time
from dataclasses import dataclass

from .endpoint import FrameCounters
from .faults import Framing
from .link import DeviceLink
from .transport import Transport

HEADER = b"\xfa\xfb"
ARG_INT, ARG_NEGATIVE_INT = 0x3B, 0x1B
# Client command numbers. 0-2 are SYNC0-SYNC2 during the handshake; once open, 0 is PULSE (the
# keep-alive), 1 OPEN and 2 CLOSE.
SYNC = (0, 1, 2)
PULSE, OPEN, CLOSE, ENABLE, VEL, RVEL, STOP, E_STOP = 0, 1, 2, 4, 11, 21, 29, 55
OPEN_COMMANDS = {PULSE: "PULSE", OPEN: "OPEN", CLOSE: "CLOSE", ENABLE: "ENABLE", VEL: "VEL",
                 RVEL: "RVEL", STOP: "STOP", E_STOP: "E_STOP"}
SIP_STOPPED, SIP_MOVING = 0x32, 0x33
ANGLE_UNIT = 2 * math.pi / 4096  # rad per THPOS unit
POSITION_WRAP = 1 << 15  # XPOS and YPOS are 15-bit millimetre counters
SIP_FORMAT = struct.Struct("<BHHhhhBHhHBB")
ROBOT_NAME = (b"vigil", b"Pioneer", b"p3dx-sh")
ARCOS_FRAMING = Framing(HEADER, 3, lambda h: 3 + h[2], lambda frame: len(frame) - 1)


def checksum(data: bytes) -> int:
    total = 0
    for i in range(0, len(data) - 1, 2):
        total = (total + (data[i] << 8 | data[i + 1])) & 0xFFFF
    return total ^ data[-1] if len(data) % 2 else total


def packet(data: bytes) -> bytes:
    c = checksum(data)
    return HEADER + bytes([len(data) + 2]) + data + bytes([c >> 8, c & 0xFF])


def command(number: int, argument: int | None = None) -> bytes:
    """A client command packet; integer arguments are clamped to the 15-bit magnitude ARCOS takes."""
    if argument is None:
        return packet(bytes([number]))
    kind = ARG_INT if argument >= 0 else ARG_NEGATIVE_INT
    return packet(bytes([number, kind]) + struct.pack("<H", min(abs(int(argument)), 0x7FFF)))


def argument(data: bytes) -> int:
    """The signed integer argument of a command packet's data (0 without one)."""
    if len(data) < 4:
        return 0
    value = struct.unpack_from("<H", data, 2)[0]
    return -value if data[1] == ARG_NEGATIVE_INT else value


@dataclass(frozen=True)
class Sip:
    """The fields of a standard server information packet this backend uses."""

    moving: bool
    x_mm: int  # 15-bit wrapping counter
    y_mm: int
    heading: int  # ANGLE_UNIT steps, counter-clockwise
    left_mm_s: int
    right_mm_s: int
    battery_dv: int = 130

    def encode(self) -> bytes:
        return SIP_FORMAT.pack(SIP_MOVING if self.moving else SIP_STOPPED, self.x_mm % POSITION_WRAP,
                               self.y_mm % POSITION_WRAP, self.heading, self.left_mm_s, self.right_mm_s,
                               self.battery_dv, 0, 0, 0, 0, 0)

    @classmethod
    def decode(cls, data: bytes) -> Sip:
        kind, x, y, heading, left, right, battery, *_ = SIP_FORMAT.unpack_from(data)
        return cls(kind == SIP_MOVING, x, y, heading, left, right, battery)


@dataclass(frozen=True)
class ArcosPacket:
    kind: str  # SIP, SYNC0/1/2 (replies); a command name (client packets)
    data: bytes
    received: float


class ArcosCodec:
    """ARCOS packets on a transport; `client=True` on the host (it parses replies and SIPs)."""

    def __init__(self, transport: Transport, client: bool) -> None:
        self.transport = transport
        self.client = client
        self.counters = FrameCounters()
        self._buffer = bytearray()

    def send(self, frame: bytes) -> None:
        self.transport.write(frame)
        self.counters.sent += 1

    def receive(self, timeout: float) -> list[ArcosPacket]:
        data = self.transport.read(timeout)
        return self.parse(data) if data else []

    def parse(self, data: bytes) -> list[ArcosPacket]:
        self._buffer.extend(data)
        packets = []
        while True:
            start = self._buffer.find(HEADER)
            if start < 0:
                self._junk(len(self._buffer) - (1 if self._buffer.endswith(HEADER[:1]) else 0))
                return packets
            self._junk(start)
            if len(self._buffer) < 3:
                return packets
            size = 3 + self._buffer[2]
            if self._buffer[2] < 3:
                self._junk(2)
                continue
            if len(self._buffer) < size:
                return packets
            frame = bytes(self._buffer[:size])
            body, sent_sum = frame[3:-2], frame[-2] << 8 | frame[-1]
            if checksum(body) != sent_sum:  # damaged, or cut short: resynchronise on the next header
                self.counters.bad_crc += 1
                resync = self._buffer.find(HEADER, 2)
                del self._buffer[:resync if resync > 0 else len(self._buffer)]
                continue
            del self._buffer[:size]
            self.counters.received += 1
            packets.append(ArcosPacket(self._kind(body), body, time.monotonic()))

    def _junk(self, count: int) -> None:
        if count > 0:
            self.counters.bad_frames += 1
            del self._buffer[:count]

    def _kind(self, body: bytes) -> str:
        if self.client:
            return "SIP" if body[0] & 0xF0 == 0x30 else f"SYNC{body[0]}"
        return "COMMAND"  # what a command number means depends on the server's state


class ArcosLink(DeviceLink):
    """Host side: SYNC0-SYNC2 then OPEN and ENABLE on every (re)opened port, PULSE as keep-alive;
    the robot's SIPs (every 100 ms) show it is alive."""

    alive_kind = "SIP"

    def __init__(self, device: str, config, on_tick=None, on_lost=None) -> None:
        super().__init__(device, config, "SIP", on_tick, on_lost)

    def _make_codec(self, transport: Transport) -> ArcosCodec:
        return ArcosCodec(transport, client=True)

    def _keepalive(self) -> bytes:
        return command(PULSE)

    def _classify(self, message: ArcosPacket) -> str:
        return message.kind

    def _on_open(self) -> None:
        """CLOSE first, in case the robot is still open from an earlier connection."""
        self._codec.send(command(CLOSE))
        for number in SYNC:
            self._codec.send(command(number))
            deadline = time.monotonic() + self.config.reply_timeout
            while not any(p.kind == f"SYNC{number}" for p in self._codec.receive(self.config.poll_period)):
                if time.monotonic() > deadline:
                    raise OSError(f"no SYNC{number} echo within {self.config.reply_timeout:.2f} s")
        self._codec.send(command(OPEN))
        self._codec.send(command(ENABLE, 1))
