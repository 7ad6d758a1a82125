"""The Q-value actor over an environment's specs."""

from __future__ import annotations

from torchrl.modules import QValueActor

from vigil.envs.visual_search import VisualSearchEnv

from .config import search_config_of
from .qnet import MentalMapQNet, QNetConfig


def vector_keys(env: VisualSearchEnv) -> list[str]:
    """The vector observations the Q-network reads beside the mental map, in order."""
    return ["target", *(["view_memory"] if env.config.view_memory.enabled else [])]


def build_actor(env: VisualSearchEnv, config: QNetConfig) -> QValueActor:
    m = env.config.mental_map
    keys = vector_keys(env)
    vector_size = sum(env.observation_spec[k].shape[-1] for k in keys)
    channels = m.history * m.channels_per_frame
    qnet = MentalMapQNet(channels, m.size, vector_size, env.action_spec.shape[-1], config)
    return QValueActor(qnet, in_keys=["mental_map", *keys], spec=env.action_spec)


def trained_actor(env: VisualSearchEnv, state: dict) -> QValueActor:
    """The actor of a `vigil train-search` checkpoint (`state` as loaded), for `env`, in eval mode."""
    actor = build_actor(env, search_config_of(state).qnet)
    actor.load_state_dict(state["actor"])
    return actor.eval()
