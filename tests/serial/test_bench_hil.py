"""`vigil bench hil` is registered under the bench group and reports every case."""

from __future__ import annotations

import argparse

from vigil.benchmarks.hil import table
from vigil.cli import COMMAND_MODULES
from vigil.commands import bench_hil


def test_bench_hil_is_a_sub_command_of_bench():
    assert "vigil.commands.bench_hil" in COMMAND_MODULES
    parser = argparse.ArgumentParser()
    bench_hil.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["bench", "hil", "--samples", "3"])
    assert args.benchmark == "hil" and args.samples == 3 and args.func is bench_hil.run


def test_table_flags_cases_over_the_stop_target():
    case = {"protocol": "mavlink", "transport": "udp", "fault": "silent_device", "crashed": False,
            "recovered": True, "frames_damaged": 3, "frames_rejected": 0, "stop_reason": "watchdog"}
    result = {"cases": [dict(case, stop_s=0.3), dict(case, stop_s=0.7), dict(case, stop_s=None)],
              "bad_signature_rejected": 1.0,
              "links": {"57600": {"round_trip_ms": 30.0, "round_trip_max_ms": 60.0, "setpoints_per_s": 70.0}}}
    lines = table(result).splitlines()
    assert "yes" in lines[1] and "NO" in lines[2] and "None" in lines[3] and "NO" in lines[3]
    assert "forged setpoints rejected: 100%" in lines[4]
    assert "57600 baud: round trip 30.0 ms" in lines[5]
