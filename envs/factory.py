"""Build a visual-search environment from its config, on the backend its robot config names."""

from __future__ import annotations

from typing import Any

from vigil.hal import load_robot_config, make_robot
from vigil.perception.sim_detector import SimDetector

from .config import SearchEnvConfig
from .scene import SimScene, StaticScene
from .visual_search import VisualSearchEnv


def make_search_env(
    config: SearchEnvConfig, seed: int | None = None, robot_overrides: dict[str, Any] | None = None
) -> VisualSearchEnv:
    """The environment of `config`; `robot_overrides` change values of its robot config
    (dotted keys, e.g. {"sim.shader": "default"})."""
    robot = make_robot(load_robot_config(config.robot_config, robot_overrides)).connect()
    scene = SimScene(robot) if hasattr(robot, "world") else StaticScene(config.targets)
    env = VisualSearchEnv(robot, SimDetector(config.detector), scene, config)
    if seed is not None:
        env.set_seed(seed)
    return env
