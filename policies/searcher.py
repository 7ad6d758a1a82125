"""Visual search as a service for the execution monitor: run searchers in turn (the trained
policy first, by default; then a systematic sweep) on the robot as it stands, each until the
object is seen or its step budget is spent."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch

from vigil.envs.visual_search import SearchAction, VisualSearchEnv, target_score
from vigil.hal.geometry import wrap_angle
from vigil.hal.types import Odometry

from .baselines import Searcher

BASE_MOVES = (SearchAction.MOVE_FORWARD, SearchAction.MOVE_BACKWARD)
BASE_TURNS = (SearchAction.TURN_LEFT, SearchAction.TURN_RIGHT)


class SearchService:
    """With `retrace`, a search that does not find its object drives the base back the way it
    came, to where the search began: its moves may have taken the base where the monitor's
    navigation would not have gone (a corner between furniture it cannot plan out of). A
    `guard` refuses actions (False: not from here); each step takes the searcher's best choice
    the guard allows, and a step with none allowed is spent standing still. `after_move` runs
    after each of the search's base moves (the world model re-localising the drifting base:
    a search turns on the spot dozens of times between two perceived batches). `confirm` checks
    a view the search stopped on with the caller's own perception (the monitor's world model
    perceiving a batch, which places and names what it sees): the object counts as found only
    when it agrees, and the search goes on otherwise."""

    def __init__(self, env: VisualSearchEnv, searchers: list[Searcher], max_steps: int = 50,
                 confirm_frames: int = 3, retrace: bool = False,
                 guard: Callable[[SearchAction], bool] | None = None,
                 after_move: Callable[[], None] | None = None,
                 confirm: Callable[[str], bool] | None = None) -> None:
        if not searchers:
            raise ValueError("SearchService needs at least one searcher")
        self.env, self.searchers, self.max_steps = env, searchers, max_steps
        self.confirm_frames, self.retrace, self.guard = confirm_frames, retrace, guard
        self.after_move, self.confirm = after_move, confirm
        self.last_steps = 0
        self.last_searcher = ""
        self._trail: list[tuple[SearchAction, Odometry, Odometry]] = []  # base moves: before, after

    def search(self, name: str) -> bool:
        """True when an object of `name`'s class ('cup_0' -> 'cup') is detected above the
        decision threshold within the budget of one of the searchers."""
        label = name.rsplit("_", 1)[0] if name.rsplit("_", 1)[-1].isdigit() else name
        self.last_steps = 0
        self._trail = []
        for searcher in self.searchers:
            self.last_searcher = searcher.name
            found, steps = self._run(searcher, name, label)
            self.last_steps += steps
            if found:
                return True
        if self.retrace:
            self._drive_back()
        return False

    def _run(self, searcher: Searcher, name: str, label: str) -> tuple[bool, int]:
        observation = self.env.begin_search(label)
        searcher.reset(self.env, 0)
        for step in range(self.max_steps + 1):
            if (bool(observation["success"]) and self._confirmed(label)
                    and (self.confirm is None or self.confirm(name))):
                return True, step
            if step == self.max_steps:
                break
            action = self._choice(searcher, observation)
            if action is None:
                continue
            observation["action"] = torch.nn.functional.one_hot(
                torch.tensor(int(action)), self.env.action_spec.shape[-1]
            )
            moves_base = action in BASE_MOVES or action in BASE_TURNS
            before = self.env.robot.base.odometry() if moves_base else None
            observation = self.env.step(observation)["next"]
            if moves_base:
                self._trail.append((SearchAction(int(action)), before, self.env.robot.base.odometry()))
                if self.after_move is not None:
                    self.after_move()
        return False, self.max_steps

    def _choice(self, searcher: Searcher, observation) -> SearchAction | None:
        """The searcher's best action the guard allows here (None: it allows none)."""
        choices = searcher.ranked(self.env, observation)
        return next((a for a in choices if self.guard is None or self.guard(a)), None)

    def _drive_back(self) -> None:
        """Undo the search's base moves, last first, each by as much as odometry says it moved;
        a move that only half happened (the base blocked) is undone by the half."""
        steps, base = self.env.config.steps, self.env.robot.base
        for action, before, after in reversed(self._trail):
            if action in BASE_TURNS:
                turn = wrap_angle(after.yaw - before.yaw)
                base.drive(0.0, -np.sign(turn) * steps.turn_rate, abs(turn) / steps.turn_rate)
            else:
                moved = (after.x - before.x) * np.cos(before.yaw) + (after.y - before.y) * np.sin(before.yaw)
                base.drive(-np.sign(moved) * steps.speed, 0.0, abs(moved) / steps.speed)

    def _confirmed(self, label: str) -> bool:
        """A detection that holds in most of a few more frames from the same view (a single
        frame may be a false positive)."""
        if self.confirm_frames == 0:
            return True
        threshold = self.env.config.success_threshold
        hits = sum(target_score(self.env.detector.detect(self.env.robot.camera.read()), label) > threshold
                   for _ in range(self.confirm_frames))
        return 2 * hits > self.confirm_frames
