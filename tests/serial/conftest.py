"""Loopback fixtures for the serial backend: pty pairs in a temporary folder or free UDP ports."""

from __future__ import annotations

import secrets
import socket

import pytest

from vigil.config import replace
from vigil.hal import load_robot_config
from vigil.hal.serial.emulators import loopback_config, make_emulators
from vigil.hal.serial.hil import hil_config

TRANSPORTS = ("pty", "udp")


def free_udp_ports(count: int = 3) -> int:
    """First of `count` consecutive loopback UDP ports that are free right now."""
    for _ in range(50):
        first = 20000 + secrets.randbelow(30000)
        sockets = []
        try:
            for port in range(first, first + count):
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                sockets.append(s)
                s.bind(("127.0.0.1", port))
            return first
        except OSError:
            continue
        finally:
            for s in sockets:
                s.close()
    raise RuntimeError("no free block of loopback UDP ports")


@pytest.fixture
def udp_port() -> int:
    return free_udp_ports()


@pytest.fixture(params=TRANSPORTS)
def transport(request) -> str:
    return request.param


@pytest.fixture
def signed_config(tmp_path, transport, udp_port):
    """Serial robot config on loopback (`transport`), signed with a fresh key."""
    return hil_config(tmp_path, transport, udp_port)


@pytest.fixture
def robot_config(tmp_path, transport, udp_port):
    """Serial robot config on loopback with every device and the synthetic camera sequence."""
    config = replace(hil_config(tmp_path, transport, udp_port), {
        "serial.arm.max_speed": 4.0, "serial.emulator.gripper_speed": 1.0})  # quick arm moves
    return loopback_config(config, transport, tmp_path, udp_port, camera_frames=5)


@pytest.fixture
def emulators(robot_config):
    with make_emulators(robot_config) as running:
        yield running


@pytest.fixture
def unsigned_config(tmp_path, udp_port):
    config = replace(load_robot_config("backend/serial"), {"serial.base.connect_timeout": 0.5})
    return loopback_config(config, "udp", tmp_path, udp_port, camera_frames=0)
