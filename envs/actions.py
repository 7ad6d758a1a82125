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


def base_motion(action: SearchAction, steps: ActionSteps) -> tuple[float, float]:
    """How far the action drives the base (m, negative: back) and turns it (rad, positive:
    left); (0, 0) for head moves."""
    turn = np.deg2rad(steps.turn_deg)
    return {
        SearchAction.MOVE_FORWARD: (steps.move, 0.0),
        SearchAction.MOVE_BACKWARD: (-steps.move, 0.0),
        SearchAction.TURN_LEFT: (0.0, turn),
        SearchAction.TURN_RIGHT: (0.0, -turn),
    }.get(action, (0.0, 0.0))


def apply_search_action(robot: Robot, action: SearchAction, steps: ActionSteps) -> None:
    """Execute one action. Head moves that would pass a limit stop at the limit (the HAL
    itself never clamps: this is the searcher's choice)."""
    distance, turn = base_motion(action, steps)
    if distance:
        robot.base.drive(float(np.sign(distance)) * steps.speed, 0.0, abs(distance) / steps.speed)
        return
    if turn:
        robot.base.drive(0.0, float(np.sign(turn)) * steps.turn_rate, abs(turn) / steps.turn_rate)
        return
    pan, tilt = robot.pan_tilt.angles()
    d_pan = {SearchAction.LOOK_LEFT: 1.0, SearchAction.LOOK_RIGHT: -1.0}.get(action, 0.0)
    d_tilt = {SearchAction.LOOK_UP: 1.0, SearchAction.LOOK_DOWN: -1.0}.get(action, 0.0)
    pan = float(np.clip(pan + d_pan * np.deg2rad(steps.pan_deg), *robot.pan_tilt.pan_limits))
    tilt = float(np.clip(tilt + d_tilt * np.deg2rad(steps.tilt_deg), *robot.pan_tilt.tilt_limits))
    robot.pan_tilt.set_angles(pan, tilt)
