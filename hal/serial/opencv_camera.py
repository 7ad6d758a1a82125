"""RGB-D camera read through OpenCV: an OpenNI2 device (colour and depth, where the OpenCV
build has OpenNI2), a device index, a stream URL or a video file (colour only), or a recorded
RGB-D sequence."""

from __future__ import annotations

import time
from collections.abc import Callable

import cv2
import numpy as np

from ..config import CameraConfig
from ..errors import CommunicationError, DeviceTimeoutError
from ..geometry import Pose
from ..interfaces import Clock, RGBDCamera
from ..types import Frame, Intrinsics
from .config import CameraSourceConfig
from .recording import frame_paths, read_frame

OPENNI2 = "openni2"  # the `source` that opens an OpenNI2 device (Xtion, Kinect)
OPENNI_DEPTH_SCALE = 0.001  # m per unit of an OpenNI depth map (mm)


class OpenCVCamera(RGBDCamera):
    """Frames are resized to the configured size; depth outside [min_depth, max_depth] reads 0.
    `pose_of` gives the optical frame in the world frame at capture time (identity if None)."""

    def __init__(self, name: str, clock: Clock, config: CameraConfig, source: CameraSourceConfig,
                 pose_of: Callable[[], Pose] | None = None) -> None:
        super().__init__(name, clock)
        self.config, self.source = config, source
        self._intrinsics = Intrinsics.from_fovy(config.width, config.height, np.deg2rad(config.fovy_deg))
        self._pose_of = pose_of or Pose
        self._capture_device: cv2.VideoCapture | None = None
        self._frames: list = []
        self._next = 0

    @property
    def intrinsics(self) -> Intrinsics:
        return self._intrinsics

    def _connect(self) -> None:
        if self.source.sequence is not None:
            try:
                self._frames = frame_paths(self.source.sequence)
            except ValueError as exc:
                raise CommunicationError(self.name, f"cannot open RGB-D sequence: {exc}") from None
            self._next = 0
            return
        spec = self.source.source
        if spec == OPENNI2:
            device = cv2.VideoCapture(cv2.CAP_OPENNI2)
            if not device.isOpened():
                raise CommunicationError(self.name, "cannot open an OpenNI2 device (is one plugged in, "
                                         "and does this OpenCV build have OpenNI2? see "
                                         "cv2.getBuildInformation())")
        else:
            device = cv2.VideoCapture(int(spec) if spec.isdigit() else spec)
            if not device.isOpened():
                raise CommunicationError(self.name, f"cannot open camera source {spec!r} through OpenCV")
        self._capture_device = device

    def _disconnect(self) -> None:
        if self._capture_device is not None:
            self._capture_device.release()
        self._capture_device, self._frames = None, []

    def _capture(self, timeout: float | None) -> Frame:
        rgb, depth = self._read_sequence() if self._frames else self._read_stream(timeout)
        size = (self.config.width, self.config.height)
        if rgb.shape[1::-1] != size:
            rgb = cv2.resize(rgb, size, interpolation=cv2.INTER_AREA)
            depth = cv2.resize(depth, size, interpolation=cv2.INTER_NEAREST)
        depth = np.where((depth >= self.config.min_depth) & (depth <= self.config.max_depth), depth, 0.0)
        return Frame(rgb, depth.astype(np.float32), self._intrinsics, self.clock.now(), self._pose_of())

    def _read_sequence(self) -> tuple[np.ndarray, np.ndarray]:
        if self._next >= len(self._frames):
            if not self.source.loop:
                raise DeviceTimeoutError(self.name, f"RGB-D sequence {self.source.sequence} has ended")
            self._next = 0
        rgb_path, depth_path = self._frames[self._next]
        self._next += 1
        try:
            return read_frame(rgb_path, depth_path, self.source.depth_scale)
        except ValueError as exc:
            raise CommunicationError(self.name, str(exc)) from None

    def _read_stream(self, timeout: float | None) -> tuple[np.ndarray, np.ndarray]:
        deadline = time.monotonic() + (timeout or self.source.read_timeout)
        device = self._capture_device
        while time.monotonic() < deadline:
            if self.source.source == OPENNI2:
                if device.grab():
                    ok_rgb, bgr = device.retrieve(None, cv2.CAP_OPENNI_BGR_IMAGE)
                    ok_depth, raw = device.retrieve(None, cv2.CAP_OPENNI_DEPTH_MAP)  # uint16 mm
                    if ok_rgb and ok_depth:
                        depth = raw.astype(np.float32) * OPENNI_DEPTH_SCALE
                        return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), depth
                continue
            ok, bgr = device.read()
            if ok:
                rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
                return rgb, np.zeros(rgb.shape[:2], dtype=np.float32)  # no depth from an RGB source
            if self.source.loop:
                device.set(cv2.CAP_PROP_POS_FRAMES, 0)
        raise DeviceTimeoutError(self.name, f"no frame from {self.source.source!r} within "
                                 f"{timeout or self.source.read_timeout:.2f} s")
