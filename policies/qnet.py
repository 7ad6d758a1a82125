"""Q-networks over mental maps: the paper's 3 conv + ReLU and 2 fully connected layers, with
the target class (and any other vector input, such as the view memory) joined before the fully
connected part; a dueling head as an option."""

from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn

# (out_channels, kernel, stride) per conv layer: the paper's filters and strides
CONV_STACK = ((8, 4, 2), (64, 8, 4), (128, 4, 2))


@dataclass(frozen=True)
class QNetConfig:
    hidden: int = 512
    dueling: bool = False


def as_network_input(mental_map: torch.Tensor) -> torch.Tensor:
    """uint8 maps as floats in [0, 1]; float maps are taken as converted already, so a batch
    that several forward passes read (the next states, for the online and the target network)
    is converted once."""
    if mental_map.dtype != torch.uint8:
        return mental_map
    return mental_map.to(torch.float32).mul_(1.0 / 255.0)


class MentalMapQNet(nn.Module):
    def __init__(self, in_channels: int, size: int, vector_size: int, n_actions: int, config: QNetConfig):
        super().__init__()
        layers: list[nn.Module] = []
        channels = in_channels
        for out, kernel, stride in CONV_STACK:
            layers += [nn.Conv2d(channels, out, kernel, stride), nn.ReLU()]
            channels = out
        self.conv = nn.Sequential(*layers, nn.Flatten())
        minimum = 1
        for _, kernel, stride in reversed(CONV_STACK):
            minimum = (minimum - 1) * stride + kernel
        if size < minimum:
            raise ValueError(
                f"mental_map.size {size} is too small for the conv stack; use at least {minimum}"
            )
        with torch.no_grad():
            features = self.conv(torch.zeros(1, in_channels, size, size)).shape[-1]
        self.dueling = config.dueling
        self.hidden = nn.Sequential(nn.Linear(features + vector_size, config.hidden), nn.ReLU())
        self.advantage = nn.Linear(config.hidden, n_actions)
        self.value = nn.Linear(config.hidden, 1) if config.dueling else None

    def forward(self, mental_map: torch.Tensor, *vectors: torch.Tensor) -> torch.Tensor:
        """Q-values from the maps (..., C, H, W), uint8 or already `as_network_input`, and
        vectors (..., n), joined in order."""
        batch_shape = mental_map.shape[:-3]
        x = as_network_input(mental_map.reshape(-1, *mental_map.shape[-3:]))
        flat = [v.reshape(-1, v.shape[-1]) for v in vectors]
        h = self.hidden(torch.cat([self.conv(x), *flat], dim=-1))
        q = self.advantage(h)
        if self.value is not None:
            q = self.value(h) + q - q.mean(dim=-1, keepdim=True)
        return q.reshape(*batch_shape, -1)
