"""`vigil bench hil`: fault-to-stop times, recovery, forged-frame rejection, round-trip latency
and throughput of the serial backend against its emulators (loopback only, about 40 s)."""

from __future__ import annotations

import argparse
from pathlib import Path

from .bench import bench_subparsers


def register(subparsers) -> None:
    parser = bench_subparsers(subparsers).add_parser("hil", help="serial backend reliability",
                                                     description=__doc__)
    parser.add_argument("--udp-port", type=int, default=14650, help="first loopback UDP port to use")
    parser.add_argument("--samples", type=int, default=30, help="round trips timed per baud rate")
    parser.add_argument("--out", type=Path, default=None,
                        help="JSON path (default benchmarks/results/hil.json)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from vigil.benchmarks import hil

    kwargs = {"out": args.out} if args.out else {}
    result = hil.run(args.udp_port, args.samples, **kwargs)
    print(hil.table(result))
    cases = result["cases"]
    ok = (all(not c["crashed"] and c["stop_s"] is not None and c["stop_s"] <= hil.TARGET_STOP_S
              for c in cases) and result["bad_signature_rejected"] == 1.0)
    return 0 if ok else 1
