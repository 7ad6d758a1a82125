"""The Q-network reads uint8 maps or maps converted once for several forward passes."""

from __future__ import annotations

import pytest
import torch

from vigil.policies.qnet import MentalMapQNet, QNetConfig, as_network_input

pytestmark = pytest.mark.fast


def test_converted_maps_give_the_same_q_values_as_uint8_maps():
    torch.manual_seed(0)
    net = MentalMapQNet(in_channels=4, size=48, vector_size=3, n_actions=8, config=QNetConfig(dueling=True))
    maps = torch.randint(0, 256, (5, 4, 48, 48), dtype=torch.uint8)
    vectors = torch.rand(5, 3)
    converted = as_network_input(maps)
    assert converted.dtype == torch.float32 and converted.min() >= 0.0 and converted.max() <= 1.0
    assert as_network_input(converted) is converted  # float maps are not converted again
    assert torch.allclose(net(maps, vectors), net(converted, vectors))
