"""Byte transports for MAVLink and native links: serial ports (real or pseudo-terminal) and UDP."""

from __future__ import annotations

import contextlib
import os
import queue
import select
import socket
import threading
import time
import tty
from abc import ABC, abstractmethod
from pathlib import Path

import serial

from .config import UDP_PREFIXES

READ_CHUNK = 4096


class Transport(ABC):
    """A bidirectional byte stream; `read` returns b"" when nothing came within `timeout`."""

    name: str

    @abstractmethod
    def read(self, timeout: float) -> bytes: ...

    @abstractmethod
    def write(self, data: bytes) -> None: ...

    @abstractmethod
    def close(self) -> None: ...


class SerialTransport(Transport):
    """A serial device path (a USB adapter, or a pseudo-terminal's slave side) via pyserial."""

    def __init__(self, path: str, baud: int) -> None:
        self.name = path
        self._port = serial.Serial(path, baudrate=baud, timeout=0, write_timeout=1.0,
                                   exclusive=False)

    def read(self, timeout: float) -> bytes:
        ready, _, _ = select.select([self._port.fileno()], [], [], timeout)
        if not ready:
            return b""
        data = self._port.read(READ_CHUNK)
        if not data:
            raise OSError(f"{self.name}: device reports data but returned none (unplugged?)")
        return data

    def write(self, data: bytes) -> None:
        try:
            self._port.write(data)
        except serial.SerialException as exc:
            raise OSError(f"{self.name}: {exc}") from exc

    def close(self) -> None:
        self._port.close()


class UdpTransport(Transport):
    """`udpin:HOST:PORT` listens and answers the last sender; `udpout:HOST:PORT` sends there."""

    def __init__(self, spec: str) -> None:
        self.name = spec
        mode, _, address = spec.partition(":")
        host, _, port = address.rpartition(":")
        self._socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._peer: tuple[str, int] | None = None
        if mode == "udpin":
            self._socket.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            self._socket.bind((host, int(port)))
        else:
            self._peer = (host, int(port))
            self._socket.bind((host, 0))

    def read(self, timeout: float) -> bytes:
        ready, _, _ = select.select([self._socket], [], [], timeout)
        if not ready:
            return b""
        try:
            data, sender = self._socket.recvfrom(65536)
        except ConnectionRefusedError:
            return b""  # the peer's port is closed for now: same as silence
        if self.name.startswith("udpin:"):
            self._peer = sender
        return data

    def write(self, data: bytes) -> None:
        if self._peer is None:
            return  # nobody has spoken to this udpin port yet
        # UDP has no connection: a closed peer port is silence, not a fault.
        with contextlib.suppress(ConnectionRefusedError):
            self._socket.sendto(data, self._peer)

    def close(self) -> None:
        self._socket.close()


class PtyTransport(Transport):
    """The device side of a pseudo-terminal pair; `link` is a stable path to the slave side.

    Each instance makes a new pair and points `link` at its slave, as a USB adapter that is
    unplugged and plugged back reappears under the same name. With `baud` set the pair behaves
    like a full-duplex UART at that rate: received bytes are delivered no faster than the line
    carries them, and sent bytes drain from a bounded transmit buffer at the line rate on their
    own thread (frames that do not fit are dropped and counted in `overruns`).
    """

    def __init__(self, link: Path, baud: int = 0, tx_buffer: int = 64) -> None:
        self.link = Path(link)
        self.name = str(self.link)
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)  # no echo, no line editing: the driver sees raw bytes
        self._slave_path = os.ttyname(self._slave)
        temporary = self.link.with_name(self.link.name + ".new")
        temporary.unlink(missing_ok=True)
        temporary.symlink_to(self._slave_path)
        temporary.replace(self.link)
        self._byte_time = 10.0 / baud if baud else 0.0  # start + 8 data + stop bits
        self._rx_free_at = 0.0
        self.overruns = 0
        self._tx: queue.Queue[bytes | None] | None = None
        if self._byte_time:
            self._tx = queue.Queue(maxsize=tx_buffer)
            threading.Thread(target=self._drain, name=f"{self.link.name}-tx", daemon=True).start()

    def read(self, timeout: float) -> bytes:
        ready, _, _ = select.select([self._master], [], [], timeout)
        if not ready:
            return b""
        data = os.read(self._master, READ_CHUNK)
        if self._byte_time:
            now = time.monotonic()
            self._rx_free_at = max(now, self._rx_free_at) + len(data) * self._byte_time
            time.sleep(self._rx_free_at - now)
        return data

    def write(self, data: bytes) -> None:
        if self._tx is None:
            os.write(self._master, data)
            return
        try:
            self._tx.put_nowait(data)
        except queue.Full:
            self.overruns += 1

    def _drain(self) -> None:
        while (data := self._tx.get()) is not None:
            time.sleep(len(data) * self._byte_time)
            with contextlib.suppress(OSError):
                os.write(self._master, data)

    def close(self) -> None:
        """Hang up: the slave path disappears until a new pair is made."""
        if self._tx is not None:
            with contextlib.suppress(queue.Full):
                self._tx.put_nowait(None)
        if self.link.is_symlink() and os.readlink(self.link) == self._slave_path:
            self.link.unlink()
        for fd in (self._master, self._slave):
            os.close(fd)


def open_transport(port: str, baud: int) -> Transport:
    """Host side of a link: UDP for `udpin:`/`udpout:` specs, otherwise a serial device path."""
    if port.startswith(UDP_PREFIXES):
        return UdpTransport(port)
    return SerialTransport(port, baud)


def open_device_transport(port: str, baud: int, pace: bool = False) -> Transport:
    """Device (far) side of a host's `port`: the matching UDP listener, or a new pty at that path."""
    if port.startswith("udpout:"):
        return UdpTransport("udpin:" + port.partition(":")[2])
    if port.startswith("udpin:"):
        return UdpTransport("udpout:" + port.partition(":")[2])
    return PtyTransport(Path(port), baud if pace else 0)
