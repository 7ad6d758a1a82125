"""Configuration of the simulated world (no SAPIEN import here)."""

from __future__ import annotations

from dataclasses import dataclass, field

from vigil.config import check

from ..language import MOVABLE_CLASSES
from .camera_noise import CameraNoiseConfig
from .odometry_drift import OdometryDriftConfig

SHADERS = ("default", "minimal")  # SAPIEN's camera shaders the world can render with


@dataclass(frozen=True)
class LayoutConfig:
    """How a seed randomises the lab: furniture jitter, which objects, where."""

    room_size: float = 6.0  # m, square room
    movable_min: int = 3  # movable objects placed per scene (besides distractors)
    movable_max: int = 6
    distractors_max: int = 2  # extra copies of movable classes
    furniture_jitter: float = 0.3  # m, random shift of each furniture piece
    yaw_jitter_deg: float = 20.0
    toolbox_lid_open: bool = False
    require: tuple[str, ...] = ()  # movable classes every layout must contain

    def __post_init__(self) -> None:
        check(3.0 <= self.room_size <= 20.0, f"room_size: {self.room_size} is outside [3, 20]")
        check(0 <= self.movable_min <= self.movable_max, "need 0 <= movable_min <= movable_max")
        check(self.movable_max <= 6, "movable_max: at most 6 (one per movable class)")
        check(self.distractors_max >= 0, "distractors_max must be >= 0")
        unknown = sorted(set(self.require) - set(MOVABLE_CLASSES))
        check(
            not unknown,
            f"require: unknown object class(es) {', '.join(unknown)}; valid: {', '.join(MOVABLE_CLASSES)}",
        )
        check(len(set(self.require)) <= self.movable_max, "require: more classes than movable_max")


@dataclass(frozen=True)
class SimConfig:
    """SAPIEN world: physics rate, seed, layout and ground-truth outputs."""

    seed: int = 0
    physics_hz: float = 240.0
    layout: LayoutConfig = field(default_factory=LayoutConfig)
    segmentation: bool = True  # attach ground-truth instance segmentation to frames
    camera_noise: CameraNoiseConfig = field(default_factory=CameraNoiseConfig)  # off unless enabled
    odometry_drift: OdometryDriftConfig = field(default_factory=OdometryDriftConfig)  # off unless enabled
    ambient_light: float = 0.35
    grasp_tolerance: float = 0.02  # m of slack around an object between the finger pads
    person_reach: float = 0.5  # m; the person reaches for an object released this close to the hand
    # SAPIEN's camera shader: "default" (deferred lighting, shadows) or "minimal" (one forward
    # pass, plainer light; on a CPU Vulkan driver cheaper only while other processes render too:
    # for training on ground-truth segmentation, where the colours do not matter)
    shader: str = "default"

    def __post_init__(self) -> None:
        check(self.shader in SHADERS, f"shader: {self.shader!r} is not one of {', '.join(SHADERS)}")
        check(30.0 <= self.physics_hz <= 2000.0, f"physics_hz: {self.physics_hz} is outside [30, 2000]")
        check(self.seed >= 0, f"seed: {self.seed} must be >= 0")
