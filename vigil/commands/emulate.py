"""`vigil emulate`: run the far side of every serial device (base, pan-tilt, arm) on pseudo-
terminals or loopback UDP ports, speaking the drivers' protocols, and write the driver config
that talks to them. The camera is served as an RGB-D sequence beside it: synthetic frames in
the kinematic mode, or, with `--mode sapien`, the simulated robot's camera rendered live while
the emulators drive the simulated robot (hardware-in-the-loop with simulated physics)."""

from __future__ import annotations

import argparse
import json
import shutil
import time
from pathlib import Path

from vigil.hal.serial.faults import Fault

DEFAULT_DIR = Path("outputs/emulate")


def register(subparsers) -> None:
    parser = subparsers.add_parser("emulate", help="run the serial device emulators",
                                   description=__doc__)
    parser.add_argument("--config", default="backend/serial", help="built-in config name or YAML path")
    parser.add_argument("--transport", choices=("udp", "pty"), default="udp")
    parser.add_argument("--udp-port", type=int, default=14600, help="first of three loopback UDP ports")
    parser.add_argument("--dir", type=Path, default=DEFAULT_DIR,
                        help="folder for the pty links, the camera sequence and robot.yaml")
    parser.add_argument("--mode", choices=("kinematic", "sapien"), default="kinematic")
    parser.add_argument("--duration", type=float, default=0.0, help="seconds to run (0: until Ctrl-C)")
    parser.add_argument("--fault", choices=[str(f) for f in Fault], default=None,
                        help="inject this fault after --fault-after seconds")
    parser.add_argument("--fault-after", type=float, default=5.0)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import yaml

    from vigil.config import replace, to_dict
    from vigil.hal import load_robot_config
    from vigil.hal.serial.emulators import loopback_config, make_emulators
    from vigil.io import write_bytes_atomic

    fault = Fault(args.fault) if args.fault else None
    folder = args.dir.resolve()
    folder.mkdir(parents=True, exist_ok=True)
    camera_dir = folder / "camera"
    shutil.rmtree(camera_dir, ignore_errors=True)
    sapien = args.mode == "sapien"
    config = loopback_config(load_robot_config(args.config), args.transport, folder, args.udp_port,
                             camera_frames=0 if sapien else 30)
    if sapien:
        config = replace(config, {"serial.camera.sequence": str(camera_dir)})
    driver_config = folder / "robot.yaml"
    driver_config.unlink(missing_ok=True)  # a stale one would say the drivers may connect
    if sapien:
        print("starting the simulated world (the first render compiles shaders)...")
    emulators = make_emulators(config, camera_dir if sapien else None)
    with emulators:
        # Written whole, once every device listens: its appearance says the drivers may connect.
        write_bytes_atomic(driver_config, yaml.safe_dump(
            json.loads(json.dumps(to_dict(config), default=str)), sort_keys=False).encode())
        for device in emulators.devices:
            print(f"{device.name}: emulated on {device.link.port}")
        print(f"drivers: use --config {driver_config} (backend: serial); Ctrl-C to stop")
        started = time.monotonic()
        try:
            while not args.duration or time.monotonic() - started < args.duration:
                if fault is not None and time.monotonic() - started >= args.fault_after:
                    emulators.inject(fault)
                    print(f"injected {fault}")
                    fault = None
                time.sleep(0.05)
        except KeyboardInterrupt:
            pass
    for device in emulators.devices:
        print(f"{device.name}: {device.frame_counters().as_dict()}")
    return 0
