"""Training of the learned detector on renders of the lab: an 80/20 split of the training
layouts, mAP@0.5 per class on the validation part and on a held-out set from unseen seeds,
atomic checkpoints and resume. A run folder holds `renders.npz`, `holdout.npz`,
`checkpoint.pt` (latest) and `log.csv`; the exported weights carry the metrics."""

from __future__ import annotations

import csv
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from vigil.checkpoint import load_checkpoint, save_checkpoint
from vigil.config import check, from_dict, load_yaml, replace, resolve_config_path

from .average_precision import average_precision
from .detector_data import RenderConfig, RenderSet, render_set
from .learned_detector import DEFAULT_WEIGHTS, DetectorModelConfig, build_model, to_tensor


@dataclass(frozen=True)
class TrainConfig:
    iterations: int = 6000
    time_budget_s: float = 0.0  # stop when training has run this long (0: no limit); the decay follows it
    batch_size: int = 4
    learning_rate: float = 1e-3  # AdamW, cosine decay after a linear warm-up
    weight_decay: float = 1e-4
    warmup: int = 200
    flip: bool = True  # random horizontal flips
    validation_fraction: float = 0.2  # of the training layouts (the paper's 80/20 split)
    checkpoint_every: int = 200
    seed: int = 0

    def __post_init__(self) -> None:
        check(self.iterations >= 1 and self.batch_size >= 1, "need iterations >= 1 and batch_size >= 1")
        check(0.0 < self.validation_fraction < 1.0,
              f"validation_fraction: {self.validation_fraction} is outside (0, 1)")
        check(self.learning_rate > 0, "learning_rate must be > 0")
        check(self.checkpoint_every >= 1, "checkpoint_every must be >= 1")


@dataclass(frozen=True)
class DetectorTrainingConfig:
    backend: str = "backend/sim"
    model: DetectorModelConfig = field(default_factory=DetectorModelConfig)
    renders: RenderConfig = field(default_factory=RenderConfig)
    holdout: RenderConfig = field(default_factory=lambda: RenderConfig(first_seed=50_000, layouts=25))
    train: TrainConfig = field(default_factory=TrainConfig)

    def __post_init__(self) -> None:
        train = set(range(self.renders.first_seed, self.renders.first_seed + self.renders.layouts))
        held = set(range(self.holdout.first_seed, self.holdout.first_seed + self.holdout.layouts))
        check(not train & held, "holdout: its seeds overlap the training seeds")


def load_detector_config(name_or_path: str = "perception/detector", overrides: dict | None = None
                         ) -> DetectorTrainingConfig:
    config = from_dict(DetectorTrainingConfig, load_yaml(resolve_config_path(name_or_path)), "detector")
    return replace(config, overrides) if overrides else config


def split_by_layout(renders: RenderSet, fraction: float, seed: int) -> tuple[RenderSet, RenderSet]:
    """(train, validation): whole layouts go to one side, `fraction` of them to validation."""
    layouts = np.unique(renders.seeds)
    rng = np.random.default_rng(seed)
    held = set(rng.choice(layouts, size=max(1, int(round(fraction * len(layouts)))), replace=False).tolist())
    validation = np.isin(renders.seeds, list(held))
    return renders.subset(np.flatnonzero(~validation)), renders.subset(np.flatnonzero(validation))


