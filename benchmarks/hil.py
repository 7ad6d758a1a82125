"""Hardware-in-the-loop reliability of the serial backend against its emulators: per fault case
the time from fault to stop and whether the link recovered; forged-frame rejection; command
round-trip latency and setpoint throughput over a pty paced at 57600 and 115200 baud."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from vigil.bench import RESULTS_DIR, write_result
from vigil.hal.serial.faults import Fault
from vigil.hal.serial.hil import command_round_trip, probe_signature_rejection, run_fault_case

BAUDS = (57600, 115200)
TRANSPORTS = ("pty", "udp")
PROTOCOL_FAULTS = {"mavlink": tuple(Fault),  # ARCOS has no signing: no bad-signature case
                   "arcos": tuple(f for f in Fault if f is not Fault.BAD_SIGNATURE)}
TARGET_STOP_S = 0.5  # issue 6: the base stops within 0.5 s of its last command


def run(udp_port: int = 14650, samples: int = 30, out: Path = RESULTS_DIR / "hil.json") -> dict:
    """Run every case one after another (about 40 s) and write the results, with the commit and
    the machine, to `out`."""
    ports = iter(range(udp_port, udp_port + 3 * 100, 3))
    with tempfile.TemporaryDirectory(prefix="vigil-hil-") as tmp:
        work = Path(tmp)
        cases = [run_fault_case(transport, fault, work / f"{protocol}-{transport}-{fault}", next(ports),
                                protocol)
                 for protocol, faults in PROTOCOL_FAULTS.items() for transport in TRANSPORTS
                 for fault in faults]
        for case in cases:  # keep the temporary folder's name out of the committed results
            case.error = case.error.replace(str(work), "<work>")
        rejected = min(probe_signature_rejection(transport, work / f"probe-{transport}", next(ports))
                       for transport in TRANSPORTS)
        links = {str(baud): command_round_trip("pty", work / f"baud-{baud}", next(ports), baud, samples)
                 for baud in BAUDS}
    result = {
        "cases": [case.as_dict() for case in cases],
        "bad_signature_rejected": rejected,
        "latency_ms": {baud: round(link["round_trip_ms"], 2) for baud, link in links.items()},
        "links": links,
        "target_stop_s": TARGET_STOP_S,
        "load_average_1m": round(os.getloadavg()[0], 2),  # other work on the machine skews timings
        "config": {"base": "configs/backend/serial.yaml base link on loopback; MAVLink signed, "
                           "ARCOS at its 10 Hz SIP cycle",
                   "latency_samples": samples},
    }
    write_result(out.stem, result, out.parent)
    return result


def table(result: dict) -> str:
    """The results as a plain-text table."""
    lines = [f"{'protocol':8} {'transport':9} {'fault':17} {'stop_s':>7} {'<=0.5':>5} {'crashed':>7} "
             f"{'recovered':>9} {'damaged':>7} {'rejected':>8}  stopped by"]
    for case in result["cases"]:
        stop = case["stop_s"]
        stop_text = "None" if stop is None else f"{stop:.3f}"
        lines.append(
            f"{case['protocol']:8} {case['transport']:9} {case['fault']:17} {stop_text:>7} "
            f"{'yes' if stop is not None and stop <= TARGET_STOP_S else 'NO':>5} "
            f"{str(case['crashed']):>7} {str(case['recovered']):>9} {case['frames_damaged']:7d} "
            f"{case['frames_rejected']:8d}  {case['stop_reason']}")
    lines.append(f"forged setpoints rejected: {result['bad_signature_rejected']:.0%}")
    for baud, link in result["links"].items():
        lines.append(f"pty at {baud} baud: round trip {link['round_trip_ms']:.1f} ms median, "
                     f"{link['round_trip_max_ms']:.1f} ms worst; {link['setpoints_per_s']:.0f} setpoints/s")
    return "\n".join(lines)
