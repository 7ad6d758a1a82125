"""One exception hierarchy for hardware faults; every error names the device."""

from __future__ import annotations


class HardwareError(RuntimeError):
    """Base of every fault raised by a device or backend."""

    def __init__(self, device: str, message: str) -> None:
        super().__init__(f"[{device}] {message}")
        self.device = device
        self.reason = message  # the message without the device's name


class NotConnectedError(HardwareError):
    """A command reached a device that is not connected (call connect() first)."""


class EmergencyStopError(HardwareError):
    """A motion command reached a device that is e-stopped (call reset_estop() first)."""


class DeviceTimeoutError(HardwareError):
    """A device did not do what it was asked in time. BlockedError says the world held a motion
    back; a lost link or a device that stops answering raises DeviceLostError instead."""


class BlockedError(DeviceTimeoutError):
    """A motion stopped short of its target because of the world: contact, an obstacle, a stall.
    The device is fine and still answers; backing off and trying again may help."""


class CommunicationError(HardwareError):
    """The link to a device failed: lost, corrupted or rejected frames, or a refused command."""


class DeviceLostError(CommunicationError):
    """The link to a device is lost, or the device stopped answering. The device is in FAULT
    and refuses commands until reconnect() brings it back: nothing should move it meanwhile."""


class LimitError(HardwareError, ValueError):
    """A command is outside a device limit; nothing was sent."""

    def __init__(self, device: str, quantity: str, value: float, low: float, high: float,
                 unit: str = "") -> None:
        unit_text = f" {unit}" if unit else ""
        super().__init__(
            device,
            f"{quantity}={value:.4g}{unit_text} is outside the limit "
            f"[{low:.4g}, {high:.4g}]{unit_text}",
        )
        self.quantity, self.value, self.low, self.high = quantity, value, low, high


class UnreachablePoseError(HardwareError):
    """Inverse kinematics found no joint solution for the requested pose."""


class BackendUnavailableError(HardwareError):
    """The configured backend cannot be built on this machine or in this version."""
