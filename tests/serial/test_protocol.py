"""Framing, signing and fault injection below the drivers."""

from __future__ import annotations

import random
import secrets

import pytest

from vigil.config import ConfigError
from vigil.hal.serial import dialect
from vigil.hal.serial.endpoint import MavEndpoint, read_signing_key
from vigil.hal.serial.faults import Fault, FaultyTransport, damage, split_frames
from vigil.hal.serial.transport import Transport

pytestmark = pytest.mark.fast


class Pipe(Transport):
    """In-memory transport: what is written can be read back."""

    name = "pipe"

    def __init__(self) -> None:
        self.buffer = bytearray()

    def read(self, timeout: float) -> bytes:
        data, self.buffer = bytes(self.buffer), bytearray()
        return data

    def write(self, data: bytes) -> None:
        self.buffer.extend(data)

    def close(self) -> None:
        pass


def endpoint(key: bytes | None, transport: Transport | None = None) -> MavEndpoint:
    return MavEndpoint(dialect.common(), transport or Pipe(), 255, 190, key)


def setpoint(vx: float = 0.3):
    return dialect.common().MAVLink_set_position_target_local_ned_message(
        0, 1, 1, 8, 0x05E7, 0, 0, 0, vx, 0, 0, 0, 0, 0, 0, 0.1)


def heartbeat():
    return dialect.common().MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3)


def frames_from(sender: MavEndpoint, *messages) -> bytes:
    for message in messages:
        sender.send(message)
    return sender.transport.read(0)


def test_signed_frames_with_the_right_key_are_accepted():
    key = secrets.token_bytes(32)
    received = endpoint(key).parse(frames_from(endpoint(key), setpoint(), heartbeat()))
    assert [m.get_type() for m in received] == ["SET_POSITION_TARGET_LOCAL_NED", "HEARTBEAT"]
    assert received[0].vx == pytest.approx(0.3)


@pytest.mark.parametrize("sender_key", [None, bytes(32)], ids=["unsigned", "wrong_key"])
def test_unsigned_or_wrongly_signed_commands_are_rejected_but_heartbeats_pass(sender_key):
    receiver = endpoint(secrets.token_bytes(32))
    received = receiver.parse(frames_from(endpoint(sender_key), setpoint(), setpoint(), heartbeat()))
    assert [m.get_type() for m in received] == ["HEARTBEAT"]
    assert receiver.counters.rejected_signature == 2


def test_corrupted_checksums_and_truncated_frames_are_counted_not_raised():
    sender = endpoint(None)
    good = frames_from(sender, setpoint(), heartbeat())
    frames, rest = split_frames(bytearray(good))
    assert len(frames) == 2 and not rest
    receiver = endpoint(None)
    assert receiver.parse(damage(frames[0], Fault.CORRUPT_CRC) + frames[1]) != []
    assert receiver.counters.bad_crc == 1
    truncated = endpoint(None)
    truncated.parse(damage(frames[0], Fault.TRUNCATE) + frames[1])
    later = [truncated.parse(frames_from(sender, heartbeat())) for _ in range(3)]
    assert truncated.counters.bad_crc + truncated.counters.bad_frames >= 1
    assert later[-1] and later[-1][0].get_type() == "HEARTBEAT"  # the parser resynchronises


def test_a_marker_whose_header_starts_no_frame_is_split_off_as_other_bytes():
    good = frames_from(endpoint(None), heartbeat())
    stray = bytes([0xFD, 9, 0x80])  # incompatibility flags no MAVLink 2 frame carries
    frames, rest = split_frames(bytearray(stray + good))
    assert frames == [stray, good] and not rest


def test_no_intact_frame_is_lost_after_a_burst_of_truncated_frames():
    """Wherever a burst of half frames leaves the parser, every intact frame after it is accepted
    (a parser that skips a damaged frame's claimed length can lose them, or stay out of step)."""
    key, rng = secrets.token_bytes(32), random.Random(0)
    sender = endpoint(key)
    for _ in range(200):
        burst = b"".join(damage(f, Fault.TRUNCATE) for f in split_frames(bytearray(
            frames_from(sender, *[setpoint(), setpoint(), heartbeat()] * rng.randint(1, 3))))[0])
        receiver = endpoint(key)
        receiver.parse(burst[rng.randrange(len(burst)):])
        speeds = [round(0.1 * k, 1) for k in range(1, 11)]
        intact = frames_from(sender, *[m for vx in speeds for m in (setpoint(vx), heartbeat())])
        flush = frames_from(sender, *[heartbeat()] * 10)  # a bogus frame header claims <= 280 bytes
        received = receiver.parse(intact) + receiver.parse(flush)
        assert [round(m.vx, 1) for m in received if m.get_type() != "HEARTBEAT"] == speeds


