"""DQN training of the visual-search policy with TorchRL collectors, atomic checkpoints and
resume. A run folder holds `checkpoint.pt` (latest), `policy.pt` (the weights `train.export`
picks), the CSV log and `replay/`, the replay's journal that a resume refills the buffer from."""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from tensordict.nn import TensorDictSequential
from torch.optim.swa_utils import AveragedModel, get_ema_multi_avg_fn
from torchrl.modules import EGreedyModule
from torchrl.objectives import DQNLoss, HardUpdate, SoftUpdate
from torchrl.record.loggers.csv import CSVLogger
from tqdm import tqdm

from vigil.checkpoint import load_checkpoint, save_checkpoint
from vigil.config import ConfigError, to_dict
from vigil.envs.factory import make_search_env

from .actor import build_actor, vector_keys
from .augment import random_shift
from .collectors import RayCollection, collects_elsewhere, make_collector
from .config import SearchConfig, load_policy
from .qnet import as_network_input
from .replay import COLLECTOR_TRAJ, FrameStackReplay
from .replay_journal import ReplayJournal
from .report import training_hours


def make_logger(kind: str, run_dir: Path):
    """TorchRL's CSV logger, or its TensorBoard logger when that extra is installed."""
    if kind == "csv":
        return CSVLogger(exp_name="search", log_dir=str(run_dir))
    try:
        from torchrl.record.loggers.tensorboard import TensorboardLogger

        return TensorboardLogger(exp_name="search", log_dir=str(run_dir))
    except ImportError:
        raise ConfigError(
            "train.logger: tensorboard needs `pip install vigil[tensorboard]`; or use train.logger: csv"
        ) from None


@dataclass
class EpisodeTracker:
    """Per-trajectory returns and successes from collector batches."""

    window: int = 100
    running: dict[int, list[float]] = field(default_factory=dict)
    finished: list[tuple[float, bool]] = field(default_factory=list)

    def update(self, batch) -> None:
        traj = batch.get(COLLECTOR_TRAJ).reshape(-1).tolist()
        reward = batch["next", "reward"].reshape(-1).tolist()
        success = batch["next", "success"].reshape(-1).tolist()
        done = batch["next", "done"].reshape(-1).tolist()
        for t, r, s, d in zip(traj, reward, success, done, strict=True):
            ret, found = self.running.get(t, [0.0, 0.0])
            self.running[t] = [ret + r, max(found, float(s))]
            if d:
                ret, found = self.running.pop(t)
                self.finished.append((ret, bool(found)))
        self.finished = self.finished[-self.window :]

    def summary(self) -> dict[str, float]:
        if not self.finished:
            return {}
        returns, found = zip(*self.finished, strict=True)
        return {"episode_return": float(np.mean(returns)), "episode_success": float(np.mean(found))}


def start_from(actor: torch.nn.Module, path: str, config: SearchConfig) -> None:
    """Load the weights of the policy at `path` into `actor`, refusing one whose network or
    observations differ from `config`'s."""
    state, trained = load_policy(path)
    for part in ("qnet", "env.mental_map", "env.view_memory", "env.targets"):
        mine, theirs = (functools.reduce(getattr, part.split("."), c) for c in (config, trained))
        if mine != theirs:
            raise ConfigError(f"train.init: {path} was trained with another {part} ({theirs}, here {mine}); "
                              "fine-tune it with the network and observations it was trained with")
    actor.load_state_dict(state["actor"])


