"""Hardware abstraction: device interfaces, their errors, and the backend factory."""

from .config import RobotConfig, load_robot_config
from .errors import (
    BackendUnavailableError,
    BlockedError,
    CommunicationError,
    DeviceLostError,
    DeviceTimeoutError,
    EmergencyStopError,
    HardwareError,
    LimitError,
    NotConnectedError,
    UnreachablePoseError,
)
from .factory import make_robot
from .geometry import Pose
from .interfaces import Arm, Clock, DeviceState, DifferentialBase, PanTilt, RGBDCamera, Robot
from .types import Frame, GripperState, Intrinsics, Odometry

__all__ = [
    "Arm", "BackendUnavailableError", "BlockedError", "Clock", "CommunicationError", "DeviceLostError",
    "DeviceState", "DeviceTimeoutError", "DifferentialBase", "EmergencyStopError", "Frame", "GripperState",
    "HardwareError", "Intrinsics", "LimitError", "NotConnectedError", "Odometry", "PanTilt",
    "Pose", "RGBDCamera", "Robot", "RobotConfig", "UnreachablePoseError", "load_robot_config",
    "make_robot",
]
