"""The native Pioneer driver: ARCOS packets, the SYNC handshake, SIP odometry, over pty and UDP."""

from __future__ import annotations

import math
import time

import pytest

from vigil.hal.serial.arcos import RVEL, VEL, ArcosCodec, Sip, argument, checksum, command, packet
from vigil.hal.serial.hil import base_pair, hil_config


def test_checksum_follows_the_arcos_rule():
    assert checksum(bytes([0x01, 0x02, 0x03])) == (0x0102 ^ 0x03)
    assert checksum(bytes([0xFF, 0xFF, 0x00, 0x02])) == 0x0001  # 16-bit wrap
    assert packet(b"\x00") == b"\xfa\xfb\x03\x00\x00\x00"  # SYNC0 as the Pioneer manual shows


def test_commands_carry_signed_integer_arguments():
    codec = ArcosCodec(None, client=False)
    velocity, turn = codec.parse(command(VEL, -250) + command(RVEL, 45))
    assert (velocity.data[0], argument(velocity.data)) == (VEL, -250)
    assert (turn.data[0], argument(turn.data)) == (RVEL, 45)


def test_a_damaged_packet_is_dropped_and_the_next_one_still_parses():
    codec = ArcosCodec(None, client=True)
    sip = packet(Sip(True, 1200, 30, 512, 100, 120).encode())
    damaged = sip[:-1] + bytes([sip[-1] ^ 0x55])
    received = codec.parse(damaged + sip[: len(sip) // 2] + sip)
    assert [p.kind for p in received] == ["SIP"]
    assert Sip.decode(received[0].data).x_mm == 1200
    assert codec.counters.bad_crc >= 1


@pytest.fixture
def arcos_pair(tmp_path, transport, udp_port):
    with base_pair(hil_config(tmp_path, transport, udp_port, protocol="arcos")) as pair:
        yield pair


def test_handshake_opens_the_robot_and_enables_the_motors(arcos_pair):
    emulator, driver = arcos_pair
    assert emulator.opened and emulator.motors and driver.link.healthy


def test_drive_and_turn_report_sip_odometry(arcos_pair):
    emulator, driver = arcos_pair
    start = driver.odometry()
    forward = driver.drive(0.25, 0.0, 0.8)
    assert forward.x - start.x == pytest.approx(0.2, abs=0.02)
    turned = driver.drive(0.0, math.pi / 4, 1.0)
    assert turned.yaw - forward.yaw == pytest.approx(math.pi / 4, abs=0.05)
    assert not emulator.body.moving


def test_odometry_stays_continuous_across_the_15_bit_position_wrap(arcos_pair):
    emulator, driver = arcos_pair
    emulator.body.x = 32.70  # just below the 32.768 m wrap of XPOS
    time.sleep(0.25)
    before = driver.odometry().x
    after = driver.drive(0.5, 0.0, 0.4).x
    assert after - before == pytest.approx(0.2, abs=0.03)


def test_closing_the_driver_closes_the_robot(arcos_pair):
    emulator, driver = arcos_pair
    driver.close()
    time.sleep(0.05)
    assert not emulator.opened
