"""Synthetic frames with known geometry for the perception tests."""

from __future__ import annotations

import numpy as np

from vigil.hal.geometry import Pose
from vigil.hal.types import Frame, Intrinsics

WIDTH, HEIGHT = 160, 120
INTRINSICS = Intrinsics.from_fovy(WIDTH, HEIGHT, np.deg2rad(45.0))
# optical frame looking straight down from 1 m: x right = world x, y down = world -y
LOOKING_DOWN = Pose.from_matrix(np.array([[1.0, 0, 0, 0], [0, -1.0, 0, 0], [0, 0, -1.0, 1.0], [0, 0, 0, 1]]))


def square_frame(box=(60, 40, 100, 80), top=0.8, color=(200, 30, 30)) -> Frame:
    """A grey floor 1 m below the camera with a coloured block whose top is `top` m below it."""
    rgb = np.full((HEIGHT, WIDTH, 3), 120, dtype=np.uint8)
    rgb[::7] = 128  # some texture on the floor
    depth = np.full((HEIGHT, WIDTH), 1.0, dtype=np.float32)
    segmentation = np.ones((HEIGHT, WIDTH), dtype=np.int32)
    x0, y0, x1, y1 = box
    rgb[y0:y1, x0:x1] = color
    depth[y0:y1, x0:x1] = top
    segmentation[y0:y1, x0:x1] = 2
    return Frame(rgb, depth, INTRINSICS, 0.0, LOOKING_DOWN, segmentation, {1: "floor", 2: "cup"},
                 {1: "floor", 2: "cup_0"})
