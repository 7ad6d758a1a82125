"""The learned detector: a tiny training run on a few renders, checkpoint and resume, export,
and the detector interface on a rendered frame."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vigil.checkpoint import CheckpointError
from vigil.config import ConfigError
from vigil.hal.geometry import Pose
from vigil.hal.types import Frame, Intrinsics
from vigil.perception.detection import Detection
from vigil.perception.detector_config import DetectorConfig, make_detector
from vigil.perception.detector_training import DetectorTrainer, load_detector_config, split_by_layout
from vigil.perception.learned_detector import DetectorModelConfig, LearnedDetector
from vigil.perception.pipeline import Perception, load_perception_config
from vigil.perception.sim_detector import SimDetector
from vigil.perception.temporal import box_iou

# a few renders and steps of the shipped recipe (configs/perception/detector.yaml)
TINY = {"renders.layouts": 2, "renders.views_per_layout": 2, "holdout.layouts": 1,
        "holdout.views_per_layout": 2, "train.iterations": 8, "train.warmup": 1, "train.batch_size": 1,
        "train.checkpoint_every": 4, "train.validation_fraction": 0.5}


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    run_dir = tmp_path_factory.mktemp("detector")
    trainer = DetectorTrainer(load_detector_config("perception/detector", TINY), run_dir)
    renders, holdout = trainer.renders(progress=False)
    fixed = renders.subset(np.arange(min(2, len(renders))))  # the same images every step: loss must fall
    losses = [trainer.step(fixed) for _ in range(8)]
    return trainer, renders, holdout, losses


def test_renders_have_boxes_from_segmentation(trained):
    _, renders, holdout, _ = trained
    assert len(renders) == 4 and len(holdout) == 2
    assert renders.images.shape[1:] == (240, 320, 3)
    boxes = np.concatenate(renders.boxes)
    assert len(boxes) > 0 and np.all(boxes[:, 2] > boxes[:, 0]) and np.all(boxes[:, 3] > boxes[:, 1])
    assert set(np.concatenate(renders.labels)) <= set(range(13))


def test_split_keeps_whole_layouts_apart(trained):
    _, renders, _, _ = trained
    train, validation = split_by_layout(renders, 0.5, seed=0)
    assert len(train) + len(validation) == len(renders)
    assert not set(train.seeds) & set(validation.seeds)


def test_tiny_training_lowers_the_loss(trained):
    losses = trained[3]
    assert np.mean(losses[-2:]) < 0.7 * losses[0]


def test_checkpoint_resumes_and_export_loads_as_a_detector(trained, tmp_path):
    trainer, renders, holdout, _ = trained
    trainer.save()
    again = DetectorTrainer(trainer.config, trainer.run_dir)
    again.resume()
    assert again.iteration == trainer.iteration
    metrics = {"holdout": again.evaluate(holdout)}
    assert metrics["holdout"]["map50"] is None or 0.0 <= metrics["holdout"]["map50"] <= 1.0
    path = again.export(tmp_path / "detector.pt", metrics)
    detector = LearnedDetector(path)
    assert detector.classes == trainer.config.model.classes
    intrinsics = Intrinsics.from_fovy(320, 240, 0.8)
    frame = Frame(renders.images[0], np.ones((240, 320), np.float32), intrinsics, 0.0, Pose())
    found = detector.detect(frame)
    assert all(isinstance(d, Detection) and d.label in detector.classes for d in found)
    features = detector.sample(frame, np.array([0, 120, 239]), np.array([0, 160, 319]))
    assert features.shape[0] == 3
    assert all(d.score >= detector.config.score_threshold for d in found)
    lower = LearnedDetector(path, score_threshold=0.0).detect(frame)
    assert {(d.label, d.box) for d in found} <= {(d.label, d.box) for d in lower}
    with pytest.raises(ConfigError, match="score_threshold"):
        LearnedDetector(path, score_threshold=1.5)
    configured = make_detector(DetectorConfig(backend="learned", weights=str(path), score_threshold=0.0))
    assert {(d.label, d.box) for d in configured.detect(frame)} == {(d.label, d.box) for d in lower}
    assert np.allclose(np.linalg.norm(features, axis=1), 1.0, atol=1e-3)
    stacked = Perception(detector).segmenter.source.sample(frame, np.array([5]), np.array([5]))
    assert stacked.shape == (1, 3 + features.shape[1])  # colour beside the backbone


def test_a_new_run_starts_from_exported_weights_of_the_same_model_only(trained, tmp_path):
    import torch

    trainer = trained[0]
    path = trainer.export(tmp_path / "detector.pt", {"iterations": trainer.iteration})
    fresh = DetectorTrainer(trainer.config, tmp_path / "run")
    fresh.start_from(path)
    for name, value in trainer.model.state_dict().items():
        if value.is_floating_point():
            assert torch.allclose(fresh.model.state_dict()[name], value.half().float()), name
    assert fresh.iteration == 0 and fresh.started_from["iterations"] == trainer.iteration
    other = DetectorTrainer(load_detector_config("perception/detector", {**TINY, "model.fpn_channels": 64}),
                            tmp_path / "other")
    with pytest.raises(ConfigError, match="another model config"):
        other.start_from(path)


def test_the_learned_config_names_the_learned_detector_at_its_operating_point(tmp_path):
    config = load_perception_config("perception/learned").detector
    assert (config.backend, config.score_threshold) == ("learned", 0.05)
    assert isinstance(make_detector(load_perception_config().detector), SimDetector)
    with pytest.raises(ConfigError, match="no detector weights at .*none.pt"):
        make_detector(dataclasses.replace(config, weights=str(tmp_path / "none.pt")))
    with pytest.raises(ConfigError, match="score_threshold"):
        DetectorConfig(score_threshold=-0.1)


def test_missing_corrupt_or_foreign_weights_and_unknown_classes_are_clear_errors(tmp_path):
    import torch

    with pytest.raises(CheckpointError, match="no detector weights at .*none.pt.*vigil train-detector"):
        LearnedDetector(tmp_path / "none.pt")
    corrupt = tmp_path / "corrupt.pt"
    corrupt.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="detector weights .*corrupt.pt cannot be read"):
        LearnedDetector(corrupt)
    foreign = tmp_path / "foreign.pt"
    torch.save({"actor": {}}, foreign)
    with pytest.raises(CheckpointError, match="foreign.pt is not a vigil detector weights: it lacks model"):
        LearnedDetector(foreign)
    with pytest.raises(ConfigError, match="unknown class\\(es\\) unicorn; the objects of L"):
        DetectorModelConfig(classes=("cup", "unicorn"))


@pytest.mark.parametrize("levels, strides", [(2, {32}), (3, {16, 32}), (4, {8, 16, 32})])
def test_fpn_levels_choose_the_backbone_strides(levels, strides):
    import torch

    from vigil.perception.learned_detector import build_model

    model = build_model(DetectorModelConfig(fpn_levels=levels)).eval()
    with torch.no_grad():
        features = model.backbone(torch.zeros(1, 3, 240, 320))
    found = {320 // f.shape[-1] for name, f in features.items() if name != "pool"}
    assert found == strides


@pytest.mark.parametrize("norm, layer", [("batch", "BatchNorm2d"), ("group", "GroupNorm")])
def test_the_backbone_normalises_as_configured(norm, layer):
    from vigil.perception.learned_detector import build_model

    kinds = {type(m).__name__ for m in build_model(DetectorModelConfig(norm=norm)).backbone.body.modules()}
    assert layer in kinds and not {"BatchNorm2d", "GroupNorm"} - {layer} & kinds


def test_an_unknown_normalisation_is_a_clear_error():
    with pytest.raises(ConfigError, match="norm: 'layer' is neither 'batch' nor 'group'"):
        DetectorModelConfig(norm="layer")


def test_every_frame_of_a_batch_keeps_its_features_for_segmentation(trained, tmp_path):
    trainer, renders, holdout, _ = trained
    detector = LearnedDetector(trainer.export(tmp_path / "detector.pt", {}), feature_frames=3)
    intrinsics = Intrinsics.from_fovy(320, 240, 0.8)
    frames = [Frame(renders.images[i], np.ones((240, 320), np.float32), intrinsics, float(i), Pose())
              for i in range(4)]
    for frame in frames:
        detector.detect(frame)
    runs = []
    detector.model.backbone.register_forward_hook(lambda *_: runs.append(1))
    rows, cols = np.array([10]), np.array([10])
    for frame in frames[1:]:  # the last three: kept
        detector.sample(frame, rows, cols)
    assert not runs
    detector.sample(frames[0], rows, cols)  # dropped: detected again
    assert len(runs) == 1


def test_train_detector_refuses_init_with_resume_missing_weights_and_overwriting_a_run(tmp_path, capsys):
    from vigil.cli import main

    run_dir = tmp_path / "run"
    assert main(["train-detector", "--run-dir", str(run_dir), "--resume", "--init", "x.pt"]) == 2
    assert "pass one of them" in capsys.readouterr().out
    assert main(["train-detector", "--run-dir", str(run_dir), "--init", str(tmp_path / "none.pt")]) == 2
    assert "--init: no weights at" in capsys.readouterr().out
    run_dir.mkdir()
    (run_dir / "checkpoint.pt").write_bytes(b"an earlier run")
    assert main(["train-detector", "--run-dir", str(run_dir)]) == 2
    assert "exists: pass --resume to continue it" in capsys.readouterr().out
    assert (run_dir / "checkpoint.pt").read_bytes() == b"an earlier run"


def test_cross_class_suppression_keeps_the_stronger_of_two_classes_on_one_object():
    from vigil.benchmarks.perception import BenchConfig, stage_scene
    from vigil.hal import load_robot_config, make_robot

    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": 30036})).connect()
    everything = LearnedDetector(score_threshold=0.05)
    suppressed = LearnedDetector(score_threshold=0.05, cross_class_iou=0.5)
    rng, dropped = np.random.default_rng(0), 0
    for seed in (30036, 30037):  # views of the lab where weak boxes of other classes lie on objects
        stage_scene(robot, seed, BenchConfig(), rng)
        frame = robot.camera.read()
        full, kept = everything.detect(frame), suppressed.detect(frame)
        assert set(kept) <= set(full)
        # (IoU on the boxes rounded out to whole pixels: a little off the detector's own)
        assert all(box_iou(a.box, b.box) < 0.55 for a in kept for b in kept if a.label != b.label)
        for gone in set(full) - set(kept):  # each dropped box lies under a stronger one kept
            assert any(box_iou(gone.box, k.box) >= 0.45 and k.score >= gone.score for k in kept)
        dropped += len(full) - len(kept)
    robot.close()
    assert dropped > 0
    with pytest.raises(ConfigError, match="cross_class_iou"):
        DetectorConfig(cross_class_iou=0.0)
