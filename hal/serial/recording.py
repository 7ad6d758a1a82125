"""Recorded RGB-D sequences on disk: rgb/NNNNNN.png (8-bit colour) and depth/NNNNNN.png (16-bit)."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from vigil.io import write_bytes_atomic


def frame_paths(directory: Path) -> list[tuple[Path, Path]]:
    """(rgb, depth) file pairs of a sequence, in order; raises ValueError naming what is missing."""
    directory = Path(directory)
    rgb = sorted((directory / "rgb").glob("*.png"))
    if not rgb:
        raise ValueError(f"no rgb/*.png frames in {directory}")
    pairs = [(path, directory / "depth" / path.name) for path in rgb]
    missing = [str(d) for _, d in pairs if not d.is_file()]
    if missing:
        raise ValueError(f"{len(missing)} depth frame(s) missing in {directory}, first {missing[0]}")
    return pairs


def read_frame(rgb_path: Path, depth_path: Path, depth_scale: float) -> tuple[np.ndarray, np.ndarray]:
    """RGB uint8 HxWx3 and depth float32 in m (0 where the sensor gave none)."""
    bgr = cv2.imread(str(rgb_path), cv2.IMREAD_COLOR)
    raw = cv2.imread(str(depth_path), cv2.IMREAD_UNCHANGED)
    if bgr is None or raw is None:
        raise ValueError(f"unreadable frame {rgb_path.name} in {rgb_path.parent.parent}")
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), raw.astype(np.float32) * depth_scale


def write_frame(directory: Path, index: int, rgb: np.ndarray, depth: np.ndarray,
                depth_scale: float = 0.001) -> None:
    """Write frame `index` of a sequence; each file is replaced atomically, so a reader never
    sees half a frame."""
    name = f"{index:06d}.png"
    units = np.clip(np.nan_to_num(depth / depth_scale), 0, np.iinfo(np.uint16).max).astype(np.uint16)
    for folder, image in (("rgb", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)), ("depth", units)):
        ok, encoded = cv2.imencode(".png", image)
        if not ok:
            raise ValueError(f"could not encode frame {name} for {directory}")
        write_bytes_atomic(Path(directory) / folder / name, encoded.tobytes())


def write_sequence(directory: Path, frames, depth_scale: float = 0.001) -> Path:
    """Write (rgb, depth in m) pairs as a sequence `read_frame` reads back."""
    for index, (rgb, depth) in enumerate(frames):
        write_frame(directory, index, rgb, depth, depth_scale)
    return Path(directory)


def synthetic_frames(width: int, height: int, count: int, fovy: float):
    """A checkered floor seen from 1.25 m up, pitched down 30 degrees, drifting sideways: a
    stand-in scene for the kinematic camera emulator (the SAPIEN mode would render the world)."""
    f = 0.5 * height / np.tan(0.5 * fovy)
    v, u = np.mgrid[0:height, 0:width].astype(np.float64) + 0.5
    rays = np.stack([(u - width / 2) / f, (v - height / 2) / f, np.ones_like(u)], axis=-1)
    pitch = np.deg2rad(30.0)
    down = rays[..., 1] * np.cos(pitch) + rays[..., 2] * np.sin(pitch)  # world-down part of each ray
    forward = rays[..., 2] * np.cos(pitch) - rays[..., 1] * np.sin(pitch)
    hit = down > 1e-3
    t = np.where(hit, 1.25 / np.where(hit, down, 1.0), 0.0)
    depth = np.where(hit, t, 0.0).astype(np.float32)  # z along the optical axis equals t here
    for index in range(count):
        x = t * forward
        y = t * rays[..., 0] + 0.05 * index
        checker = ((np.floor(x / 0.25) + np.floor(y / 0.25)) % 2).astype(np.uint8)
        rgb = np.where(hit[..., None], np.stack([60 + 150 * checker] * 3, axis=-1), 180).astype(np.uint8)
        yield rgb, depth