class SearchTrainer:
    def __init__(self, config: SearchConfig, run_dir: Path) -> None:
        self.config, self.run_dir = config, Path(run_dir)
        t = config.train
        torch.manual_seed(t.seed)
        if t.threads:
            torch.set_num_threads(t.threads)
        torch.set_flush_denormal(True)  # denormal floats slow CPU convolutions many times over
        self.env = make_search_env(config.env, seed=t.seed)
        self.actor = build_actor(self.env, config.qnet)
        if t.init:
            start_from(self.actor, t.init, config)
        self.egreedy = EGreedyModule(
            self.env.action_spec,
            t.eps_start,
            t.eps_end,
            annealing_num_steps=int(t.total_steps * t.eps_fraction),
        )
        self.policy = TensorDictSequential(self.actor, self.egreedy)
        self.loss = DQNLoss(
            self.actor,
            loss_function=t.loss,
            delay_value=True,
            double_dqn=t.double_dqn,
            action_space=self.env.action_spec,
        )
        self.loss.make_value_estimator(gamma=t.gamma)
        self.target_updater = (
            HardUpdate(self.loss, value_network_update_interval=t.target_update_interval)
            if t.target_update == "hard"
            else SoftUpdate(self.loss, tau=t.target_tau)
        )
        self.optimizer = torch.optim.Adam(self.loss.parameters(), lr=t.lr)
        self.average = (AveragedModel(self.actor, multi_avg_fn=get_ema_multi_avg_fn(1.0 - t.average_tau))
                        if t.export == "average" else None)
        m = config.env.mental_map
        keys = tuple(vector_keys(self.env))
        self.replay = FrameStackReplay(t.replay_size, m.history, m.channels_per_frame, t.gamma, t.n_steps,
                                       keys)
        self.journal = (ReplayJournal(self.run_dir / "replay", t.replay_size, keys)
                        if t.journal_replay else None)
        self.steps = 0
        self.updates = 0
        self.history: list[dict[str, float]] = []
        self.learn_s = 0.0  # s spent in gradient updates in this process (not kept over resumes)
        self.collector_nodes: list[str] = []  # the Ray node of each collector actor, when on Ray
        self.logger = make_logger(t.logger, self.run_dir)
        self._update_debt = 0.0

    @property
    def checkpoint_path(self) -> Path:
        return self.run_dir / "checkpoint.pt"

    def save(self) -> None:
        if self.journal:
            self.journal.flush(self.steps)
        state = {
            "actor": self.actor.state_dict(),
            "loss": self.loss.state_dict(),
            "egreedy": self.egreedy.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "steps": self.steps,
            "updates": self.updates,
            "history": self.history,
            "config": to_dict(self.config),
            "torch_rng": torch.get_rng_state(),
            **({"average": self.average.state_dict()} if self.average else {}),
        }
        save_checkpoint(self.checkpoint_path, state)
        save_checkpoint(
            self.run_dir / "policy.pt",
            {"actor": self.exported_weights(), "config": to_dict(self.config), "steps": self.steps},
        )

    def exported_weights(self) -> dict[str, torch.Tensor]:
        """The actor's weights that policy.pt holds (`train.export`), keyed as `actor.state_dict()`."""
        return self.average.module.state_dict() if self.average else self.actor.state_dict()

    def resume(self) -> None:
        state = load_checkpoint(self.checkpoint_path)
        self.actor.load_state_dict(state["actor"])
        self.loss.load_state_dict(state["loss"])
        self.egreedy.load_state_dict(state["egreedy"])
        self.optimizer.load_state_dict(state["optimizer"])
        self.steps, self.updates, self.history = state["steps"], state["updates"], state["history"]
        torch.set_rng_state(state["torch_rng"])
        if self.average:
            if "average" not in state:
                raise ConfigError(f"{self.checkpoint_path} holds no averaged weights: it was trained without "
                                  "train.export 'average'; resume it with the export it was trained with")
            self.average.load_state_dict(state["average"])
        if self.journal:
            self.journal.restore(self.replay, self.steps)

    def _learn(self, frames: int) -> float | None:
        t = self.config.train
        if len(self.replay) < max(t.learning_starts, t.batch_size):
            return None
        self._update_debt += frames * t.updates_per_step
        losses, start = [], time.perf_counter()
        while self._update_debt >= 1.0:
            self._update_debt -= 1.0
            sample = self.replay.sample(t.batch_size)
            if t.random_shift:
                sample["mental_map"] = random_shift(sample["mental_map"], t.random_shift)
                sample["next", "mental_map"] = random_shift(sample["next", "mental_map"], t.random_shift)
            for key in ("mental_map", ("next", "mental_map")):
                sample[key] = as_network_input(sample[key])
            loss = self.loss(sample)["loss"]
            self.optimizer.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(self.loss.parameters(), t.grad_clip)
            self.optimizer.step()
            self.target_updater.step()
            if self.average:
                self.average.update_parameters(self.actor)
            self.updates += 1
            losses.append(loss.item())
        self.learn_s += time.perf_counter() - start
        return float(np.mean(losses)) if losses else None

    @property
    def wall_s(self) -> float:
        """Training wall time so far, over resumes: the history's batches, each its steps over
        its rate."""
        return training_hours(self.history) * 3600.0

    def _out_of_time(self) -> bool:
        budget = self.config.train.time_budget_s
        return budget > 0 and self.wall_s >= budget

    def train(self, progress: bool = True) -> Path:
        t = self.config.train
        remaining = t.total_steps - self.steps
        if remaining <= 0 or self._out_of_time():  # a finished run: export its policy again
            self.save()
            return self.run_dir / "policy.pt"
        collector = make_collector(t, self.config.env, self.env, self.policy, remaining,
                                   first_seed=t.seed * 1000 + self.steps)
        if isinstance(collector, RayCollection):
            self.collector_nodes = collector.nodes
        tracker = EpisodeTracker()
        start, next_checkpoint = time.time(), self.steps + t.checkpoint_every
        bar = tqdm(
            total=t.total_steps, initial=self.steps, disable=not progress, unit="step", desc="train-search"
        )
        try:
            for batch in collector:
                frames = batch.numel()
                self.replay.extend(batch)
                if self.journal:
                    self.journal.record(batch)
                self.egreedy.step(frames)
                self.steps += frames
                tracker.update(batch)
                loss = self._learn(frames)
                if collects_elsewhere(t):
                    collector.update_policy_weights_()
                elapsed, start = time.time() - start, time.time()
                record = {
                    "step": self.steps,
                    "epsilon": float(self.egreedy.eps),
                    **tracker.summary(),
                    "steps_per_s": frames / max(1e-9, elapsed),
                }
                if loss is not None:
                    record["loss"] = loss
                self.history.append(record)
                for key, value in record.items():
                    if key != "step":
                        self.logger.log_scalar(key, value, step=self.steps)
                bar.update(frames)
                bar.set_postfix(
                    {k: round(v, 3) for k, v in record.items() if k in ("episode_success", "loss")}
                )
                if self.steps >= next_checkpoint:
                    self.save()
                    next_checkpoint += t.checkpoint_every
                if self._out_of_time():
                    break
        finally:
            collector.shutdown()
            bar.close()
        self.save()
        return self.run_dir / "policy.pt"
