"""Reference searchers for evaluation: random, a scripted pan-tilt sweep, and a privileged
oracle that knows where the target is and heads straight for it."""

from __future__ import annotations

import numpy as np
import torch
from tensordict import TensorDict

from vigil.config import check
from vigil.envs.visual_search import SearchAction, VisualSearchEnv
from vigil.hal.geometry import wrap_angle


class Searcher:
    name = "searcher"

    def reset(self, env: VisualSearchEnv, seed: int) -> None:
        """Called after each environment reset."""

    def act(self, env: VisualSearchEnv, observation: TensorDict) -> SearchAction:
        raise NotImplementedError

    def ranked(self, env: VisualSearchEnv, observation: TensorDict) -> list[SearchAction]:
        """The actions this searcher would take here, best first (by default its one choice)."""
        return [self.act(env, observation)]


class RandomSearcher(Searcher):
    name = "random"

    def reset(self, env: VisualSearchEnv, seed: int) -> None:
        self._rng = np.random.default_rng(seed)

    def act(self, env, observation) -> SearchAction:
        return SearchAction(int(self._rng.integers(len(SearchAction))))


class SweepSearcher(Searcher):
    """Pan from limit to limit; at each end move on to the next tilt (by default between a
    low and a level one)."""

    name = "sweep"

    def __init__(self, tilts_deg: tuple[float, ...] = (-24.0, 0.0)) -> None:
        if not tilts_deg:
            raise ValueError("SweepSearcher needs at least one tilt")
        self.tilts_deg = tuple(tilts_deg)

    def reset(self, env, seed) -> None:
        self._direction = SearchAction.LOOK_LEFT
        self._tilt_index = 0

    def act(self, env, observation) -> SearchAction:
        pan, tilt = env.robot.pan_tilt.angles()
        target_tilt = np.deg2rad(self.tilts_deg[self._tilt_index])
        half_step = np.deg2rad(env.config.steps.tilt_deg) / 2
        if abs(tilt - target_tilt) > half_step:
            return SearchAction.LOOK_UP if tilt < target_tilt else SearchAction.LOOK_DOWN
        low, high = env.robot.pan_tilt.pan_limits
        step = np.deg2rad(env.config.steps.pan_deg)
        at_end = pan + step > high if self._direction is SearchAction.LOOK_LEFT else pan - step < low
        if at_end:
            self._direction = (
                SearchAction.LOOK_RIGHT
                if self._direction is SearchAction.LOOK_LEFT
                else SearchAction.LOOK_LEFT
            )
            self._tilt_index = (self._tilt_index + 1) % len(self.tilts_deg)
            return self.act(env, observation)
        return self._direction


class OracleSearcher(Searcher):
    """Knows the target's position (simulation only): turns or pans to face it, tilts to it,
    and closes in while the detector's score stays below the decision threshold."""

    name = "oracle"
    CAMERA_HEIGHT = 1.25  # m, for the tilt towards the target
    CLOSE_ENOUGH = 1.2  # m, no need to come closer than this

    def act(self, env, observation) -> SearchAction:
        goal = env.scene.position_of(env.target)
        if goal is None:
            raise ValueError("the oracle needs a scene that knows object positions (backend: sim)")
        odometry = env.robot.base.odometry()
        offset = goal[:2] - np.array([odometry.x, odometry.y])
        distance = float(np.linalg.norm(offset))
        bearing = wrap_angle(float(np.arctan2(offset[1], offset[0])) - odometry.yaw)
        pan, tilt = env.robot.pan_tilt.angles()
        s = env.config.steps
        pan_step, tilt_step, turn = np.deg2rad(s.pan_deg), np.deg2rad(s.tilt_deg), np.deg2rad(s.turn_deg)
        low, high = env.robot.pan_tilt.pan_limits
        if abs(bearing) > turn / 2 and (abs(bearing) > high - pan_step or distance > self.CLOSE_ENOUGH):
            return SearchAction.TURN_LEFT if bearing > 0 else SearchAction.TURN_RIGHT
        if abs(wrap_angle(bearing - pan)) > pan_step / 2:
            return SearchAction.LOOK_LEFT if bearing > pan else SearchAction.LOOK_RIGHT
        wanted_tilt = float(np.arctan2(goal[2] - self.CAMERA_HEIGHT, max(distance, 0.3)))
        if abs(wanted_tilt - tilt) > tilt_step / 2:
            return SearchAction.LOOK_UP if wanted_tilt > tilt else SearchAction.LOOK_DOWN
        if distance > self.CLOSE_ENOUGH:
            return SearchAction.MOVE_FORWARD
        return SearchAction.MOVE_BACKWARD


class QSearcher(Searcher):
    """The trained policy: the action of highest Q-value, or with probability `epsilon` a
    random one (DQN papers evaluate at 0.05, after Mnih et al. 2015), seeded by each episode's
    seed."""

    def __init__(self, actor, epsilon: float = 0.0, name: str = "trained") -> None:
        check(0.0 <= epsilon <= 1.0, f"epsilon: {epsilon} is outside [0, 1] (0 acts greedily)")
        self.actor, self.epsilon, self.name = actor, epsilon, name
        self._rng = np.random.default_rng(0)

    def reset(self, env, seed) -> None:
        self._rng = np.random.default_rng(seed)

    def act(self, env, observation) -> SearchAction:
        return self.ranked(env, observation)[0]

    @torch.no_grad()
    def ranked(self, env, observation) -> list[SearchAction]:
        """Every action, by Q-value, highest first; with probability `epsilon` a random action
        goes first."""
        out = self.actor(observation.select(*self.actor.in_keys).unsqueeze(0))
        order = [SearchAction(int(a)) for a in out["action_value"].reshape(-1).argsort(descending=True)]
        if self.epsilon > 0.0 and self._rng.random() < self.epsilon:
            pick = order.pop(int(self._rng.integers(len(order))))
            order.insert(0, pick)
        return order
