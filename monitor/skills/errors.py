"""How the skills fail: poses out of the arm's reach, and hardware errors reported as the
skill's own (a lost device stops the robot and goes on up as it is)."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

from vigil.hal import HardwareError, Robot
from vigil.hal.errors import DeviceLostError

from ..loop import SkillError


class OutOfReachError(SkillError):
    """No pose a skill needs is within the arm's reach, from any stand it tried."""


@contextlib.contextmanager
def reported_as(robot: Robot, action: str) -> Iterator[None]:
    """Hardware errors in the block become SkillErrors naming `action`. A device's lost link
    e-stops the whole robot, as far as it can be stopped, and the DeviceLostError goes on up
    (not as a SkillError: recovery would drive it again)."""
    try:
        yield
    except DeviceLostError:
        with contextlib.suppress(HardwareError):
            robot.estop()
        raise
    except HardwareError as exc:
        raise SkillError(f"{action}: {exc}") from exc
