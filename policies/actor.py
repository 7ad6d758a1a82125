"""The Q-value actor over an environment's specs."""

from __future__ import annotations

from torchrl.modules import QValueActor

from vigil.envs.visual_search import VisualSearchEnv

from .qnet import MentalMapQNet, QNetConfig


def build_actor(env: VisualSearchEnv, config: QNetConfig) -> QValueActor:
    m = env.config.mental_map
    qnet = MentalMapQNet(
        m.history * m.channels_per_frame, m.size, len(env.targets), env.action_spec.shape[-1], config
    )
    return QValueActor(qnet, in_keys=["mental_map", "target"], spec=env.action_spec)
