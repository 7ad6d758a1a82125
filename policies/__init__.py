"""Q-networks, DQN training and evaluation of the visual-search policy."""

from .actor import build_actor, trained_actor
from .config import SearchConfig, TrainConfig, load_search_config
from .qnet import MentalMapQNet, QNetConfig
from .replay import FrameStackReplay
from .train import SearchTrainer

__all__ = [
    "FrameStackReplay",
    "MentalMapQNet",
    "QNetConfig",
    "SearchConfig",
    "SearchTrainer",
    "TrainConfig",
    "build_actor",
    "load_search_config",
    "trained_actor",
]
