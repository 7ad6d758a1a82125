"""A guard on the visual search's base moves. The learned policy drives blind: a step that
would bring the base into what the monitor has perceived (furniture, the person, a toolbox
with its lid standing open) is refused, and the policy's next choice is taken instead."""

from __future__ import annotations

from collections.abc import Callable, Sequence

from vigil.envs.actions import SearchAction, base_motion
from vigil.envs.config import ActionSteps

from .navigation import Box, Navigator


class SearchGuard:
    def __init__(self, navigator: Navigator, extents: Callable[[], Sequence[Box]], steps: ActionSteps,
                 clearance: float) -> None:
        self.navigator, self.extents, self.steps, self.clearance = navigator, extents, steps, clearance

    def __call__(self, action: SearchAction) -> bool:
        """True when the step keeps the base `clearance` clear of every perceived extent (head
        moves always do)."""
        distance, turn = base_motion(action, self.steps)
        if distance == 0.0 and turn == 0.0:
            return True
        return self.navigator.step_is_clear(distance, turn, self.extents(), self.clearance)
