"""The OpenCV camera: recorded RGB-D sequences, video files, and clear errors for missing sources."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from vigil.hal import CommunicationError, DeviceTimeoutError
from vigil.hal.config import CameraConfig
from vigil.hal.interfaces import WallClock
from vigil.hal.serial.config import CameraSourceConfig
from vigil.hal.serial.opencv_camera import OpenCVCamera
from vigil.hal.serial.recording import write_sequence

pytestmark = pytest.mark.fast

CONFIG = CameraConfig(width=64, height=48, min_depth=0.2, max_depth=5.0)


def camera(**source) -> OpenCVCamera:
    made = OpenCVCamera("camera", WallClock(), CONFIG, CameraSourceConfig(**source))
    made.connect()
    return made


def test_sequence_frames_are_resized_and_out_of_range_depth_reads_zero(tmp_path):
    depth = np.full((96, 128), 2.0, dtype=np.float32)
    depth[:10] = 9.0  # beyond max_depth
    rgb = np.zeros((96, 128, 3), dtype=np.uint8)
    rgb[..., 0] = 200
    write_sequence(tmp_path, [(rgb, depth)] * 2)
    frame = camera(sequence=tmp_path, loop=False).read()
    assert frame.rgb.shape == (48, 64, 3) and frame.rgb[0, 0, 0] == 200  # RGB order kept
    assert frame.depth[20, 20] == pytest.approx(2.0, abs=0.001) and frame.depth[0, 0] == 0.0


def test_a_sequence_without_loop_ends_with_a_timeout(tmp_path):
    write_sequence(tmp_path, [(np.zeros((48, 64, 3), np.uint8), np.ones((48, 64), np.float32))])
    cam = camera(sequence=tmp_path, loop=False)
    cam.read()
    with pytest.raises(DeviceTimeoutError, match=r"\[camera\] RGB-D sequence .* has ended"):
        cam.read()


def test_a_video_file_gives_colour_without_depth_and_loops(tmp_path):
    path = tmp_path / "clip.avi"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 10, (64, 48))
    for value in (50, 100):
        writer.write(np.full((48, 64, 3), value, dtype=np.uint8))
    writer.release()
    cam = camera(source=str(path))
    frames = [cam.read() for _ in range(3)]
    assert all(f.rgb.shape == (48, 64, 3) and not f.depth.any() for f in frames)


@pytest.mark.parametrize("source, message", [
    ("no-such-clip.avi", r"\[camera\] cannot open camera source 'no-such-clip.avi'"),
    ("openni2", r"\[camera\] cannot open an OpenNI2 device"),
])
def test_missing_sources_fail_connect_clearly(source, message):
    with pytest.raises(CommunicationError, match=message):
        camera(source=source)


def test_a_missing_sequence_names_the_folder(tmp_path):
    with pytest.raises(CommunicationError, match=r"cannot open RGB-D sequence: no rgb/\*.png frames in"):
        camera(sequence=tmp_path / "nothing")
