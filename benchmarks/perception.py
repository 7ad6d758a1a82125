"""Predicate grounding against the simulator's state, the paper's ablation table side by side.

Each scene is a layout from a seed not used in detector training, seen from a randomised
viewpoint (in front of a piece of furniture, or with an object held up to the camera) in a
batch of 10 frames with a camera's noise: depth noise growing with depth, and pixel noise, so
that each frame of a batch differs as a real camera's do and the batch-of-10 vote has something
to vote over. Ground truth: On, Inside and Holding from the simulator's
relations; Clear, Empty and Free from them and the true object geometry; the spatial relations
from the true geometry; Found from the visible instances. Per predicate a balanced set of true
and false cases is scored for every segmentation mode (Full, BB, GT masks, no depth).
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from tqdm import tqdm

from vigil.bench import RESULTS_DIR, write_result
from vigil.hal.body_model import BodyModel
from vigil.hal.sim.ground_truth import ground_truth
from vigil.hal.types import Frame
from vigil.io import write_bytes_atomic
from vigil.perception.detection import Detector
from vigil.perception.localisation import ObjectGeometry
from vigil.perception.pipeline import PerceivedObject, Perception, PerceptionConfig
from vigil.perception.relations import (
    BINARY,
    FLOOR,
    PREDICATES,
    Relations,
    RelationScene,
    SceneObject,
    Viewpoint,
)
from vigil.perception.segmentation import SEGMENTATION_MODES
from vigil.perception.sim_views import (
    PERSON,
    TOOLBOX,
    ViewConfig,
    fill_toolbox,
    hand_to_person,
    hold_in_view,
    place_item_view,
    place_view,
    set_random_lid,
)

PAPER = json.loads((Path(__file__).with_name("paper_predicate_accuracy.json")).read_text())
COLUMNS = SEGMENTATION_MODES  # full, bb, gt_masks, no_depth
LABELS = {"full": "Full", "bb": "BB", "gt_masks": "GT masks", "no_depth": "no depth"}
VIEW_TARGETS = ("table_0", "shelf_0", "toolbox_0", "table_0", "shelf_0", "toolbox_0", "chair_0", "person_0",
                "toolbox_0")
TARGETS = {"full": (0.90, 0.80), "gt_masks": (0.97, None)}  # issue 3: average, lowest predicate
HOLDERS = ("robot", "person", "free")  # the conditions of the paper's recognition figure
RECOGNITION_LABELS = {"robot": "held by the robot", "person": "held by the person", "free": "free"}


@dataclass(frozen=True)
class BenchConfig:
    first_seed: int = 20_000  # detector renders use 1000.. and 50000..
    scenes: int = 200
    frames: int = 10
    held_fraction: float = 0.15  # scenes with an object held up to the camera
    filled_fraction: float = 0.5  # toolbox views with a tool moved into the toolbox first
    depth_noise: float = 0.003  # standard deviation of depth noise per metre of depth
    # standard deviation of pixel noise, in grey levels (0-255), of a camera indoors; drawn from
    # its own generator, so that every level sees the same scenes and viewpoints
    rgb_noise: float = 3.0
    visible_pixels: int = 60  # an instance this visible (at 320x240) is in view; 1..this is ambiguous
    latency_frames: int = 20
    latency_batches: int = 2  # whole batches (`frames` each) timed as the pipeline runs them
    # scenes per condition of the paper's recognition figure (an item held by the robot, held by
    # the person, free on its support), from seeds after the grounding scenes'
    recognition_scenes: int = 60
    seed: int = 0
    view: ViewConfig = field(default_factory=lambda: ViewConfig(lid_open=0.7))


def true_geometry(world, name: str) -> ObjectGeometry:
    """Axis-aligned extent of the object's primitives and the volume-weighted centre of its parts."""
    obj = world.objects[name]
    corners, centres, volumes = [], [], []
    for part in obj.spec.parts:
        half = part.half_extents()
        offsets = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * half
        corners.append(obj.pose.apply(np.asarray(part.xyz) + offsets))
        centres.append(obj.pose.apply(np.asarray(part.xyz)))
        volumes.append(float(np.prod(half)))
    points = np.concatenate(corners)
    centre = np.average(np.array(centres), axis=0, weights=volumes)
    return ObjectGeometry(centre, points.min(axis=0), points.max(axis=0))


