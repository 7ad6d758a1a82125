"""Detector training images rendered from the SAPIEN world with domain randomisation: seeded
layouts and viewpoints with camera jitter, per-object colour changes, light level and colour
cast, painted clutter and occluders. Boxes come from the visible part of each instance mask."""

from __future__ import annotations

import io
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from tqdm import tqdm

from vigil.config import check
from vigil.hal.sim.layout import Layout
from vigil.hal.types import Frame
from vigil.io import write_bytes_atomic

from .sim_detector import object_masks
from .sim_views import (
    PERSON,
    TARGETS,
    ViewConfig,
    hand_to_person,
    hold_in_view,
    place_floor_view,
    place_item_view,
    place_view,
    set_random_lid,
)

REFERENCE_PIXELS = 320 * 240


@dataclass(frozen=True)
class RandomisationConfig:
    hue_shift: float = 0.5  # probability that an instance's hue is rotated
    saturation: tuple[float, float] = (0.6, 1.3)
    value: tuple[float, float] = (0.7, 1.3)  # per-instance brightness factor
    light: tuple[float, float] = (0.65, 1.3)  # global light level
    color_cast: float = 0.12  # largest per-channel gain change
    noise: float = 6.0  # standard deviation of pixel noise, in grey levels
    clutter_max: int = 4  # painted unlabelled shapes on the background
    occluders_max: int = 2  # painted shapes that may cover objects
    min_visible: float = 0.3  # an occluded object keeps its label if this much of it still shows

    def __post_init__(self) -> None:
        check(0.0 <= self.hue_shift <= 1.0, f"hue_shift: {self.hue_shift} is outside [0, 1]")
        check(0.0 <= self.min_visible <= 1.0, f"min_visible: {self.min_visible} is outside [0, 1]")


FRACTIONS = ("held_fraction", "item_fraction", "handed_fraction", "floor_fraction")  # of a render set's views


@dataclass(frozen=True)
class RenderConfig:
    first_seed: int = 1000  # layouts first_seed .. first_seed + layouts - 1
    layouts: int = 200
    views_per_layout: int = 8
    held_fraction: float = 0.1  # views with an object held up in front of the camera
    item_fraction: float = 0.0  # views aimed at a movable item from near it (ViewConfig.item_distance)
    handed_fraction: float = 0.0  # views of a movable item in the person's hand, from near it
    floor_fraction: float = 0.0  # views of a movable item dropped on the floor (ViewConfig.floor_distance)
    min_pixels: int = 30  # smaller instances (at 320x240) are not labelled
    randomise: bool = True
    randomisation: RandomisationConfig = field(default_factory=RandomisationConfig)
    view: ViewConfig = field(default_factory=ViewConfig)

    def __post_init__(self) -> None:
        check(self.layouts >= 1 and self.views_per_layout >= 1, "need layouts >= 1 and views_per_layout >= 1")
        for name in FRACTIONS:
            value = getattr(self, name)
            check(0.0 <= value <= 1.0, f"{name}: {value} is outside [0, 1]")
        check(sum(getattr(self, name) for name in FRACTIONS) <= 1.0, f"{' + '.join(FRACTIONS)} must be <= 1")


@dataclass
class RenderSet:
    """Images (N, H, W, 3) uint8 and per image boxes (K, 4) float32 and class indices (K,)."""

    images: np.ndarray
    boxes: list[np.ndarray]
    labels: list[np.ndarray]
    seeds: np.ndarray  # the layout seed of each image

    def __len__(self) -> int:
        return len(self.images)

    def subset(self, index: np.ndarray) -> RenderSet:
        return RenderSet(self.images[index], [self.boxes[i] for i in index], [self.labels[i] for i in index],
                         self.seeds[index])

    def save(self, path: str | Path) -> None:
        counts = np.array([len(b) for b in self.boxes])
        buffer = io.BytesIO()
        np.savez_compressed(buffer, images=self.images, counts=counts, seeds=self.seeds,
                            boxes=np.concatenate(self.boxes or [np.zeros((0, 4))]).astype(np.float32),
                            labels=np.concatenate(self.labels or [np.zeros(0)]).astype(np.int64))
        write_bytes_atomic(path, buffer.getvalue())

    @classmethod
    def load(cls, path: str | Path) -> RenderSet:
        data = np.load(path)
        splits = np.cumsum(data["counts"])[:-1]
        boxes, labels = np.split(data["boxes"], splits), np.split(data["labels"], splits)
        return cls(data["images"], boxes, labels, data["seeds"])


