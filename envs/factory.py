"""Build a visual-search environment from its config, on the backend its robot config names,
with the detector its config names."""

from __future__ import annotations

from typing import Any

from vigil.config import ConfigError
from vigil.hal import Robot, load_robot_config, make_robot
from vigil.perception.detection import Detector
from vigil.perception.detector_config import make_detector

from .config import SearchEnvConfig
from .scene import SimScene, StaticScene
from .visual_search import VisualSearchEnv


def make_search_env(
    config: SearchEnvConfig, seed: int | None = None, robot_overrides: dict[str, Any] | None = None
) -> VisualSearchEnv:
    """The environment of `config`; `robot_overrides` change values of its robot config
    (dotted keys, e.g. {"sim.shader": "default"}). The camera renders at the size the detector
    works at (the learned detector's training renders), unless the overrides say otherwise."""
    detector = make_detector(config.detector)
    overrides = {**camera_size(detector), **(robot_overrides or {})}
    robot = make_robot(load_robot_config(config.robot_config, overrides)).connect()
    try:
        require_segmentation(robot, detector, config)
    except ConfigError:
        robot.close()
        raise
    scene = SimScene(robot) if robot.world is not None else StaticScene(config.targets)
    env = VisualSearchEnv(robot, detector, scene, config)
    if seed is not None:
        env.set_seed(seed)
    return env


def camera_size(detector: Detector) -> dict[str, int]:
    """Robot-config overrides that give the camera the detector's frame size (none if any size does)."""
    if detector.frame_size is None:
        return {}
    width, height = detector.frame_size
    return {"camera.width": width, "camera.height": height}


def require_segmentation(robot: Robot, detector: Detector, config: SearchEnvConfig) -> None:
    """Refuse, at start, a detector that reads ground-truth segmentation on frames without it."""
    if detector.needs_segmentation and robot.camera.read().segmentation is None:
        raise ConfigError(
            f"env.detector.backend: 'sim' reads the simulator's ground-truth segmentation, which the "
            f"frames of robot config {config.robot_config!r} do not carry; set env.detector.backend=learned "
            "(the detector on the camera's pixels), or use a simulated robot with sim.segmentation: true")