def visible_pixels(frame: Frame) -> dict[str, int]:
    return _pixels_by_name(frame, frame.segmentation, 320 * 240 / frame.segmentation.size)


def _pixels_by_name(frame: Frame, segmentation: np.ndarray, scale: float = 1.0) -> dict[str, int]:
    """Pixel counts per object name (an articulated object renders as several instances)."""
    ids, counts = np.unique(segmentation, return_counts=True)
    pixels: dict[str, int] = {}
    for instance, count in zip(ids, counts, strict=True):
        name = frame.names.get(int(instance))
        if name is not None:
            pixels[name] = pixels.get(name, 0) + int(count * scale)
    return pixels


@dataclass
class SensorNoise:
    """A camera's noise: relative depth noise from `depth_rng`, pixel noise from `rgb_rng`."""

    depth: float
    rgb: float
    depth_rng: np.random.Generator
    rgb_rng: np.random.Generator


def sensor_frame(frame: Frame, noise: SensorNoise, body: BodyModel | None) -> Frame:
    """The frame with the camera's noise, its robot pixels found again on the noisy depth by the
    robot's self filter (`body`, the camera's), as a robot's camera would give it."""
    import dataclasses

    relative = noise.depth_rng.normal(0.0, noise.depth, frame.depth.shape)
    depth = (frame.depth * (1.0 + relative)).astype(np.float32)
    rgb = frame.rgb
    if noise.rgb > 0:
        rgb = np.clip(rgb + noise.rgb_rng.normal(0.0, noise.rgb, rgb.shape), 0, 255).astype(np.uint8)
    return dataclasses.replace(frame, rgb=rgb, depth=depth, body=None if body is None
                               else body.mask(frame.pose, frame.intrinsics, depth))


def associate(objects: list[PerceivedObject], frames: list[Frame]) -> list[PerceivedObject]:
    """Rename perceived objects after the simulator instance of their class that fills most of
    their box (evaluation only); unmatched ones (false positives) keep their own names."""
    import dataclasses

    taken: set[str] = set()
    named = []
    for obj in sorted(objects, key=lambda o: -o.confidence):
        frame = frames[obj.frame_index]
        x0, y0, x1, y1 = obj.detection.box
        labels = {frame.names[i]: label for i, label in frame.labels.items() if i in frame.names}
        best = [(c, name) for name, c in _pixels_by_name(frame, frame.segmentation[y0:y1, x0:x1]).items()
                if labels[name] == obj.label and name not in taken]
        name = max(best)[1] if best else f"unmatched_{obj.name}"
        taken.add(name)
        named.append(dataclasses.replace(obj, name=name))
    return named


