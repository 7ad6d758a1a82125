"""The one place where a backend config becomes a `hal.Robot`."""

from __future__ import annotations

from collections.abc import Callable

from .config import RobotConfig
from .errors import BackendUnavailableError
from .interfaces import Robot


def _build_sim(config: RobotConfig) -> Robot:
    from .sim.robot import build_sim_robot

    return build_sim_robot(config)


def _build_serial(config: RobotConfig) -> Robot:
    from .serial.robot import build_serial_robot

    return build_serial_robot(config)


BACKENDS: dict[str, Callable[[RobotConfig], Robot]] = {"sim": _build_sim, "serial": _build_serial}


def make_robot(config: RobotConfig) -> Robot:
    """Build (but do not connect) the robot that `config.backend` names."""
    try:
        build = BACKENDS[config.backend]
    except KeyError:
        raise BackendUnavailableError(
            config.backend, f"unknown backend {config.backend!r}; valid: {', '.join(BACKENDS)}"
        ) from None
    return build(config)
