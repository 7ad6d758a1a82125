"""A guard on the visual search's base moves. The learned policy drives blind: a step that
would bring the base into what the monitor has perceived (furniture, the person, a toolbox
with its lid standing open) is refused, and the policy's next choice is taken instead."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from vigil.envs.config import ActionSteps
from vigil.envs.visual_search import SearchAction

from .navigation import Box, Navigator

MOVES = {SearchAction.MOVE_FORWARD: 1.0, SearchAction.MOVE_BACKWARD: -1.0}
TURNS = {SearchAction.TURN_LEFT: 1.0, SearchAction.TURN_RIGHT: -1.0}


class SearchGuard:
    def __init__(self, navigator: Navigator, extents: Callable[[], Sequence[Box]], steps: ActionSteps,
                 clearance: float) -> None:
        self.navigator, self.extents, self.steps, self.clearance = navigator, extents, steps, clearance

    def __call__(self, action: SearchAction) -> bool:
        """True when the step keeps the base `clearance` clear of every perceived extent (head
        moves always do)."""
        if action in MOVES:
            return self.navigator.step_is_clear(MOVES[action] * self.steps.move, 0.0, self.extents(),
                                                self.clearance)
        if action in TURNS:
            return self.navigator.step_is_clear(0.0, TURNS[action] * np.radians(self.steps.turn_deg),
                                                self.extents(), self.clearance)
        return True