class TruthOracle:
    """Ground-truth values of the atoms of one scene; None where the view cannot decide."""

    def __init__(self, world, frame: Frame, config: BenchConfig, relations: Relations) -> None:
        truth = ground_truth(world)
        self.relations = relations
        self.triples = truth.relations
        self.held = truth.held
        self.pixels = visible_pixels(frame)
        self.labels = {o.name: o.label for o in world.objects.values()}
        active = set(world.layout.active_names)
        self.in_view = sorted(n for n in active if self.pixels.get(n, 0) >= config.visible_pixels)
        self.movables = sorted(o.name for o in world.active_movables())
        self.config = config
        objects = {n: SceneObject(n, self.labels[n], true_geometry(world, n)) for n in active}
        self.scene = RelationScene(objects, Viewpoint.from_camera(frame.pose), world.grasp_frame().position)

    def _clearly(self, name: str) -> bool | None:
        """True if in view, False if not seen at all, None if only glimpsed."""
        pixels = self.pixels.get(name, 0)
        return True if pixels >= self.config.visible_pixels else (False if pixels == 0 else None)

    def value(self, predicate: str, args: tuple[str, ...]) -> bool | None:
        if predicate == "Found":
            seen = [self._clearly(n) for n, label in self.labels.items()
                    if label == args[0] and n in self.scene.objects]
            return True if True in seen else (None if None in seen else False)
        if predicate in ("On", "Inside"):
            return (predicate.lower(), *args) in self.triples
        if predicate == "Holding":
            return self.held == args[0]
        if predicate in ("Clear", "Empty"):
            kind = "on" if predicate == "Clear" else "inside"
            supported = [s for p, s, o in self.triples if p == kind and o == args[0]]
            if any(self._clearly(s) is not True for s in supported):
                return None  # something there cannot be seen well enough to judge
            return not supported
        if predicate == "Free":
            near = [m for m in self.movables
                    if m != args[0] and self.relations.holds("CloseTo", (args[0], m), self.scene)]
            if any(self._clearly(m) is not True for m in near):
                return None
            return self.relations.holds(predicate, args, self.scene)
        return self.relations.holds(predicate, args, self.scene)

    def cases(self, classes: tuple[str, ...]) -> list[tuple[str, tuple[str, ...]]]:
        """The atoms of this scene worth asking about."""
        c = self.relations.config
        seen = self.in_view
        movables = [n for n in seen if self.labels[n] in c.movables]
        atoms = [("Found", (label,)) for label in classes]
        atoms += [(p, (x,)) for x in movables for p in ("Holding", "Free")]
        atoms += [("Clear", (y,)) for y in seen if self.labels[y] in c.surfaces]
        atoms += [("Empty", (y,)) for y in seen if self.labels[y] in c.containers]
        furniture = [n for n in seen if self.labels[n] not in c.movables]
        atoms += [(p, (x, y)) for p in ("On", "Inside") for x in movables for y in (*furniture, FLOOR)
                  if not (p == "Inside" and y == FLOOR)]
        spatial = [p for p in BINARY if p not in ("On", "Inside")]
        atoms += [(p, (x, y)) for p in spatial for x in seen for y in seen if x != y]
        return atoms


def stage_scene(robot, seed: int, config: BenchConfig, rng: np.random.Generator) -> bool:
    world = robot.world
    layout = world.reset(seed)
    set_random_lid(world, rng, config.view)
    if layout.movables and rng.random() < config.held_fraction:
        hold_in_view(world, layout.movables[int(rng.integers(len(layout.movables)))].name)
        return True
    target = VIEW_TARGETS[seed % len(VIEW_TARGETS)]
    if target == TOOLBOX:
        fill_toolbox(world, layout, rng, config.filled_fraction)
    return place_view(world, target, rng, config.view)


def stage_item(robot, seed: int, holder: str, config: BenchConfig, rng: np.random.Generator) -> str | None:
    """Lay out `seed` and show one of its items held by `holder` (robot, person) or free on its
    support, from near it; the item's name, or None when no view of it was found."""
    world = robot.world
    layout = world.reset(seed)
    outside = [p for p in layout.movables if p.support != TOOLBOX]
    if not outside:
        return None
    placement = outside[int(rng.integers(len(outside)))]
    if holder == "robot":
        hold_in_view(world, placement.name)
        return placement.name
    if holder == "person":
        hand_to_person(world, placement.name)
    support = PERSON if holder == "person" else placement.support
    return placement.name if place_item_view(world, placement.name, support, rng, config.view) else None


