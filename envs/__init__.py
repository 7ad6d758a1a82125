"""TorchRL environments built on hal.Robot."""

from .config import SearchEnvConfig
from .factory import make_search_env
from .scene import Scene, SimScene, StaticScene
from .visual_search import SearchAction, VisualSearchEnv, search_reward

__all__ = ["Scene", "SearchAction", "SearchEnvConfig", "SimScene", "StaticScene", "VisualSearchEnv",
           "make_search_env", "search_reward"]