class DetectorTrainer:
    def __init__(self, config: DetectorTrainingConfig, run_dir: str | Path) -> None:
        self.config = config
        self.run_dir = Path(run_dir)
        self.model = build_model(config.model)
        self.optimiser = torch.optim.AdamW(self.model.parameters(), lr=config.train.learning_rate,
                                           weight_decay=config.train.weight_decay)
        self.iteration = 0
        self.elapsed = 0.0  # s of training so far, across resumes
        self.started_from: dict = {}  # the exported weights this run began from, with their metrics
        self._rng = np.random.default_rng(config.train.seed)
        torch.manual_seed(config.train.seed)
        torch.set_flush_denormal(True)  # denormal values slow CPU training by an order of magnitude

    @property
    def checkpoint_path(self) -> Path:
        return self.run_dir / "checkpoint.pt"

    # -- data ---------------------------------------------------------------------------------
    def renders(self, progress: bool = True) -> tuple[RenderSet, RenderSet]:
        """(training renders, held-out renders), rendered once and cached in the run folder."""
        paths = (self.run_dir / "renders.npz", self.run_dir / "holdout.npz")
        if all(p.is_file() for p in paths):
            return RenderSet.load(paths[0]), RenderSet.load(paths[1])
        from vigil.hal import load_robot_config, make_robot

        robot = make_robot(load_robot_config(self.config.backend)).connect()
        try:
            made = tuple(render_set(robot, self.config.model.classes, c, progress=progress)
                         for c in (self.config.renders, self.config.holdout))
        finally:
            robot.close()
        for path, renders in zip(paths, made, strict=True):
            renders.save(path)
        return made

    def _batch(self, renders: RenderSet) -> tuple[list[torch.Tensor], list[dict[str, torch.Tensor]]]:
        images, targets = [], []
        for i in self._rng.integers(0, len(renders), self.config.train.batch_size):
            image, boxes = renders.images[i], renders.boxes[i].copy()
            if self.config.train.flip and self._rng.random() < 0.5:
                image = image[:, ::-1]
                boxes[:, [0, 2]] = image.shape[1] - boxes[:, [2, 0]]
            images.append(to_tensor(image))
            targets.append({"boxes": torch.from_numpy(boxes).float(),
                            "labels": torch.from_numpy(renders.labels[i] + 1)})
        return images, targets

    # -- training -------------------------------------------------------------------------------
    def _learning_rate(self) -> float:
        t = self.config.train
        if self.iteration < t.warmup:
            return t.learning_rate * (self.iteration + 1) / t.warmup
        progress = (self.iteration - t.warmup) / max(1, t.iterations - t.warmup)
        if t.time_budget_s:
            progress = max(progress, self.elapsed / t.time_budget_s)
        return t.learning_rate * 0.5 * (1.0 + np.cos(np.pi * min(1.0, progress)))

    def step(self, renders: RenderSet) -> float:
        """One optimiser step on a random batch; returns the total loss."""
        self.model.train()
        for group in self.optimiser.param_groups:
            group["lr"] = self._learning_rate()
        images, targets = self._batch(renders)
        loss = sum(self.model(images, targets).values())
        self.optimiser.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self.model.parameters(), 10.0)
        self.optimiser.step()
        self.iteration += 1
        return loss.item()

    def save(self) -> None:
        save_checkpoint(self.checkpoint_path, {
            "model": self.model.state_dict(), "optimiser": self.optimiser.state_dict(),
            "iteration": self.iteration, "elapsed": self.elapsed, "rng": self._rng.bit_generator.state,
            "torch_rng": torch.get_rng_state(), "config": self.config, "started_from": self.started_from})

    def resume(self) -> None:
        state = load_checkpoint(self.checkpoint_path)
        self.model.load_state_dict(state["model"])
        self.optimiser.load_state_dict(state["optimiser"])
        self.iteration = state["iteration"]
        self.elapsed = state["elapsed"]
        self.started_from = state.get("started_from", {})
        self._rng.bit_generator.state = state["rng"]
        torch.set_rng_state(state["torch_rng"])

    def start_from(self, weights: str | Path) -> None:
        """Begin from exported weights (a fresh optimiser and schedule): training on from a
        shipped detector after its run folder is gone."""
        saved = load_checkpoint(weights, "detector weights", required=("model", "model_config"),
                                hint="start from weights exported by `vigil train-detector`")
        check(saved["model_config"] == self.config.model,
              f"{weights} holds a detector built with another model config; start it from scratch "
              "or use the config it was trained with")
        self.model.load_state_dict({k: v.float() for k, v in saved["model"].items()})
        metrics = saved.get("metrics", {})
        self.started_from = {"weights": str(weights), "iterations": metrics.get("iterations"),
                             "holdout_map50": metrics.get("holdout", {}).get("map50")}

    def train(self, weights: str | Path = DEFAULT_WEIGHTS, progress: bool = True) -> Path:
        """Train to the iteration limit (or the time budget), evaluate, export to `weights`."""
        t = self.config.train
        train_set, holdout = self.renders(progress)
        train_part, validation = split_by_layout(train_set, t.validation_fraction, t.seed)
        self.run_dir.mkdir(parents=True, exist_ok=True)
        with open(self.run_dir / "log.csv", "a", newline="") as log:
            writer = csv.writer(log)
            timed = bool(t.time_budget_s)  # the bar counts seconds of the budget, else iterations
            bar = tqdm(total=round(t.time_budget_s) if timed else t.iterations, unit="s" if timed else "it",
                       initial=round(self.elapsed) if timed else self.iteration, desc="train",
                       disable=not progress)
            while self.iteration < t.iterations and not (t.time_budget_s and self.elapsed >= t.time_budget_s):
                start = time.monotonic()
                loss = self.step(train_part)
                self.elapsed += time.monotonic() - start
                writer.writerow([self.iteration, f"{loss:.4f}", f"{self.elapsed:.1f}"])
                bar.update(round(self.elapsed) - bar.n if timed else 1)
                bar.set_postfix(iteration=self.iteration, loss=f"{loss:.3f}")
                if self.iteration % t.checkpoint_every == 0:
                    self.save()
                    log.flush()
            bar.close()
        self.save()
        metrics = {"iterations": self.iteration, "train_seconds": round(self.elapsed),
                   "validation": self.evaluate(validation), "holdout": self.evaluate(holdout),
                   "train_images": len(train_part),
                   "validation_images": len(validation), "holdout_images": len(holdout),
                   **({"started_from": self.started_from} if self.started_from else {})}
        return self.export(weights, metrics)

    @torch.no_grad()
    def evaluate(self, renders: RenderSet) -> dict:
        """mAP@0.5 over classes with ground truth, and AP@0.5 per class."""
        self.model.eval()
        predictions = []
        for image in renders.images:
            found = self.model([to_tensor(image)])[0]
            predictions.append((found["boxes"].numpy(), found["labels"].numpy() - 1, found["scores"].numpy()))
        per_class = average_precision(predictions, list(zip(renders.boxes, renders.labels, strict=True)),
                                      len(self.config.model.classes))
        named = {self.config.model.classes[k]: v for k, v in per_class.items()}
        present = [v for v in named.values() if v is not None]
        return {"map50": float(np.mean(present)) if present else None, "ap50": named}

    def export(self, path: str | Path, metrics: dict) -> Path:
        """Half-precision weights with the model config and metrics, for `LearnedDetector`."""
        state = {k: v.half() if v.is_floating_point() else v for k, v in self.model.state_dict().items()}
        return save_checkpoint(path, {"model": state, "model_config": self.config.model, "metrics": metrics})
