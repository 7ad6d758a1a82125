"""The fault matrix: {pty, udp} x {nominal, corrupted CRC, truncated frames, silent device,
disconnect, bad signature}, for the MAVLink base and (without signing) the ARCOS base. In every
case the base stops, nothing crashes, the driver's error names the device and the fault, the
base stays in FAULT with the link back until reconnect(), and moves again after it."""

from __future__ import annotations

import re

import pytest

from vigil.hal.serial.faults import Fault
from vigil.hal.serial.hil import probe_signature_rejection, run_fault_case

# What the driver's error must say, per fault: the device, its state, the port and the cause.
# ("HEARTBEAT" stands for the protocol's keep-alive: SIP for ARCOS.)
EXPECTED_ERROR = {
    Fault.NOMINAL: None,
    Fault.CORRUPT_CRC: r"\[base\] in FAULT: link to .* is down: no HEARTBEAT.* \([1-9]\d* bad CRC",
    Fault.TRUNCATE: r"\[base\] in FAULT: link to .* is down: no HEARTBEAT",
    Fault.SILENT: r"\[base\] in FAULT: link to .* is down: no HEARTBEAT",
    Fault.DISCONNECT: r"\[base\] in FAULT: link to .* is down: (no HEARTBEAT|cannot open|I/O error)",
    Fault.BAD_SIGNATURE: r"\[base\] in FAULT: link to .* is down: no ODOMETRY.*[1-9]\d* rejected signatures",
}
CASES = ([("mavlink", fault) for fault in Fault]
         + [("arcos", fault) for fault in Fault if fault is not Fault.BAD_SIGNATURE])


@pytest.mark.parametrize("protocol, fault", CASES, ids=[f"{p}-{f}" for p, f in CASES])
def test_fault_stops_the_base_in_time_and_the_link_recovers(tmp_path, transport, udp_port, protocol, fault):
    result = run_fault_case(transport, fault, tmp_path, udp_port, protocol)
    assert not result.crashed, result.error
    assert result.stop_s is not None, "the base never stopped"
    assert result.stop_s <= 0.5, f"stopped {result.stop_s:.3f} s after the fault ({result.stop_reason})"
    assert result.recovered, result.error
    assert result.held_fault == (fault is not Fault.NOMINAL)
    if EXPECTED_ERROR[fault] is None:
        assert result.error == ""
    else:
        assert result.error, "a command during the fault raised nothing"
        assert result.error.endswith("call reconnect() once the device is back"), result.error
        keepalive = "HEARTBEAT" if protocol == "mavlink" else "SIP"
        assert re.search(EXPECTED_ERROR[fault].replace("HEARTBEAT", keepalive), result.error), result.error
    if fault in (Fault.CORRUPT_CRC, Fault.TRUNCATE, Fault.SILENT):
        assert result.frames_damaged > 0
    if fault in (Fault.CORRUPT_CRC, Fault.TRUNCATE, Fault.BAD_SIGNATURE):
        assert result.frames_rejected > 0


def test_every_forged_setpoint_is_rejected_and_the_base_stays_put(tmp_path, transport, udp_port):
    assert probe_signature_rejection(transport, tmp_path, udp_port) == 1.0
