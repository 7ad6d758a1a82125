"""Hardware-in-the-loop scenarios on loopback links: one fault case at a time against the base
emulator, signature probes and link timing. Shared by the tests and `vigil bench hil`."""

from __future__ import annotations

import contextlib
import secrets
import statistics
import threading
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

from vigil.config import replace

from ..config import RobotConfig, load_robot_config
from ..errors import HardwareError
from ..interfaces import DeviceState, WallClock
from .dialect import common
from .emulators import loopback_config, make_base_emulator
from .endpoint import MavEndpoint, read_signing_key
from .faults import Fault
from .robot import build_base
from .transport import open_transport

CRUISE = (0.3, 0.2)  # (v, omega) driven before each fault
STOP_WAIT = 2.0  # s: longest wait for the base to stop
RECOVER_WAIT = 8.0  # s: longest wait for the link to come back (recovery takes well under 1 s when idle)


@dataclass
class FaultCaseResult:
    transport: str
    fault: str
    protocol: str  # mavlink or arcos
    stop_s: float | None  # fault (or stop command) to standstill; None if it never stopped
    crashed: bool  # an exception other than a HardwareError, or a dead link worker
    recovered: bool  # after the fault cleared and reconnect(), the base moved again on a new command
    error: str  # what the driver raised for a command during the fault ("" if nothing)
    stop_reason: str
    frames_damaged: int  # frames the fault corrupted, truncated or swallowed
    frames_rejected: int  # frames refused by either side: bad CRC, bad framing, bad signature
    recover_s: float | None
    held_fault: bool = False  # with the link back, the base stayed in FAULT until reconnect()

    def as_dict(self) -> dict:
        return asdict(self)


def hil_config(directory: Path, transport: str, udp_port: int, baud: int | None = None,
               line_rate: bool = False, protocol: str = "mavlink") -> RobotConfig:
    """Serial config on loopback with a fresh signing key in `directory` (pty links there too);
    `protocol` picks the base driver (ARCOS is unsigned and runs at its 10 Hz SIP cycle)."""
    directory.mkdir(parents=True, exist_ok=True)
    key_file = directory / "signing.key"
    key_file.write_text(secrets.token_hex(32))
    overrides: dict = {"serial.signing_key_file": str(key_file), "serial.base.driver": protocol,
                       "serial.emulator.emulate_line_rate": line_rate}
    if protocol == "arcos":
        overrides["serial.base.telemetry_hz"] = 10.0
    if baud is not None:
        overrides["serial.base.baud"] = baud
    config = replace(load_robot_config("backend/serial"), overrides)
    return loopback_config(config, transport, directory, udp_port, camera_frames=0)


@contextlib.contextmanager
def base_pair(config: RobotConfig):
    """A started base emulator and a connected base driver on `config.serial.base`."""
    key = read_signing_key(config.serial.signing_key_file)
    emulator = make_base_emulator(config, key).start()
    driver = build_base(config, key, WallClock())
    try:
        driver.connect()
        yield emulator, driver
    finally:
        with contextlib.suppress(HardwareError):
            driver.close()
        emulator.stop()


def _wait(condition: Callable[[], bool], timeout: float, period: float = 0.005) -> bool:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(period)
    return True


