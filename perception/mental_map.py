"""Mental maps (the paper): the last N processed frames, each with every detection drawn as
a mask in a fixed intensity per class, optionally with a depth channel; uint8.

With `target_salience` (our addition) the searched class stands out: other classes keep
fixed intensities in the lower half of the range and the target is drawn above them, brighter
the higher its score, so the map also shows how sure the detector is."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from vigil.config import check

from .detection import Detection

MAX_DEPTH = 8.0  # m mapped to 255 in the depth channel


@dataclass(frozen=True)
class MentalMapConfig:
    history: int = 15
    size: int = 84  # square maps, size x size
    depth: bool = False  # add a depth channel per frame
    target_salience: bool = True  # draw the searched class above the others, brightness = score

    def __post_init__(self) -> None:
        check(1 <= self.history <= 64, f"history: {self.history} is outside [1, 64]")
        check(8 <= self.size <= 512, f"size: {self.size} is outside [8, 512]")

    @property
    def channels_per_frame(self) -> int:
        return 2 if self.depth else 1


class MentalMap:
    """Renders detections into single frames and keeps the last `history` of them."""

    def __init__(self, config: MentalMapConfig, classes: tuple[str, ...]) -> None:
        self.config = config
        self.classes = classes
        # class k gets intensity top * (k + 1) / len(classes); background is 0
        top = 112 if config.target_salience else 255
        self._intensity = {c: np.uint8(round(top * (k + 1) / len(classes))) for k, c in enumerate(classes)}
        self._frames: deque[np.ndarray] = deque(maxlen=config.history)
        self.reset()

    def reset(self) -> None:
        shape = (self.config.channels_per_frame, self.config.size, self.config.size)
        self._frames.clear()
        self._frames.extend(np.zeros(shape, dtype=np.uint8) for _ in range(self.config.history))

    def _intensity_of(self, detection: Detection, target: str | None) -> np.uint8:
        if self.config.target_salience and detection.label == target:
            return np.uint8(128 + round(127 * detection.score))
        return self._intensity[detection.label]

    def render(
        self,
        detections: list[Detection],
        image_shape: tuple[int, int],
        depth: np.ndarray | None = None,
        target: str | None = None,
    ) -> np.ndarray:
        """One map frame (C, size, size): larger detections first, so small ones stay visible,
        and the target's last when it is salient."""
        import cv2

        size = self.config.size
        canvas = np.zeros((size, size), dtype=np.uint8)
        known = [d for d in detections if d.label in self._intensity]
        salient = self.config.target_salience and target is not None
        ordered = sorted(
            known,
            key=lambda d: (salient and d.label == target, -(d.box[2] - d.box[0]) * (d.box[3] - d.box[1])),
        )
        for detection in ordered:
            region = detection.region(image_shape).astype(np.uint8)
            small = cv2.resize(region, (size, size), interpolation=cv2.INTER_AREA) > 0
            canvas[small] = self._intensity_of(detection, target)
        channels = [canvas]
        if self.config.depth:
            if depth is None:
                raise ValueError("this mental map has a depth channel: pass the frame's depth")
            scaled = cv2.resize(depth, (size, size), interpolation=cv2.INTER_NEAREST)
            channels.append(np.clip(scaled / MAX_DEPTH * 255.0, 0, 255).astype(np.uint8))
        return np.stack(channels)

    def push(self, frame: np.ndarray) -> np.ndarray:
        """Add a rendered frame; returns the stack, oldest first, (history * C, size, size)."""
        self._frames.append(frame)
        return self.stack()

    def stack(self) -> np.ndarray:
        return np.concatenate(list(self._frames), axis=0)
