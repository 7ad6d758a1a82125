"""The skills' configuration: one part per skill (`skills.<part>.<key>` in a run config)."""

from __future__ import annotations

from dataclasses import dataclass, field

from vigil.envs.config import ActionSteps

from ..lid import LidConfig
from ..navigation import NavigationConfig
from .approach import ApproachConfig
from .arm import ArmMotionConfig
from .container_view import ContainerViewConfig
from .grasp import GraspConfig
from .grasp_planning import GraspPlanningConfig
from .hand_over import HandOverConfig
from .place import PlaceConfig


@dataclass(frozen=True)
class SkillConfig:
    arm: ArmMotionConfig = field(default_factory=ArmMotionConfig)
    approach: ApproachConfig = field(default_factory=ApproachConfig)
    grasp_planning: GraspPlanningConfig = field(default_factory=GraspPlanningConfig)
    grasp: GraspConfig = field(default_factory=GraspConfig)
    place: PlaceConfig = field(default_factory=PlaceConfig)
    container_view: ContainerViewConfig = field(default_factory=ContainerViewConfig)
    hand_over: HandOverConfig = field(default_factory=HandOverConfig)
    lid: LidConfig = field(default_factory=LidConfig)
    navigation: NavigationConfig = field(default_factory=NavigationConfig)
    search_steps: ActionSteps = field(default_factory=ActionSteps)
