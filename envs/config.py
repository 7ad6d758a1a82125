"""Configuration of the visual-search environment."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from vigil.config import check
from vigil.hal.language import DETECTABLE_CLASSES
from vigil.perception.detector_config import DetectorConfig
from vigil.perception.mental_map import MentalMapConfig

from .target_sampling import TargetSamplingConfig
from .view_memory import ViewMemoryConfig

SEARCH_TARGETS = DETECTABLE_CLASSES


@dataclass(frozen=True)
class ActionSteps:
    pan_deg: float = 20.0
    tilt_deg: float = 12.0
    move: float = 0.25  # m
    turn_deg: float = 30.0
    speed: float = 0.5  # m/s while moving
    turn_rate: float = 1.5  # rad/s while turning


@dataclass(frozen=True)
class RewardConfig:
    """The paper's reward: scale * score ** power when the target's score exceeds
    `threshold`, else `penalty`."""

    scale: float = 50.0
    power: float = 5.0
    threshold: float = 0.3
    penalty: float = -0.1


@dataclass(frozen=True)
class SearchEnvConfig:
    mode: Literal["train", "eval"] = "train"  # eval episodes end on success
    episode_steps: int = 50
    success_threshold: float = 0.5  # the detector's decision threshold
    random_start_actions: tuple[int, int] = (1, 3)
    start_tilt_deg: tuple[float, float] = (-35.0, 15.0)
    start_pan_deg: tuple[float, float] = (-90.0, 90.0)
    targets: tuple[str, ...] = SEARCH_TARGETS
    target_sampling: TargetSamplingConfig = field(default_factory=TargetSamplingConfig)  # training only
    steps: ActionSteps = field(default_factory=ActionSteps)
    reward: RewardConfig = field(default_factory=RewardConfig)
    mental_map: MentalMapConfig = field(default_factory=MentalMapConfig)
    view_memory: ViewMemoryConfig = field(default_factory=ViewMemoryConfig)
    # sim: the simulator's noisy detector (reads ground-truth segmentation: training and oracle
    # ablations); learned: the Faster R-CNN on the camera's pixels, as on a real robot
    detector: DetectorConfig = field(default_factory=DetectorConfig)
    robot_config: str = "search/robot"  # built-in name or path of the robot config

    def __post_init__(self) -> None:
        check(self.episode_steps >= 1, "episode_steps must be >= 1")
        check(0 < self.success_threshold <= 1, "success_threshold must be in (0, 1]")
        low, high = self.random_start_actions
        check(0 <= low <= high, "random_start_actions: need 0 <= low <= high")
        unknown = sorted(set(self.targets) - set(SEARCH_TARGETS))
        check(
            not unknown,
            f"targets: unknown class(es) {', '.join(unknown)}; valid: {', '.join(SEARCH_TARGETS)}",
        )
