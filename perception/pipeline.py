"""The perception pipeline: a batch of RGB-D frames in, located objects and the perceived state
out (detect every frame, vote over the batch, segment inside the box, localise, relate)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from threadpoolctl import ThreadpoolController

from vigil.config import from_dict, load_yaml, resolve_config_path
from vigil.hal.types import Frame

from .aliases import AliasConfig, same_objects
from .detection import Detection, Detector
from .detector_config import DetectorConfig
from .features import ColorFeatures, FeatureSource, FeatureStack
from .localisation import LocalisationConfig, ObjectGeometry, localise, require_depth
from .occlusion import OcclusionConfig, occluders
from .relations import RelationConfig, Relations, RelationScene, SceneObject, Viewpoint
from .segmentation import BoxSegmenter, SegmentationConfig
from .state import PerceivedState, perceived_state
from .temporal import TemporalConfig, track, vote

BLAS = ThreadpoolController()


@dataclass(frozen=True)
class PerceptionConfig:
    detector: DetectorConfig = field(default_factory=DetectorConfig)  # what `make_detector` builds
    segmentation: SegmentationConfig = field(default_factory=SegmentationConfig)
    aliases: AliasConfig = field(default_factory=AliasConfig)
    temporal: TemporalConfig = field(default_factory=TemporalConfig)
    localisation: LocalisationConfig = field(default_factory=LocalisationConfig)
    relations: RelationConfig = field(default_factory=RelationConfig)
    occlusion: OcclusionConfig = field(default_factory=OcclusionConfig)
    color_blur: int = 3  # pixels; blur of the colour features
    backbone_weight: float = 0.5  # weight of a learned detector's backbone features beside colour


def load_perception_config(name_or_path: str = "perception/default") -> PerceptionConfig:
    return from_dict(PerceptionConfig, load_yaml(resolve_config_path(name_or_path)), "perception")


@dataclass(frozen=True)
class PerceivedObject:
    """An object seen over a batch: voted label and confidence, the detection and mask of its
    best frame, and where it is."""

    name: str
    label: str
    confidence: float
    detection: Detection
    frame_index: int
    mask: np.ndarray
    geometry: ObjectGeometry


@dataclass(frozen=True)
class PerceivedScene:
    objects: list[PerceivedObject]
    scene: RelationScene
    state: PerceivedState


def box_lateral(seen: PerceivedObject, camera: Frame, view: Viewpoint) -> tuple[float, float] | None:
    """The lateral interval (m) the object's detection box spans from `view` at the median
    depth of its mask; None without depth under the mask."""
    depth = camera.median_depth(seen.mask)
    if depth is None:
        return None
    x0, y0, x1, y1 = seen.detection.box
    z = np.full(2, depth)
    sides = camera.intrinsics.unproject(np.array([x0, x1], dtype=np.float64),
                                        np.full(2, (y0 + y1) / 2.0), z)
    lateral = sorted(view.lateral(p) for p in camera.pose.apply(sides))
    return lateral[0], lateral[1]


class Perception:
    """Runs the pipeline with `detector`; segmentation uses colour and, when the detector has a
    backbone (a `sample(frame, rows, cols)` method), its features too."""

    def __init__(self, detector: Detector, config: PerceptionConfig | None = None,
                 features: FeatureSource | None = None) -> None:
        self.config = config or PerceptionConfig()
        self.detector = detector
        if features is None:
            color = ColorFeatures(self.config.color_blur)
            features = (FeatureStack([(color, 1.0), (detector, self.config.backbone_weight)])
                        if hasattr(detector, "sample") else color)
        self.segmenter = BoxSegmenter(self.config.segmentation, features)
        self.relations = Relations(self.config.relations)

    def detect(self, frames: list[Frame]) -> list[list[Detection]]:
        for frame in frames:
            require_depth(frame)
        return [self.detector.detect(frame) for frame in frames]

    def locate(self, frames: list[Frame], detections: list[list[Detection]]) -> list[PerceivedObject]:
        """Vote over the batch, then segment and localise each object in its best frame."""
        chosen: list[tuple[str, float, int, Detection]] = []
        for t in track(detections, self.config.temporal):
            label, confidence = vote([d for _, d in t.observations], len(frames))
            if confidence < self.config.temporal.min_confidence:
                continue
            index, best = max(((i, d) for i, d in t.observations if d.label == label),
                              key=lambda p: p[1].score)
            chosen.append((label, confidence, index, best))
        masks: dict[int, np.ndarray] = {}
        for index in sorted({c[2] for c in chosen}):
            members = [k for k, c in enumerate(chosen) if c[2] == index]
            targets = [chosen[k][3] for k in members]
            segmented = self.segmenter.segment(frames[index], targets, detections[index])
            masks.update(zip(members, segmented, strict=True))
        located: list[PerceivedObject] = []
        counts: dict[str, int] = {}
        for k, (label, confidence, index, best) in sorted(enumerate(chosen), key=lambda p: -p[1][1]):
            geometry = localise(frames[index], masks[k], self.config.localisation)
            if geometry is None or not self.config.localisation.plausible(label, geometry):
                continue
            name = f"{label}_{counts.get(label, 0)}"
            counts[label] = counts.get(label, 0) + 1
            located.append(PerceivedObject(name, label, confidence, best, index, masks[k], geometry))
        return located

    def relate(self, objects: list[PerceivedObject], camera: Frame,
               gripper: np.ndarray | None) -> PerceivedScene:
        """Relations between located objects, seen from `camera`'s pose."""
        aliases = same_objects(objects, camera, self.config.relations.movables, self.config.aliases)
        view = Viewpoint.from_camera(camera.pose)
        hidden_by = occluders({o.name: o.mask for o in objects}, camera.depth, self.config.occlusion, aliases)
        named = {o.name: SceneObject(o.name, o.label, o.geometry, o.confidence,
                                     aliases.get(o.name, frozenset()),
                                     box_lateral(o, camera, view), hidden_by.get(o.name, frozenset()))
                 for o in objects}
        scene = RelationScene(named, view, gripper)
        return PerceivedScene(objects, scene, perceived_state(scene, self.relations))

    def perceive(self, frames: list[Frame], gripper: np.ndarray | None = None) -> PerceivedScene:
        """The perceived scene of a batch of frames from one viewpoint; `gripper` is the grasp
        point in the world frame (from the arm's forward kinematics), or None."""
        if not frames:
            raise ValueError("perceive needs at least one frame")
        # one BLAS thread: the small products of segmentation gain nothing from more, and the
        # idle BLAS threads they leave spinning took the cores from the detector's convolutions
        with BLAS.limit(limits=1, user_api="blas"):
            return self.relate(self.locate(frames, self.detect(frames)), frames[-1], gripper)
