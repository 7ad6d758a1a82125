"""Visual search as a service for the execution monitor: run a searcher (the trained policy
by default) on the robot as it stands until the object is seen or the step budget is spent."""

from __future__ import annotations

import torch

from vigil.envs.visual_search import VisualSearchEnv

from .baselines import Searcher


class SearchService:
    def __init__(self, env: VisualSearchEnv, searcher: Searcher, max_steps: int = 50) -> None:
        self.env, self.searcher, self.max_steps = env, searcher, max_steps
        self.last_steps = 0

    def search(self, name: str) -> bool:
        """True when an object of `name`'s class ('cup_0' -> 'cup') is detected above the
        decision threshold within the budget."""
        label = name.rsplit("_", 1)[0] if name.rsplit("_", 1)[-1].isdigit() else name
        observation = self.env.begin_search(label)
        self.searcher.reset(self.env, 0)
        for step in range(self.max_steps + 1):
            if bool(observation["success"]):
                self.last_steps = step
                return True
            if step == self.max_steps:
                break
            action = self.searcher.act(self.env, observation)
            observation["action"] = torch.nn.functional.one_hot(
                torch.tensor(int(action)), self.env.action_spec.shape[-1]
            )
            observation = self.env.step(observation)["next"]
        self.last_steps = self.max_steps
        return False
