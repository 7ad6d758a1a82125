"""The paper's visual search as a TorchRL environment over any `hal.Robot` and `Detector`.

Observation: the mental map (last N detection frames) and the target class (one-hot); with
`view_memory` enabled, also where the search has looked and glimpsed its target.
Eight discrete actions move the pan-tilt unit or the base. The reward follows the paper:
50 * score**5 when the target's score exceeds 0.3, else -0.1. Training episodes last a fixed
number of steps and go on after a detection; evaluation episodes end on success. An action
that times out (a base or head stuck against something) ends the episode as truncated.
"""

from __future__ import annotations

import numpy as np
import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, OneHot, Unbounded
from torchrl.envs import EnvBase

from vigil.hal import Robot
from vigil.hal.errors import DeviceTimeoutError
from vigil.hal.types import Frame
from vigil.perception.detection import Detection, Detector
from vigil.perception.mental_map import MentalMap

from .actions import SearchAction, apply_search_action
from .config import RewardConfig, SearchEnvConfig
from .scene import Scene
from .target_sampling import TargetSampler, TargetSamplingConfig
from .view_memory import ViewMemory


def search_reward(score: float, config: RewardConfig) -> float:
    """The paper's reward for a target detected with `score` (0 when not detected)."""
    if score <= config.threshold:
        return float(config.penalty)
    return float(config.scale * score**config.power)


def target_score(detections: list[Detection], target: str) -> float:
    return max((d.score for d in detections if d.label == target), default=0.0)


