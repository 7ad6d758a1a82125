"""Random-shift augmentation (DrQ): pad by replication, crop back at a random offset, the
same offset for every frame of a stack. Samples are shifted in a few groups, one offset per
group; a shift is a slice joined to its replicated edge, so stacks stay uint8."""

from __future__ import annotations

import torch


def _shift(x: torch.Tensor, offset: int, dim: int) -> torch.Tensor:
    """`x` moved by `offset` along `dim` (positive: content moves towards index 0), the edge
    it uncovers filled by replicating the nearest row or column."""
    if offset == 0:
        return x
    n, k = x.shape[dim], abs(offset)
    sizes = list(x.shape)
    sizes[dim] = k
    if offset > 0:
        return torch.cat([x.narrow(dim, k, n - k), x.narrow(dim, n - 1, 1).expand(sizes)], dim=dim)
    return torch.cat([x.narrow(dim, 0, 1).expand(sizes), x.narrow(dim, 0, n - k)], dim=dim)


def random_shift(
    stacks: torch.Tensor, pad: int, groups: int = 4, generator: torch.Generator | None = None
) -> torch.Tensor:
    if pad <= 0:
        return stacks
    shifted = []
    for chunk in stacks.chunk(groups):
        dx, dy = (int(v) - pad for v in torch.randint(0, 2 * pad + 1, (2,), generator=generator))
        shifted.append(_shift(_shift(chunk, dy, -2), dx, -1))
    return torch.cat(shifted)
