"""Visual search as a service for the execution monitor: run searchers in turn (the trained
policy first, by default; then a systematic sweep) on the robot as it stands, each until the
object is seen or its step budget is spent."""

from __future__ import annotations

import torch

from vigil.envs.visual_search import VisualSearchEnv, target_score

from .baselines import Searcher


class SearchService:
    def __init__(self, env: VisualSearchEnv, searchers: list[Searcher], max_steps: int = 50,
                 confirm_frames: int = 3) -> None:
        if not searchers:
            raise ValueError("SearchService needs at least one searcher")
        self.env, self.searchers, self.max_steps = env, searchers, max_steps
        self.confirm_frames = confirm_frames
        self.last_steps = 0
        self.last_searcher = ""

    def search(self, name: str) -> bool:
        """True when an object of `name`'s class ('cup_0' -> 'cup') is detected above the
        decision threshold within the budget of one of the searchers."""
        label = name.rsplit("_", 1)[0] if name.rsplit("_", 1)[-1].isdigit() else name
        self.last_steps = 0
        for searcher in self.searchers:
            self.last_searcher = searcher.name
            found, steps = self._run(searcher, label)
            self.last_steps += steps
            if found:
                return True
        return False

    def _run(self, searcher: Searcher, label: str) -> tuple[bool, int]:
        observation = self.env.begin_search(label)
        searcher.reset(self.env, 0)
        for step in range(self.max_steps + 1):
            if bool(observation["success"]) and self._confirmed(label):
                return True, step
            if step == self.max_steps:
                break
            action = searcher.act(self.env, observation)
            observation["action"] = torch.nn.functional.one_hot(
                torch.tensor(int(action)), self.env.action_spec.shape[-1]
            )
            observation = self.env.step(observation)["next"]
        return False, self.max_steps

    def _confirmed(self, label: str) -> bool:
        """A detection that holds in most of a few more frames from the same view (a single
        frame may be a false positive)."""
        if self.confirm_frames == 0:
            return True
        threshold = self.env.config.success_threshold
        hits = sum(target_score(self.env.detector.detect(self.env.robot.camera.read()), label) > threshold
                   for _ in range(self.confirm_frames))
        return 2 * hits > self.confirm_frames