def recognition(robot, perception: Perception, config: BenchConfig, noise: SensorNoise,
                progress: bool = True) -> dict[str, dict[str, float | int | None]]:
    """The paper's recognition figure: per holder, the share of views of an item (at least
    `visible_pixels` of it in view) where perception reports it, by its class, over its pixels,
    at the confidence Found needs."""
    first, count = config.first_seed + config.scenes, config.recognition_scenes
    needed = perception.relations.config.found_confidence
    rng = np.random.default_rng([config.seed, 2])
    result = {}
    for index, holder in enumerate(HOLDERS):
        hits, views = 0, 0
        seeds = range(first + index * count, first + (index + 1) * count)
        for seed in tqdm(seeds, desc=f"recognition ({holder})", disable=not progress):
            item = stage_item(robot, seed, holder, config, rng)
            frames = [sensor_frame(robot.camera.read(), noise, robot.camera.body)
                      for _ in range(config.frames)]
            perception.detector.reset(seed)
            if item is None or visible_pixels(frames[0]).get(item, 0) < config.visible_pixels:
                continue
            views += 1
            seen = associate(perception.locate(frames, perception.detect(frames)), frames)
            hits += any(o.name == item and o.confidence >= needed for o in seen)
        result[holder] = {"accuracy": hits / views if views else None, "views": views}
    return result


def balanced_accuracy(records: list[tuple[str, bool, dict[str, bool]]], rng: np.random.Generator
                      ) -> tuple[dict[str, dict[str, float | None]], dict[str, int]]:
    """Per column and predicate the accuracy on equally many true and false cases."""
    accuracy: dict[str, dict[str, float | None]] = {c: {} for c in COLUMNS}
    cases: dict[str, int] = {}
    for predicate in PREDICATES:
        mine = [r for r in records if r[0] == predicate]
        true = [r for r in mine if r[1]]
        false = [r for r in mine if not r[1]]
        n = min(len(true), len(false))
        cases[predicate] = 2 * n
        chosen = ([true[i] for i in rng.choice(len(true), n, replace=False)]
                  + [false[i] for i in rng.choice(len(false), n, replace=False)]) if n else []
        for column in COLUMNS:
            accuracy[column][predicate] = (float(np.mean([r[2][column] == r[1] for r in chosen]))
                                           if chosen else None)
    for column in COLUMNS:
        values = [v for k, v in accuracy[column].items() if v is not None]
        accuracy[column]["average"] = float(np.mean(values)) if values else None
    return accuracy, cases