def run_fault_case(transport: str, fault: Fault, directory: Path, udp_port: int,
                   protocol: str = "mavlink") -> FaultCaseResult:
    """Cruise, apply `fault` (NOMINAL: an ordinary stop()), time the stop, clear it, reconnect
    once the link is back, try again."""
    config = hil_config(directory, transport, udp_port, protocol=protocol)
    crashed, error, stop_s, recover_s, recovered, held_fault = False, "", None, None, False, False
    stop_reason = "did not stop"
    with base_pair(config) as (emulator, driver):
        try:
            driver.set_velocity(*CRUISE)
            _wait(lambda: emulator.body.moving, 1.0)
            time.sleep(0.3)
            if fault is Fault.NOMINAL:
                started = time.monotonic()
                driver.stop()
            else:
                emulator.inject(fault)
                started = emulator.fault_at
            if _wait(lambda: not emulator.body.moving, STOP_WAIT):
                stop_s, stop_reason = emulator.body.stopped_at - started, emulator.body.stop_reason
            time.sleep(config.serial.base.link_timeout)
            try:
                driver.set_velocity(*CRUISE)
            except HardwareError as exc:
                error = str(exc)
            emulator.clear_fault()
            cleared = time.monotonic()
            if _wait(lambda: driver.link.healthy, RECOVER_WAIT):
                held_fault = driver.state is DeviceState.FAULT
                driver.reconnect()
                driver.set_velocity(*CRUISE)
                recovered = _wait(lambda: emulator.body.moving, 0.5)
                recover_s = time.monotonic() - cleared
            driver.stop()
        except HardwareError as exc:
            error = error or str(exc)
        except Exception as exc:  # noqa: BLE001 - a crash is what this measures
            crashed, error = True, f"{type(exc).__name__}: {exc}"
        crashed = crashed or not driver.link.worker_alive
        device, host = emulator.frame_counters(), driver.link.frame_counters()
    rejected = sum(c.bad_crc + c.bad_frames + c.rejected_signature for c in (device, host))
    return FaultCaseResult(transport, str(fault), protocol, stop_s, crashed, recovered, error,
                           stop_reason, emulator.frames_damaged(), rejected, recover_s, held_fault)


def probe_signature_rejection(transport: str, directory: Path, udp_port: int, frames: int = 20) -> float:
    """Fraction of forged setpoints (unsigned, and signed with a wrong key) the base refuses;
    the base must not move."""
    config = hil_config(directory, transport, udp_port)
    link = config.serial.base
    with base_pair(config) as (emulator, driver):
        driver.link.close()  # keep the genuine host quiet while the forger talks
        time.sleep(0.2)  # its last genuine frames land before the count starts
        accepted_before = emulator.body.commands
        forger = MavEndpoint(common(), open_transport(link.port, link.baud), link.system_id,
                             link.component_id)
        try:
            for key in (None, secrets.token_bytes(32)):
                forger.set_key(key)
                for _ in range(frames):
                    forger.send(driver.setpoint_frames(*CRUISE)[0])
                    time.sleep(0.005)
            time.sleep(0.2)
        finally:
            forger.transport.close()
        accepted = emulator.body.commands - accepted_before
        moved = emulator.body.moving or emulator.body.stopped_at is not None
    return 0.0 if moved else 1.0 - accepted / (2 * frames)


def command_round_trip(transport: str, directory: Path, udp_port: int, baud: int,
                       samples: int = 30) -> dict[str, float]:
    """COMMAND_LONG -> COMMAND_ACK round trip (median and worst, ms) and setpoint throughput
    (frames/s) with the pty paced at `baud`."""
    config = hil_config(directory, transport, udp_port, baud=baud, line_rate=True)
    mav = common()
    with base_pair(config) as (emulator, driver):
        times = []
        for _ in range(samples):
            started = time.perf_counter()
            driver.link.command_long(mav.MAV_CMD_SET_MESSAGE_INTERVAL, mav.MAVLINK_MSG_ID_ODOMETRY,
                                     1e6 / config.serial.base.telemetry_hz)
            times.append((time.perf_counter() - started) * 1000)
        burst = 200
        before = emulator.body.commands
        started = time.perf_counter()
        sender = threading.Thread(target=lambda: [driver.link.send(driver.setpoint_frames(0.0, 0.0)[0])
                                                  for _ in range(burst)])
        sender.start()
        _wait(lambda: emulator.body.commands - before >= burst, 10.0, period=0.001)
        elapsed = time.perf_counter() - started
        sender.join()
        received = emulator.body.commands - before
    return {"round_trip_ms": statistics.median(times), "round_trip_max_ms": max(times),
            "setpoints_per_s": received / elapsed}