def test_mavlink1_heartbeats_between_junk_bytes_are_accepted():
    sender = endpoint(None)
    v1 = heartbeat().pack(sender.mav, force_mavlink1=True)
    assert v1[0] == 0xFE
    receiver = endpoint(None)
    received = receiver.parse(b"\x00\x11" + v1 + v1)
    assert [m.get_type() for m in received] == ["HEARTBEAT", "HEARTBEAT"]
    assert receiver.counters.bad_crc == receiver.counters.bad_frames == 0


@pytest.mark.parametrize("stray", [b"\xfd\xff\x00", b"\xfe\xff"], ids=["v2", "v1"])
def test_a_stray_marker_claiming_a_long_frame_does_not_hold_back_the_frames_after_it(stray):
    receiver = endpoint(None)
    received = receiver.parse(stray + frames_from(endpoint(None), setpoint(), heartbeat()))
    assert [m.get_type() for m in received] == ["SET_POSITION_TARGET_LOCAL_NED", "HEARTBEAT"]
    assert receiver.counters.bad_frames == 1
    partial = frames_from(endpoint(None), heartbeat())
    assert receiver.parse(partial[:-4]) == []  # a frame still arriving is waited for
    assert [m.get_type() for m in receiver.parse(partial[-4:])] == ["HEARTBEAT"]


def test_a_forged_frame_cannot_lock_the_genuine_sender_out():
    """A frame with a good checksum but a wrong signature and a far-future timestamp is refused
    without moving the stream's timestamp (else every genuine frame after it looks replayed)."""
    key = secrets.token_bytes(32)
    genuine, forger, receiver = endpoint(key), endpoint(bytes(32)), endpoint(key)
    forger.mav.signing.timestamp += 10**12
    assert len(receiver.parse(frames_from(genuine, setpoint()))) == 1
    received = receiver.parse(frames_from(forger, heartbeat(), setpoint()))
    assert [m.get_type() for m in received] == ["HEARTBEAT"]  # heartbeats may come unsigned
    assert [m.get_type() for m in receiver.parse(frames_from(genuine, setpoint()))] == [
        "SET_POSITION_TARGET_LOCAL_NED"]


def test_fault_filter_keeps_partial_frames_until_they_complete():
    inner = Pipe()
    faulty = FaultyTransport(inner)
    faulty.fault = Fault.CORRUPT_CRC
    frame = frames_from(endpoint(None), heartbeat())
    inner.write(frame[:5])
    assert faulty.read(0) == b""
    inner.write(frame[5:])
    damaged = faulty.read(0)
    assert len(damaged) == len(frame) and damaged != frame and faulty.damaged == 1


def test_silent_fault_swallows_everything_sent():
    inner = Pipe()
    faulty = FaultyTransport(inner)
    faulty.fault = Fault.SILENT
    faulty.write(b"\xfd" * 20)
    assert inner.buffer == b"" and faulty.damaged == 1


@pytest.mark.parametrize("content", [secrets.token_hex(32).encode(), secrets.token_bytes(32)],
                         ids=["hex", "raw"])
def test_signing_key_file_holds_hex_or_raw_bytes(tmp_path, content):
    path = tmp_path / "key"
    path.write_bytes(content)
    key = read_signing_key(path)
    assert len(key) == 32


def test_signing_key_errors_name_the_setting(tmp_path):
    (tmp_path / "short").write_text("abcd")
    with pytest.raises(ConfigError, match="signing_key_file: .* must hold 32 raw bytes or 64 hex"):
        read_signing_key(tmp_path / "short")
    with pytest.raises(ConfigError, match="signing_key_file: cannot read"):
        read_signing_key(tmp_path / "missing")


def test_arm_dialect_is_generated_from_its_xml_and_round_trips():
    arm = dialect.arm()
    key = secrets.token_bytes(32)
    sender = MavEndpoint(arm, Pipe(), 255, 190, key)
    sender.send(arm.MAVLink_arm_joint_target_message(1, 25, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6], 1.0))
    received = MavEndpoint(arm, Pipe(), 1, 25, key).parse(sender.transport.read(0))
    assert received[0].get_type() == "ARM_JOINT_TARGET"
    assert list(received[0].position) == pytest.approx([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    assert arm.MAVLINK_MSG_ID_GRIPPER_STATE == 42403


def test_arm_dialect_xml_validates_against_the_mavlink_schema(tmp_path):
    from pymavlink.generator import mavgen

    opts = mavgen.Opts(str(tmp_path / "out"), wire_protocol="2.0", language="Python3", validate=True)
    source = dialect.generate(dialect.xml_path(), tmp_path)  # stages minimal.xml beside it
    assert mavgen.mavgen(opts, [str(tmp_path / dialect.xml_path().name)])
    assert source.is_file()
