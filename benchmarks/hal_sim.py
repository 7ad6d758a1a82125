"""HAL simulation throughput: physics steps per second and frame capture time per resolution.

Baseline in the same run: a bare SAPIEN camera in an empty scene reading back colour only, so
`frame_ms / raw_render_ms` is the cost of the lab world plus depth and segmentation read-back.
Run alone on the machine: `vigil bench hal-sim`.
"""

from __future__ import annotations

import argparse
import time
import warnings
from pathlib import Path

import numpy as np
from tqdm import tqdm

from vigil.bench import RESULTS_DIR, write_result
from vigil.hal import load_robot_config, make_robot

RESOLUTIONS = ((84, 84), (160, 120), (320, 240), (640, 480))


def _per_call_ms(action, repeats: int) -> float:
    start = time.perf_counter()
    for _ in range(repeats):
        action()
    return 1000.0 * (time.perf_counter() - start) / repeats


def _raw_render_ms(width: int, height: int, repeats: int) -> float:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import sapien
    scene = sapien.Scene()
    scene.add_ground(0.0)
    scene.set_ambient_light([0.5, 0.5, 0.5])
    camera = scene.add_camera("raw", width, height, 0.8, 0.05, 10.0)
    camera.entity.set_pose(sapien.Pose([-2.0, 0.0, 1.0]))

    def render():
        scene.update_render()
        camera.take_picture()
        camera.get_picture("Color")

    render()
    return _per_call_ms(render, repeats)


def measure(frames: int = 100, steps: int = 4800) -> dict:
    """Time the HAL in simulation; returns the result written to hal_sim.json."""
    start = time.perf_counter()
    robot = make_robot(load_robot_config("backend/sim")).connect()
    robot.camera.read()
    first_frame_s = time.perf_counter() - start

    world = robot.world
    robot.base.set_velocity(0.3, 0.2)
    step_s = time.perf_counter()
    world.step(steps)
    hal_steps_per_s = steps / (time.perf_counter() - step_s)
    robot.base.stop()
    look_ms = _per_call_ms(lambda: robot.pan_tilt.set_angles(np.random.uniform(-1, 1), -0.2), 50)
    robot.close()

    frame_ms, raw_ms = {}, {}
    for width, height in tqdm(RESOLUTIONS, desc="resolutions"):
        key = f"{width}x{height}"
        sized = make_robot(load_robot_config("backend/sim", {"camera.width": width, "camera.height": height}))
        sized.connect()
        for _ in range(5):
            sized.camera.read()
        frame_ms[key] = round(_per_call_ms(sized.camera.read, frames), 3)
        raw_ms[key] = round(_raw_render_ms(width, height, frames), 3)
        sized.close()
    return {
        "frame_ms": frame_ms,
        "raw_render_ms": raw_ms,
        "frame_over_raw": {k: round(frame_ms[k] / raw_ms[k], 2) for k in frame_ms},
        "first_frame_s": round(first_frame_s, 3),
        "hal_steps_per_s": round(hal_steps_per_s, 1),
        "pan_tilt_look_ms": round(look_ms, 3),
        "config": "backend/sim",
        "physics_hz": load_robot_config("backend/sim").sim.physics_hz,
    }


def table(result: dict) -> str:
    lines = [f"{'resolution':>12} {'HAL read ms':>12} {'raw SAPIEN ms':>14} {'ratio':>6}"]
    for key, ms in result["frame_ms"].items():
        raw = result["raw_render_ms"][key]
        lines.append(f"{key:>12} {ms:>12.2f} {raw:>14.2f} {ms / raw:>6.2f}")
    lines.append(f"first frame (process start to first capture): {result['first_frame_s']:.2f} s")
    lines.append(
        f"physics steps/s with the lab world: {result['hal_steps_per_s']:.0f}; "
        f"pan-tilt look: {result['pan_tilt_look_ms']:.1f} ms"
    )
    return "\n".join(lines)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, default=RESULTS_DIR, help="results folder")
    parser.add_argument("--frames", type=int, default=100, help="captures timed per resolution")
    parser.add_argument("--steps", type=int, default=4800, help="physics steps timed")


def run(args: argparse.Namespace) -> int:
    result = measure(args.frames, args.steps)
    path = write_result("hal_sim", result, args.out)
    print(table(result))
    print(f"wrote {path}")
    return 0
