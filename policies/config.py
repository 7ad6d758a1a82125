"""Configuration of visual-search training: environment, Q-network and DQN recipe."""

from __future__ import annotations

import copy
import functools
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Literal

from vigil.config import ConfigError, check, from_dict, load_yaml, resolve_config_path
from vigil.envs.config import SearchEnvConfig

from .qnet import QNetConfig

DEFAULT_POLICY = Path(str(resources.files("vigil.policies").joinpath("weights/search.pt")))


@dataclass(frozen=True)
class TrainConfig:
    total_steps: int = 200_000  # environment steps
    time_budget_s: float = 0.0  # wall-clock seconds after which training ends early (0: no limit)
    frames_per_batch: int = 100  # environment steps per collector batch
    updates_per_step: float = 0.25  # gradient updates per environment step (0.25: every 4 steps)
    replay_size: int = 1000
    learning_starts: int = 160
    batch_size: int = 32
    gamma: float = 0.99
    n_steps: int = 1
    double_dqn: bool = False
    loss: Literal["l2", "smooth_l1"] = "l2"
    lr: float = 2.5e-4
    grad_clip: float = 10.0
    target_update: Literal["hard", "soft"] = "hard"
    target_update_interval: int = 1000  # gradient updates between hard target updates
    target_tau: float = 0.005  # soft target updates
    # the weights policy.pt holds: the online network's, or an exponential average of them kept
    # for export alone, over about 1 / average_tau updates
    export: Literal["online", "average"] = "online"
    average_tau: float = 0.001
    eps_start: float = 1.0
    eps_end: float = 0.1
    eps_fraction: float = 0.5  # of total_steps over which epsilon anneals linearly
    random_shift: int = 0  # pixels of random-shift augmentation (0: off)
    workers: int = 1  # collectors: >1 runs a MultiSyncCollector over that many processes
    collector: Literal["local", "ray"] = "local"  # ray: one Ray actor per worker (the `distributed` extra)
    ray_address: str = ""  # "" starts a Ray instance on this machine; "auto" or an address joins a cluster
    checkpoint_every: int = 10_000  # environment steps
    journal_replay: bool = True  # keep the replay's batches beside checkpoints, for --resume
    seed: int = 0
    init: str = ""  # a policy.pt to start from (fine-tuning, e.g. on another detector); "": random weights
    logger: Literal["csv", "tensorboard"] = "csv"  # tensorboard needs the `tensorboard` extra
    threads: int = 0  # torch threads for learning; 0 keeps torch's default (1 holds up better under load)

    def __post_init__(self) -> None:
        check(
            self.total_steps > 0 and self.frames_per_batch > 0, "total_steps and frames_per_batch must be > 0"
        )
        check(self.replay_size >= self.batch_size, "replay_size must be >= batch_size")
        check(self.n_steps >= 1, "n_steps must be >= 1")
        check(0.0 < self.eps_fraction <= 1.0, "eps_fraction must be in (0, 1]")
        check(self.workers >= 1, "workers must be >= 1")
        check(self.collector in ("local", "ray"), f"collector: {self.collector!r} is not 'local' or 'ray'")
        check(self.collector == "local" or self.frames_per_batch % self.workers == 0,
              f"frames_per_batch: {self.frames_per_batch} does not split evenly over {self.workers} "
              "Ray workers")
        check(self.updates_per_step > 0, "updates_per_step must be > 0")
        check(self.time_budget_s >= 0, "time_budget_s must be >= 0 (0: no limit)")
        check(self.export in ("online", "average"), f"export: {self.export!r} is not 'online' or 'average'")
        check(0.0 < self.average_tau <= 1.0, f"average_tau: {self.average_tau} is outside (0, 1]")


@dataclass(frozen=True)
class SearchConfig:
    env: SearchEnvConfig = field(default_factory=SearchEnvConfig)
    qnet: QNetConfig = field(default_factory=QNetConfig)
    train: TrainConfig = field(default_factory=TrainConfig)


def load_policy(path: str | Path | None = None) -> tuple[dict, SearchConfig]:
    """A `vigil train-search` policy file (None: the shipped policy) and the config it was
    trained with; a missing or corrupt file is refused with its name."""
    from vigil.checkpoint import load_checkpoint

    state = load_checkpoint(path or DEFAULT_POLICY, "search policy", required=("actor", "config"),
                            hint="pass a policy.pt written by `vigil train-search`")
    return state, search_config_of(state)


def search_config_of(state: dict) -> SearchConfig:
    """The config a checkpoint was trained with. Files written before the detector seam hold
    the simulated detector's settings directly under env.detector; they are read as such.
    Files written before a `RETIRED` option was removed are read without it."""
    data = _without_retired(state["config"])
    detector = data.get("env", {}).get("detector")
    if isinstance(detector, dict) and "backend" not in detector:
        data = {**data, "env": {**data["env"], "detector": {"backend": "sim", "sim": detector}}}
    return from_dict(SearchConfig, data)


# Options tried and not adopted, since removed (their results: docs/experiments.md), each with
# whether a stored value of it trained as the code without the option does.
RETIRED: dict[str, Callable[[Any], bool]] = {
    "env.last_action": lambda value: not value["enabled"],
    "env.reward.success_bonus": lambda value: value == 0.0,
    "qnet.conv": lambda value: value == "paper",
}


def _without_retired(data: dict) -> dict:
    """A stored config without the retired options; one that trained with a retired option is
    refused, naming it."""
    data = copy.deepcopy(data)
    for dotted, inert in RETIRED.items():
        *parents, leaf = dotted.split(".")
        node = functools.reduce(lambda d, key: d.get(key, {}), parents, data)
        if leaf in node and not inert(node.pop(leaf)):
            raise ConfigError(f"{dotted}: this policy was trained with an option since removed "
                              "(docs/experiments.md); run it with the vigil it was trained with")
    return data


def load_search_config(
    name_or_path: str | Path = "search/fast", overrides: dict | None = None
) -> SearchConfig:
    from vigil.config import replace

    config = from_dict(SearchConfig, load_yaml(resolve_config_path(name_or_path)))
    return replace(config, overrides) if overrides else config