def run(detectors: dict[str, Detector], scored: str, perception_config: PerceptionConfig, config: BenchConfig,
        detector_metrics: dict | None, out: Path = RESULTS_DIR / "perception.json",
        progress: bool = True, settings: dict | None = None) -> dict:
    """Score `config.scenes` scenes with `detectors[scored]`, time every detector's pipeline on
    the same frames, and write JSON, markdown and a PNG chart beside `out`. `detector_metrics`
    are those stored with the learned detector's weights (None without them); `settings` (the
    command's choices: config, thresholds) are written with the result."""
    import dataclasses

    from vigil.hal import load_robot_config, make_robot

    detector = detectors[scored]
    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": config.first_seed})).connect()
    rng = np.random.default_rng(config.seed)
    noise = SensorNoise(config.depth_noise, config.rgb_noise, rng, np.random.default_rng([config.seed, 1]))
    pipelines = {mode: Perception(detector, dataclasses.replace(
        perception_config, segmentation=dataclasses.replace(perception_config.segmentation, mode=mode)))
        for mode in COLUMNS}
    relations = pipelines["full"].relations
    records: list[tuple[str, bool, dict[str, bool]]] = []
    latency_frames: list[Frame] = []
    latency_batches: list[list[Frame]] = []
    scenes = 0
    try:
        for seed in tqdm(range(config.first_seed, config.first_seed + config.scenes), desc="scenes",
                         disable=not progress):
            if not stage_scene(robot, seed, config, rng):
                continue
            frames = [sensor_frame(robot.camera.read(), noise, robot.camera.body)
                      for _ in range(config.frames)]
            latency_frames.append(frames[0])
            if len(latency_batches) < config.latency_batches:
                latency_batches.append(frames)
            detector.reset(seed)
            detections = pipelines["full"].detect(frames)
            oracle = TruthOracle(robot.world, frames[0], config, relations)
            gripper = robot.world.grasp_frame().position
            perceived = {mode: p.relate(associate(p.locate(frames, detections), frames), frames[-1],
                                        gripper).scene for mode, p in pipelines.items()}
            scenes += 1
            for predicate, args in oracle.cases(detector.classes):
                truth = oracle.value(predicate, args)
                if truth is not None:
                    records.append((predicate, bool(truth), {m: relations.holds(predicate, args, s)
                                                             for m, s in perceived.items()}))
        recognised = recognition(robot, pipelines["full"], config, noise, progress)
    finally:
        robot.close()
    accuracy, cases = balanced_accuracy(records, rng)
    timed = {name: Perception(d, perception_config) for name, d in detectors.items()}
    latency = {name: latency_ms(p, [[f] for f in latency_frames[: config.latency_frames]])
               for name, p in timed.items()}
    in_batches = {name: latency_ms(p, latency_batches) for name, p in timed.items()}
    result = {
        "accuracy": accuracy,
        "cases_per_predicate": cases,
        "paper": {column: {p: PAPER["rows"][p][PAPER["columns"].index(column)] for p in PAPER["rows"]}
                  for column in COLUMNS},
        "detector": scored,
        "detector_map50": detector_metrics["holdout"]["map50"] if detector_metrics else None,
        "detector_ap50": detector_metrics["holdout"]["ap50"] if detector_metrics else None,
        "detector_training": ({k: v for k, v in detector_metrics.items() if k != "holdout"}
                              if detector_metrics else None),
        "latency_ms_by_detector": latency,
        # the learned detector's pipeline when there is one: that is what runs on a robot
        "latency_ms_320x240": latency.get("learned", latency[scored]),
        # a batch of `frames` perceived at once (the paper's unit), per frame: every frame is
        # detected, each object segmented and localised once
        "batch_latency_ms_per_frame": in_batches,
        "scenes": scenes,
        "seeds": [config.first_seed, config.first_seed + config.scenes - 1],
        "recognition": recognised,
        "sensor_noise": {"depth_per_m": config.depth_noise, "rgb_grey_levels": config.rgb_noise},
        "settings": settings or {},
    }
    write_result(out.stem, result, out.parent)
    result = json.loads(out.with_suffix(".json").read_text())  # as written: "--out runs/a" writes runs/a.json
    write_bytes_atomic(out.with_suffix(".md"), markdown(result).encode())
    chart(result, out.with_suffix(".png"))
    return result


def latency_ms(perception: Perception, batches: list[list[Frame]]) -> float | None:
    """Mean time per frame of detect + segment + localise + relations, each batch perceived
    whole (batches of one frame: a frame alone)."""
    if not batches:
        return None
    perception.perceive(batches[0][:1])  # warm-up
    start = time.perf_counter()
    for frames in batches:
        perception.perceive(frames)
    return round(1000.0 * (time.perf_counter() - start) / sum(len(f) for f in batches), 2)


def _percent(value: float | None) -> str:
    return "  -  " if value is None else f"{100 * value:4.0f}%"


def table(result: dict) -> str:
    """Ours / paper per predicate and column."""
    head = f"{'predicate':<10}" + "".join(f"{LABELS[c] + ' ours/paper':>22}" for c in COLUMNS)
    lines = [head, "-" * len(head)]
    for predicate in (*PREDICATES, "average"):
        row = f"{predicate:<10}"
        for column in COLUMNS:
            ours = result["accuracy"][column][predicate]
            paper = PAPER["rows"][predicate][PAPER["columns"].index(column)]
            row += f"{_percent(ours) + ' / ' + _percent(paper):>22}"
        lines.append(row)
    map50 = result["detector_map50"]
    lines.append(f"scenes {result['scenes']}, detector {result['detector']}, detector mAP@0.5 "
                 f"{'missing (no trained weights)' if map50 is None else f'{map50:.3f}'}, "
                 f"latency per 320x240 frame (ms): {result['latency_ms_by_detector']}, per frame in "
                 f"batches: {result['batch_latency_ms_per_frame']}")
    lines.append("recognition: " + ", ".join(f"{RECOGNITION_LABELS[h]} {_percent(r['accuracy']).strip()} "
                                             f"of {r['views']}" for h, r in result["recognition"].items()))
    return "\n".join(lines)