class VisualSearchEnv(EnvBase):
    def __init__(self, robot: Robot, detector: Detector, scene: Scene, config: SearchEnvConfig) -> None:
        super().__init__(batch_size=torch.Size([]))
        self.robot, self.detector, self.scene, self.config = robot, detector, scene, config
        self.targets = config.targets
        self.mental_map = MentalMap(config.mental_map, detector.classes)
        self.view_memory = ViewMemory(config.view_memory)
        # evaluation draws its targets uniformly whatever the training recipe says
        sampling = config.target_sampling if config.mode == "train" else TargetSamplingConfig()
        self.target_sampler = TargetSampler(sampling, self.targets)
        self._found = False  # whether this episode has detected its target yet
        self._rng = np.random.default_rng(0)
        self.target = self.targets[0]
        self.steps_taken = 0
        self.last_detections: list[Detection] = []
        self.last_frame = None
        self.blocked_actions = 0  # actions that timed out (each ended its episode)
        self._make_specs()

    def _make_specs(self) -> None:
        m = self.config.mental_map
        stack = (m.history * m.channels_per_frame, m.size, m.size)
        single = (m.channels_per_frame, m.size, m.size)
        self.observation_spec = Composite(
            mental_map=Bounded(0, 255, shape=stack, dtype=torch.uint8),
            frame=Bounded(0, 255, shape=single, dtype=torch.uint8),
            target=OneHot(len(self.targets), dtype=torch.float32),
            target_score=Unbounded(shape=(1,), dtype=torch.float32),
            success=Categorical(2, shape=(1,), dtype=torch.bool),
            episode_seed=Unbounded(shape=(), dtype=torch.int64),
            step_count=Unbounded(shape=(1,), dtype=torch.int64),
        )
        if self.config.view_memory.enabled:
            self.observation_spec["view_memory"] = Unbounded(
                shape=(self.config.view_memory.size,), dtype=torch.float32
            )
        self.action_spec = OneHot(len(SearchAction))
        self.reward_spec = Unbounded(shape=(1,))
        flag = Categorical(2, shape=(1,), dtype=torch.bool)
        self.done_spec = Composite(done=flag, terminated=flag.clone(), truncated=flag.clone())

    def begin_search(self, target: str) -> TensorDict:
        """Start searching for class `target` from where the robot stands, leaving the scene as
        it is (the monitor's searches); returns the first observation."""
        if target not in self.targets:
            raise ValueError(f"cannot search for {target!r}; searchable classes: {', '.join(self.targets)}")
        self.target = target
        self.steps_taken = 0
        self._forget_history()
        return self._observation(self._observe(), 0)

    def reset_input(self, episode_seed: int) -> TensorDict:
        """Input to `reset()` that lays out the episode of `episode_seed`."""
        return TensorDict({"episode_seed": torch.tensor(episode_seed, dtype=torch.int64)}, batch_size=[])

    # -- TorchRL hooks -------------------------------------------------------------------
    def _set_seed(self, seed: int | None) -> None:
        self._rng = np.random.default_rng(seed)

    def _reset(self, tensordict: TensorDictBase | None = None) -> TensorDictBase:
        if tensordict is not None and "episode_seed" in tensordict:
            episode_seed = int(tensordict["episode_seed"])
        else:
            episode_seed = 2 * int(self._rng.integers(0, 2**30))  # even: odd seeds are for evaluation
        rng = np.random.default_rng(episode_seed)
        present = self.scene.reset(episode_seed)
        candidates = [t for t in self.targets if t in present] or list(self.targets)
        self.target = self.target_sampler.draw(candidates, rng)
        self._found = False
        self.detector.reset(episode_seed)
        self._forget_history()
        self._random_camera(rng)
        low, high = self.config.random_start_actions
        for _ in range(int(rng.integers(low, high + 1))):
            self.apply(SearchAction(int(rng.integers(len(SearchAction)))))
        self.steps_taken = 0
        score = self._observe()
        return self._observation(score, episode_seed)

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        action = SearchAction(int(tensordict["action"].to(torch.uint8).argmax()))
        try:
            self.apply(action)
            blocked = False
        except DeviceTimeoutError:  # the base or head got stuck: end the episode, keep collecting
            self.blocked_actions += 1
            blocked = True
        self.steps_taken += 1
        score = self._observe()
        success = score >= self.config.success_threshold
        self._found |= success
        out = self._observation(score, int(tensordict.get("episode_seed", torch.tensor(0))))
        reward = search_reward(score, self.config.reward)
        out["reward"] = torch.tensor([reward], dtype=torch.float32)
        truncated = self.steps_taken >= self.config.episode_steps or blocked
        terminated = success and self.config.mode == "eval"
        out["terminated"] = torch.tensor([terminated])
        out["truncated"] = torch.tensor([truncated and not terminated])
        out["done"] = torch.tensor([terminated or truncated])
        if terminated or truncated:
            self.target_sampler.record(self.target, self._found)
        return out

    # -- acting and observing -----------------------------------------------------------
    def _forget_history(self) -> None:
        """Empty what the observation remembers of earlier steps."""
        self.mental_map.reset()
        self.view_memory.reset()

    def _random_camera(self, rng: np.random.Generator) -> None:
        pan = np.deg2rad(rng.uniform(*self.config.start_pan_deg))
        tilt = np.deg2rad(rng.uniform(*self.config.start_tilt_deg))
        low_pan, high_pan = self.robot.pan_tilt.pan_limits
        low_tilt, high_tilt = self.robot.pan_tilt.tilt_limits
        self.robot.pan_tilt.set_angles(
            float(np.clip(pan, low_pan, high_pan)), float(np.clip(tilt, low_tilt, high_tilt))
        )

    def apply(self, action: SearchAction) -> None:
        apply_search_action(self.robot, action, self.config.steps)

    def _observe(self) -> float:
        frame = self.robot.camera.read()
        detections = self.detector.detect(frame)
        rendered = self.mental_map.render(detections, frame.depth.shape, frame.depth, self.target)
        self.mental_map.push(rendered)
        if self.config.view_memory.enabled:
            self._memory_vector = self._remember_view(frame, detections)
        self.last_detections, self.last_frame = detections, frame
        return target_score(detections, self.target)

    def _remember_view(self, frame: Frame, detections: list[Detection]) -> torch.Tensor:
        """Record this view in the view memory (the head's angles read once); returns the
        memory's vector after it."""
        pan, tilt = self.robot.pan_tilt.angles()
        self.view_memory.update(self.robot.base.odometry().yaw + pan, tilt, detections, self.target,
                                frame.intrinsics)
        return torch.from_numpy(self.view_memory.vector(
            pan, tilt, self.robot.pan_tilt.pan_limits, self.robot.pan_tilt.tilt_limits,
            self.steps_taken / self.config.episode_steps,
        ))

    def _observation(self, score: float, episode_seed: int) -> TensorDict:
        target = torch.zeros(len(self.targets))
        target[self.targets.index(self.target)] = 1.0
        observation = TensorDict(
            {
                "mental_map": torch.from_numpy(self.mental_map.stack()),
                "frame": torch.from_numpy(
                    self.mental_map.stack()[-self.config.mental_map.channels_per_frame :]
                ),
                "target": target,
                "target_score": torch.tensor([score], dtype=torch.float32),
                "success": torch.tensor([score >= self.config.success_threshold]),
                "episode_seed": torch.tensor(episode_seed, dtype=torch.int64),
                "step_count": torch.tensor([self.steps_taken], dtype=torch.int64),
            },
            batch_size=[],
        )
        if self.config.view_memory.enabled:
            observation["view_memory"] = self._memory_vector
        return observation
