"""Random-shift augmentation (DrQ): pad by replication, crop back at a random offset, the
same offset for every frame of a stack. Samples are shifted in a few groups, one offset per
group, which keeps the cost to a few slices per batch."""

from __future__ import annotations

import torch
import torch.nn.functional as F


def random_shift(
    stacks: torch.Tensor, pad: int, groups: int = 4, generator: torch.Generator | None = None
) -> torch.Tensor:
    if pad <= 0:
        return stacks
    batch, _, height, width = stacks.shape
    padded = F.pad(stacks.float(), (pad, pad, pad, pad), mode="replicate")
    out = torch.empty_like(stacks)
    for chunk in torch.arange(batch).chunk(groups):
        dx, dy = (int(v) for v in torch.randint(0, 2 * pad + 1, (2,), generator=generator))
        out[chunk] = padded[chunk, :, dy : dy + height, dx : dx + width].to(stacks.dtype)
    return out