def instance_boxes(frame: Frame, classes: tuple[str, ...], min_pixels: int, covered: np.ndarray | None = None,
                   min_visible: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Boxes (x0, y0, x1, y1) and class indices of the labelled instances in view; with
    `covered`, boxes of what stays visible, dropping instances less than `min_visible` shown."""
    boxes, labels = [], []
    scale = frame.segmentation.size / REFERENCE_PIXELS
    for label, mask in object_masks(frame).values():
        if label not in classes:
            continue
        total = int(mask.sum())
        if covered is not None:
            mask &= ~covered
        shown = int(mask.sum())
        if shown < min_pixels * scale or shown < min_visible * total:
            continue
        rows, cols = np.nonzero(mask)
        boxes.append([cols.min(), rows.min(), cols.max() + 1, rows.max() + 1])
        labels.append(classes.index(label))
    return np.asarray(boxes, np.float32).reshape(-1, 4), np.asarray(labels, np.int64)


def randomise(frame: Frame, rng: np.random.Generator,
              config: RandomisationConfig) -> tuple[np.ndarray, np.ndarray]:
    """A randomised copy of the frame's RGB and the mask of pixels painted over by occluders."""
    import cv2

    height, width = frame.segmentation.shape
    ids = np.unique(frame.segmentation)
    hue = np.where(rng.random(len(ids)) < config.hue_shift, rng.uniform(0, 180, len(ids)), 0.0)
    saturation = rng.uniform(*config.saturation, len(ids))
    value = rng.uniform(*config.value, len(ids))
    index = np.searchsorted(ids, frame.segmentation)
    hsv = cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2HSV).astype(np.float32)
    hsv[..., 0] = (hsv[..., 0] + hue[index]) % 180
    hsv[..., 1] = np.clip(hsv[..., 1] * saturation[index], 0, 255)
    hsv[..., 2] = np.clip(hsv[..., 2] * value[index], 0, 255)
    rgb = cv2.cvtColor(hsv.astype(np.uint8), cv2.COLOR_HSV2RGB).astype(np.float32)
    rgb *= rng.uniform(*config.light) * (1.0 + rng.uniform(-config.color_cast, config.color_cast, 3))
    image = np.clip(rgb + rng.normal(0, config.noise, rgb.shape), 0, 255).astype(np.uint8)
    room = [i for i, label in frame.labels.items() if label in ("floor", "wall")]
    background = np.isin(frame.segmentation, room)
    for _ in range(int(rng.integers(0, config.clutter_max + 1))):
        before = image.copy()
        keep = _paint(image, rng, width, height) & ~background
        image[keep] = before[keep]  # clutter lies behind the objects
    covered = np.zeros((height, width), dtype=bool)
    for _ in range(int(rng.integers(0, config.occluders_max + 1))):
        covered |= _paint(image, rng, width, height)
    return image, covered


def _paint(image: np.ndarray, rng: np.random.Generator, width: int, height: int) -> np.ndarray:
    """Paint a random ellipse or rectangle in a random colour; returns its mask."""
    import cv2

    mask = np.zeros((height, width), dtype=np.uint8)
    centre = (int(rng.integers(0, width)), int(rng.integers(0, height)))
    axes = (int(rng.integers(4, width // 6)), int(rng.integers(4, height // 6)))
    if rng.random() < 0.5:
        cv2.ellipse(mask, centre, axes, float(rng.uniform(0, 180)), 0, 360, 1, -1)
    else:
        corner = (centre[0] - axes[0], centre[1] - axes[1])
        cv2.rectangle(mask, corner, (centre[0] + axes[0], centre[1] + axes[1]), 1, -1)
    shape = mask.astype(bool)
    image[shape] = rng.integers(0, 256, 3)
    return shape


def _place(world, layout: Layout, rng: np.random.Generator, config: RenderConfig) -> tuple[bool, str | None]:
    """Set up one view: by one uniform draw, an item held up to the camera, a close view of an
    item (on its support, in the person's hand or dropped on the floor), or a view of furniture.
    Whether a free spot was found, and the item moved off its support, to be put back."""
    draw = rng.random()
    held, item, handed, floor = (getattr(config, name) for name in FRACTIONS)
    if draw < held + item + handed + floor and layout.movables:
        placement = layout.movables[int(rng.integers(len(layout.movables)))]
        name, support = placement.name, placement.support
        if draw < held:
            hold_in_view(world, name)
            return True, None
        if draw < held + item:
            return place_item_view(world, name, support, rng, config.view), None
        if draw < held + item + handed:
            hand_to_person(world, name)
            return place_item_view(world, name, PERSON, rng, config.view), name
        return place_floor_view(world, name, rng, config.view), name
    return place_view(world, str(rng.choice(TARGETS)), rng, config.view), None


def _take_back(world, layout: Layout, name: str) -> None:
    """Put an item handed to the person or dropped on the floor back where the layout placed it."""
    obj = world.objects[name]
    placement = next(p for p in layout.movables if p.name == name)
    world.person_holds = None
    obj.body.kinematic = False
    obj.set_pose(placement.pose)
    world.step(int(0.25 / world.dt))


def render_set(robot, classes: tuple[str, ...], config: RenderConfig, seed_offset: int = 0,
               progress: bool = True) -> RenderSet:
    """Render `config.layouts` layouts from `config.first_seed + seed_offset` on, several views each."""
    world = robot.world
    images, boxes, labels, seeds = [], [], [], []
    first = config.first_seed + seed_offset
    seeds_range = range(first, first + config.layouts)
    for seed in tqdm(seeds_range, desc="render", disable=not progress, unit="layout"):
        rng = np.random.default_rng(seed)
        layout = world.reset(seed)
        set_random_lid(world, rng, config.view)
        for _ in range(config.views_per_layout):
            placed, moved = _place(world, layout, rng, config)
            frame = robot.camera.read() if placed else None
            world.grasp.release()  # a held object drops when the robot looks elsewhere
            if moved is not None:
                _take_back(world, layout, moved)
            if frame is None:
                continue
            if config.randomise:
                image, covered = randomise(frame, rng, config.randomisation)
                found = instance_boxes(frame, classes, config.min_pixels, covered,
                                       config.randomisation.min_visible)
            else:
                image, found = frame.rgb, instance_boxes(frame, classes, config.min_pixels)
            images.append(image)
            boxes.append(found[0])
            labels.append(found[1])
            seeds.append(seed)
    return RenderSet(np.stack(images), boxes, labels, np.asarray(seeds))
