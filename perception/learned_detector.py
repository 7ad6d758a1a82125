"""The learned detector: a torchvision Faster R-CNN with a MobileNetV3-Large FPN backbone, built
without any pretrained weights (nothing is downloaded) and trained on renders of the lab.

The box head is slimmer than torchvision's (a 256-wide MLP instead of 1024) so that the
checkpoint stays small and a 320x240 frame runs fast on a CPU; anchors start at 16 pixels for
the small tools of L. Its backbone features also serve segmentation inside the box.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import torch
from torchvision.ops import nms

from vigil.checkpoint import CheckpointError, load_checkpoint
from vigil.config import check
from vigil.hal.language import DETECTABLE_CLASSES, LANGUAGE_OBJECTS
from vigil.hal.types import Frame

from .detection import Detection

DEFAULT_WEIGHTS = Path(__file__).resolve().parent / "weights" / "detector.pt"


@dataclass(frozen=True)
class DetectorModelConfig:
    classes: tuple[str, ...] = DETECTABLE_CLASSES
    min_size: int = 240  # images are not rescaled at 320x240
    max_size: int = 320
    anchor_sizes: tuple[int, ...] = (16, 32, 64, 128, 256)
    # backbone stages the FPN reads, from the last: 2 (torchvision's choice) reads two stride-32
    # stages, 3 adds stride 16, 4 adds stride 8 (the small tools of L are 10-20 pixels wide)
    fpn_levels: int = 2
    fpn_channels: int = 256  # width of the FPN maps (torchvision's 256; 128 runs the stride-8 level fast)
    # one anchor size per FPN level, finest first (the FPN paper), else every size at every level
    anchors_per_level: bool = False
    representation: int = 256  # width of the box head
    proposals_train: int = 300  # region proposals kept per image after NMS while training
    proposals_test: int = 150  # and while detecting
    sampled_rois: int = 128  # proposals per image the box head learns from
    score_threshold: float = 0.3  # weaker detections are not reported
    # of two boxes of different classes overlapping by this IoU or more, the weaker is not
    # reported (one object seen as two classes); 1.0: every box the per-class NMS keeps
    cross_class_iou: float = 1.0
    threads: int = 2
    # backbone normalisation: "batch" (torchvision's) or "group", which trains from random
    # weights at small batches (Wu and He, 2018; He et al., "Rethinking ImageNet pre-training")
    norm: str = "batch"
    norm_groups: int = 8  # divides every width of MobileNetV3-Large

    def __post_init__(self) -> None:
        unknown = sorted(set(self.classes) - set(LANGUAGE_OBJECTS))
        check(not unknown, f"classes: unknown class(es) {', '.join(unknown)}; the objects of L: "
              f"{', '.join(LANGUAGE_OBJECTS)}")
        check(len(self.classes) == len(set(self.classes)) > 0, "classes: need distinct class names")
        check(len(self.anchor_sizes) == 5, "anchor_sizes: need 5 sizes (one per anchor of the FPN head)")
        check(2 <= self.fpn_levels <= 4, f"fpn_levels: {self.fpn_levels} not in [2, 4]")
        check(not self.anchors_per_level or self.fpn_levels == 4,
              "anchors_per_level: needs fpn_levels 4 (five FPN maps for the five anchor sizes)")
        check(self.fpn_channels > 0, f"fpn_channels: {self.fpn_channels} must be positive")
        check(0.0 <= self.score_threshold <= 1.0, f"score_threshold: {self.score_threshold} not in [0, 1]")
        check(0.0 < self.cross_class_iou <= 1.0, f"cross_class_iou: {self.cross_class_iou} not in (0, 1]")
        check(self.norm in ("batch", "group"), f"norm: {self.norm!r} is neither 'batch' nor 'group'")
        check(self.norm_groups >= 1, f"norm_groups: {self.norm_groups} must be >= 1")


def build_model(config: DetectorModelConfig) -> torch.nn.Module:
    """Faster R-CNN, MobileNetV3-Large FPN backbone, random initial weights."""
    from torchvision.models import mobilenet_v3_large
    from torchvision.models.detection import FasterRCNN
    from torchvision.models.detection.anchor_utils import AnchorGenerator
    from torchvision.models.detection.backbone_utils import BackboneWithFPN
    from torchvision.models.detection.faster_rcnn import FastRCNNPredictor, TwoMLPHead
    from torchvision.ops.feature_pyramid_network import LastLevelMaxPool

    features = mobilenet_v3_large(weights=None, norm_layer=_norm_layer(config)).features
    # the stem, each strided block and the last block (torchvision's mobilenet_backbone)
    strided = [i for i, block in enumerate(features) if getattr(block, "_is_cn", False)]
    stages = [0, *strided, len(features) - 1]
    returned = stages[len(stages) - config.fpn_levels:]
    backbone = BackboneWithFPN(features, {str(stage): str(level) for level, stage in enumerate(returned)},
                               [features[stage].out_channels for stage in returned], config.fpn_channels,
                               extra_blocks=LastLevelMaxPool())
    levels = config.fpn_levels + 1  # and the FPN's max-pooled level
    sizes = tuple((size,) for size in config.anchor_sizes) if config.anchors_per_level else \
        (tuple(config.anchor_sizes),) * levels
    anchors = AnchorGenerator(sizes, ((0.5, 1.0, 2.0),) * levels)
    pooled = 7  # FasterRCNN's default RoI pooling size
    return FasterRCNN(
        backbone, num_classes=None, min_size=config.min_size, max_size=config.max_size,
        rpn_anchor_generator=anchors, rpn_score_thresh=0.05,
        rpn_pre_nms_top_n_train=2 * config.proposals_train, rpn_post_nms_top_n_train=config.proposals_train,
        rpn_pre_nms_top_n_test=config.proposals_test, rpn_post_nms_top_n_test=config.proposals_test,
        box_batch_size_per_image=config.sampled_rois,
        box_head=TwoMLPHead(backbone.out_channels * pooled**2, config.representation),
        box_predictor=FastRCNNPredictor(config.representation, len(config.classes) + 1))


def _norm_layer(config: DetectorModelConfig):
    if config.norm == "batch":
        return torch.nn.BatchNorm2d
    return lambda channels: torch.nn.GroupNorm(config.norm_groups, channels)


def to_tensor(rgb: np.ndarray) -> torch.Tensor:
    return torch.from_numpy(np.ascontiguousarray(rgb)).permute(2, 0, 1).float().div_(255.0)


class LearnedDetector:
    """Detections from a trained checkpoint (see `vigil train-detector`)."""

    needs_segmentation = False

    def __init__(self, weights: str | Path = DEFAULT_WEIGHTS, feature_frames: int = 10,
                 score_threshold: float | None = None, threads: int | None = None,
                 cross_class_iou: float | None = None) -> None:
        """`feature_frames`: how many of the last frames keep their backbone features for
        segmentation (a perception batch: 10 in the paper). `score_threshold`, `threads` and
        `cross_class_iou` replace the values stored with the weights (threads: 1 where several
        processes share the cores)."""
        path = Path(weights)
        hint = "run `vigil train-detector` first, or name other weights (detector.weights)"
        saved = load_checkpoint(path, "detector weights", required=("model", "model_config"), hint=hint)
        self.config: DetectorModelConfig = saved["model_config"]
        chosen = {"score_threshold": score_threshold, "threads": threads, "cross_class_iou": cross_class_iou}
        self.config = replace(self.config, **{k: v for k, v in chosen.items() if v is not None})
        self.classes = self.config.classes
        self.frame_size = (self.config.max_size, self.config.min_size)  # the renders it was trained on
        self.metrics: dict = saved.get("metrics", {})
        torch.set_num_threads(self.config.threads)
        torch.set_flush_denormal(True)  # denormal activations made CPU inference 50x slower
        self.model = build_model(self.config)
        try:
            self.model.load_state_dict({k: v.float() for k, v in saved["model"].items()})
        except RuntimeError as exc:
            raise CheckpointError(f"detector weights {path} do not fit the model they name: {exc}") from exc
        self.model.eval()
        self.feature_frames = feature_frames
        self._features: OrderedDict[int, tuple[Frame, np.ndarray, np.ndarray]] = OrderedDict()

    def reset(self, seed: int | None = None) -> None:
        """Deterministic: nothing to re-seed."""

    @torch.inference_mode()  # no autograd bookkeeping at all: 10-15% faster than no_grad here
    def detect(self, frame: Frame) -> list[Detection]:
        image = to_tensor(frame.rgb)
        images, _ = self.model.transform([image])
        features = self.model.backbone(images.tensors)
        proposals, _ = self.model.rpn(images, features)
        found, _ = self.model.roi_heads(features, proposals, images.image_sizes)
        found = self.model.transform.postprocess(found, images.image_sizes, [tuple(image.shape[-2:])])[0]
        if self.config.cross_class_iou < 1.0:
            keep = nms(found["boxes"], found["scores"], self.config.cross_class_iou)  # across classes
            found = {key: value[keep] for key, value in found.items()}
        finest = features["0"][0]
        unit = (finest / finest.norm(dim=0, keepdim=True).clamp_min(1e-6)).permute(1, 2, 0).numpy()
        # pixels -> cells: the transform's resize, then the stride over the padded batch tensor
        scale = np.array(images.image_sizes[0]) / np.array(frame.rgb.shape[:2])
        scale *= np.array(finest.shape[-2:]) / np.array(images.tensors.shape[-2:])
        self._features[id(frame)] = (frame, unit, scale)
        while len(self._features) > self.feature_frames:
            self._features.popitem(last=False)
        height, width = frame.rgb.shape[:2]
        detections = []
        for box, label, score in zip(found["boxes"].numpy(), found["labels"].numpy(), found["scores"].numpy(),
                                     strict=True):
            if score < self.config.score_threshold:
                continue
            x0, y0 = int(np.floor(max(0.0, box[0]))), int(np.floor(max(0.0, box[1])))
            x1, y1 = int(np.ceil(min(width, box[2]))), int(np.ceil(min(height, box[3])))
            if x1 > x0 and y1 > y0:
                detections.append(Detection(self.classes[int(label) - 1], float(score), (x0, y0, x1, y1)))
        return detections

    def sample(self, frame: Frame, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Unit-length backbone features (the finest FPN level) of the cells holding the pixels."""
        cached = self._features.get(id(frame))
        if cached is None or cached[0] is not frame:
            self.detect(frame)
            cached = self._features[id(frame)]
        _, cells, scale = cached
        return cells[np.minimum((rows * scale[0]).astype(int), cells.shape[0] - 1),
                     np.minimum((cols * scale[1]).astype(int), cells.shape[1] - 1)]
