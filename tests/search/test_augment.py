import pytest
import torch
import torch.nn.functional as F

from vigil.policies.augment import random_shift

pytestmark = pytest.mark.fast


def test_random_shift_is_a_replicate_padded_crop_with_one_offset_per_stack():
    stacks = torch.randint(0, 256, (8, 6, 12, 12), dtype=torch.uint8)
    shifted = random_shift(stacks, pad=3, groups=8, generator=torch.Generator().manual_seed(1))
    assert shifted.dtype == torch.uint8 and shifted.shape == stacks.shape
    padded = F.pad(stacks.float(), (3, 3, 3, 3), mode="replicate").to(torch.uint8)
    moved = 0
    for k in range(8):
        crops = [(dy, dx) for dy in range(7) for dx in range(7)
                 if torch.equal(padded[k, :, dy : dy + 12, dx : dx + 12], shifted[k])]
        assert crops, f"stack {k} is not a crop of its padded self"
        moved += (3, 3) not in crops
    assert moved > 0


def test_random_shift_off_returns_the_stacks():
    stacks = torch.zeros(2, 3, 8, 8, dtype=torch.uint8)
    assert random_shift(stacks, pad=0) is stacks
