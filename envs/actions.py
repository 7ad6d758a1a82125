"""The eight search actions of the paper (ecological actions of L) over any `hal.Robot`."""

from __future__ import annotations

from enum import IntEnum

import numpy as np

from vigil.hal import Robot

from .config import ActionSteps


class SearchAction(IntEnum):
    LOOK_UP = 0
    LOOK_DOWN = 1
    LOOK_LEFT = 2
    LOOK_RIGHT = 3
    MOVE_FORWARD = 4
    MOVE_BACKWARD = 5
    TURN_LEFT = 6
    TURN_RIGHT = 7



def apply_search_action(robot: Robot, action: SearchAction, steps: ActionSteps) -> None:
    """Execute one action. Head moves that would pass a limit stop at the limit (the HAL
    itself never clamps: this is the searcher's choice)."""
    if action in (SearchAction.MOVE_FORWARD, SearchAction.MOVE_BACKWARD):
        sign = 1.0 if action is SearchAction.MOVE_FORWARD else -1.0
        robot.base.drive(sign * steps.speed, 0.0, steps.move / steps.speed)
        return
    if action in (SearchAction.TURN_LEFT, SearchAction.TURN_RIGHT):
        sign = 1.0 if action is SearchAction.TURN_LEFT else -1.0
        robot.base.drive(0.0, sign * steps.turn_rate, np.deg2rad(steps.turn_deg) / steps.turn_rate)
        return
    pan, tilt = robot.pan_tilt.angles()
    d_pan = {SearchAction.LOOK_LEFT: 1.0, SearchAction.LOOK_RIGHT: -1.0}.get(action, 0.0)
    d_tilt = {SearchAction.LOOK_UP: 1.0, SearchAction.LOOK_DOWN: -1.0}.get(action, 0.0)
    pan = float(np.clip(pan + d_pan * np.deg2rad(steps.pan_deg), *robot.pan_tilt.pan_limits))
    tilt = float(np.clip(tilt + d_tilt * np.deg2rad(steps.tilt_deg), *robot.pan_tilt.tilt_limits))
    robot.pan_tilt.set_angles(pan, tilt)