def markdown(result: dict) -> str:
    lines = ["# Predicate grounding (vigil bench perception)", "",
             f"{result['scenes']} scenes, detector `{result['detector']}`, commit `{result['commit']}`, "
             f"{result['machine']['cpu']}, {result['machine']['cores']} cores, settings "
             f"{result['settings'] or 'default'}; camera noise: depth "
             f"{result['sensor_noise']['depth_per_m']} per metre, pixels "
             f"{result['sensor_noise']['rgb_grey_levels']} grey levels.", "",
             "| Predicate | " + " | ".join(f"{LABELS[c]} (ours) | {LABELS[c]} (paper)" for c in COLUMNS)
             + " | cases |",
             "|---|" + "---:|" * (2 * len(COLUMNS) + 1)]
    for predicate in (*PREDICATES, "average"):
        cells = [f"{_percent(result['accuracy'][c][predicate]).strip()} | "
                 f"{_percent(PAPER['rows'][predicate][PAPER['columns'].index(c)]).strip()}" for c in COLUMNS]
        cases = result["cases_per_predicate"].get(predicate, "")
        lines.append(f"| {predicate} | " + " | ".join(cells) + f" | {cases} |")
    map50 = result["detector_map50"]
    lines += ["", f"Detector mAP@0.5 on held-out renders: {'missing' if map50 is None else f'{map50:.3f}'}.",
              "Latency per 320x240 frame (detect + segment + localise + relations), by detector: "
              + ", ".join(f"{k} {v} ms" for k, v in result["latency_ms_by_detector"].items())
              + "; per frame in whole batches: "
              + ", ".join(f"{k} {v} ms" for k, v in result["batch_latency_ms_per_frame"].items()) + ".", ""]
    if result.get("recognition"):
        lines += ["Recognition of an item seen from near it (the paper's figure beside its recovery "
                  "histogram; reported by its class over its pixels at Found's confidence):", "",
                  "| item | recognised | views |", "|---|---:|---:|"]
        lines += [f"| {RECOGNITION_LABELS[h]} | {_percent(r['accuracy']).strip()} | {r['views']} |"
                  for h, r in result["recognition"].items()]
        lines.append("")
    if result["detector_ap50"]:
        lines += ["| class | AP@0.5 (held-out renders) |", "|---|---:|"]
        lines += [f"| {k} | {'-' if v is None else f'{v:.3f}'} |" for k, v in result["detector_ap50"].items()]
        lines.append("")
    return "\n".join(lines)


def chart(result: dict, path: Path) -> None:
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = (*PREDICATES, "average")
    x = np.arange(len(names))
    figure, axes = plt.subplots(len(COLUMNS), 1, figsize=(11, 2.4 * len(COLUMNS)), sharex=True)
    for axis, column in zip(axes, COLUMNS, strict=True):
        ours = [result["accuracy"][column][n] or 0.0 for n in names]
        paper = [PAPER["rows"][n][PAPER["columns"].index(column)] for n in names]
        axis.bar(x - 0.2, ours, 0.4, label="vigil")
        axis.bar(x + 0.2, paper, 0.4, label="paper")
        axis.set_ylim(0, 1)
        axis.set_ylabel(LABELS[column])
        axis.grid(axis="y", alpha=0.3)
    axes[0].legend(loc="lower right")
    axes[0].set_title(f"Predicate accuracy, {result['scenes']} scenes ({result['detector']} detector)")
    axes[-1].set_xticks(x, names, rotation=30)
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=100)
    plt.close(figure)
    write_bytes_atomic(path, buffer.getvalue())
