"""The native PTU-46 driver: ASCII tokens and replies, limits from the unit, over pty and UDP."""

from __future__ import annotations

import time

import numpy as np
import pytest

from vigil.config import replace
from vigil.hal import CommunicationError, HardwareError
from vigil.hal.interfaces import WallClock
from vigil.hal.serial.emulators.ptu46 import Ptu46Emulator
from vigil.hal.serial.faults import Fault
from vigil.hal.serial.hil import hil_config
from vigil.hal.serial.ptu46 import Ptu46Codec, kind_of
from vigil.hal.serial.ptu46_pan_tilt import Ptu46PanTilt
from vigil.hal.serial.transport import Transport


class Replies(Transport):
    name = "replies"

    def __init__(self, data: bytes) -> None:
        self.data, self.written = data, b""

    def read(self, timeout: float) -> bytes:
        data, self.data = self.data, b""
        return data

    def write(self, data: bytes) -> None:
        self.written += data

    def close(self) -> None:
        pass


def test_tokens_are_classified_as_queries_or_set_commands():
    assert [kind_of(t) for t in ("PP", "PP-120", "ts500", "PR", "H")] == ["PP", "PP=", "TS=", "PR", "H"]


def test_replies_pair_with_tokens_in_order_and_echo_is_ignored():
    codec = Ptu46Codec(Replies(b"PP *  -120\r\nTP1000 ! Maximum allowable Tilt position is 604\r\n"))
    codec.send("PP TP1000")
    assert codec.transport.written == b"PP TP1000 "
    pan, tilt = codec.receive(0)
    assert (pan.command, pan.ok, pan.value) == ("PP", True, -120.0)
    assert (tilt.command, tilt.ok) == ("TP1000", False) and "604" in tilt.text


def test_replies_out_of_step_are_dropped_and_the_next_poll_realigns():
    codec = Ptu46Codec(Replies(b"*\r\n* 250\r\n"))
    codec.send("PP TP")  # the reply to PP was lost: "*" belongs to an earlier set command
    assert codec.receive(0) == [] and codec.counters.bad_frames == 2  # both lines unpaired
    codec.transport.data = b"* 10\r\n* 20\r\n"
    codec.send("PP TP")
    assert [(r.command, r.value) for r in codec.receive(0)] == [("PP", 10.0), ("TP", 20.0)]


@pytest.fixture
def ptu(tmp_path, transport, udp_port):
    config = hil_config(tmp_path, transport, udp_port)
    link = replace(config.serial.pan_tilt, {"driver": "ptu46", "port": config.serial.base.port})
    with Ptu46Emulator(link, config.serial.emulator) as emulator:
        driver = Ptu46PanTilt("pan_tilt", WallClock(), config.pan_tilt, link)
        driver.connect()
        yield emulator, driver, config
        driver.close()


def test_pan_tilt_reaches_angles_in_resolution_steps(ptu):
    emulator, driver, _ = ptu
    assert not emulator.echo and emulator.terse  # set up on connect
    driver.set_angles(0.6, -0.4)
    assert driver.angles() == pytest.approx((0.6, -0.4), abs=np.deg2rad(0.06))
    assert emulator.axes["P"].position[0] == round(np.rad2deg(0.6) * 3600 / 185.1428)


def test_a_refused_command_raises_with_the_units_reason(ptu):
    _, driver, _ = ptu
    with pytest.raises(CommunicationError, match=r"\[pan_tilt\] .* refused PP4000: Maximum allowable Pan"):
        driver.link.command("PP4000")


def test_limits_wider_than_the_units_are_refused_on_connect(ptu):
    emulator, first, config = ptu
    first.close()  # one host at a time on the unit's port
    wide = replace(config.pan_tilt, {"tilt_limits_deg": [-60.0, 31.0]})
    driver = Ptu46PanTilt("pan_tilt", WallClock(), wide, emulator.link)
    with pytest.raises(HardwareError, match=r"configured tilt limits \[-60.0, 31.0\] deg exceed the unit's"):
        driver.connect()


def test_a_silent_unit_is_reported_and_halted(ptu):
    emulator, driver, _ = ptu
    driver.set_angles(-2.5, 0.0, wait=False)
    time.sleep(0.1)
    emulator.inject(Fault.SILENT)
    time.sleep(driver.link.config.link_timeout + 0.2)
    assert not emulator.axes["P"].moving  # the H the driver sent when the replies stopped
    with pytest.raises(CommunicationError, match=r"\[pan_tilt\] in FAULT: link to .* is down: no PP"):
        driver.set_angles(0.0, 0.0)
    emulator.clear_fault()
    driver.link.wait_for(lambda: driver.link.healthy, 3.0, "recovery")
    driver.reconnect()  # the unit is set up again: echo off, terse feedback, speeds
    driver.set_angles(0.0, 0.0)
    assert driver.angles() == pytest.approx((0.0, 0.0), abs=np.deg2rad(0.06))
