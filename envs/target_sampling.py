"""Which class a training episode searches for. `uniform` draws among the classes present, as
evaluation always does; `adaptive` draws a class more often the less often its recent training
episodes found it, so experience goes to the hard targets (small objects far away) rather than
to furniture that is found within a few steps from anywhere."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from vigil.config import check


@dataclass(frozen=True)
class TargetSamplingConfig:
    mode: Literal["uniform", "adaptive"] = "uniform"
    smoothing: float = 0.05  # weight of a class's newest episode in its running success rate
    floor: float = 0.2  # least weight of a class, so that classes already mastered stay in practice

    def __post_init__(self) -> None:
        check(self.mode in ("uniform", "adaptive"), f"target_sampling.mode: {self.mode!r} is not "
              "'uniform' or 'adaptive'")
        check(0.0 < self.smoothing <= 1.0, f"target_sampling.smoothing: {self.smoothing} is outside (0, 1]")
        check(0.0 < self.floor <= 1.0, f"target_sampling.floor: {self.floor} is outside (0, 1]")


class TargetSampler:
    """Draws targets and keeps, per class, a running rate of training episodes that found it."""

    def __init__(self, config: TargetSamplingConfig, classes: tuple[str, ...]) -> None:
        self.config = config
        self.success = dict.fromkeys(classes, 0.0)

    def weights(self, candidates: list[str]) -> np.ndarray:
        """Probabilities of drawing each of `candidates`."""
        if self.config.mode == "uniform":
            raw = np.ones(len(candidates))
        else:
            raw = np.array([max(1.0 - self.success[c], self.config.floor) for c in candidates])
        return raw / raw.sum()

    def draw(self, candidates: list[str], rng: np.random.Generator) -> str:
        if self.config.mode == "uniform":  # the draw every earlier version made from a seed
            return str(rng.choice(candidates))
        return str(rng.choice(candidates, p=self.weights(candidates)))

    def record(self, target: str, found: bool) -> None:
        """Count an episode that ended, `found` when its target was detected in it."""
        self.success[target] += self.config.smoothing * (float(found) - self.success[target])
