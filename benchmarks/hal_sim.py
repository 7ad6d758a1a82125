"""HAL simulation throughput: physics steps per second and frame capture time per resolution.

Baseline in the same run: a bare SAPIEN camera in an empty scene reading back colour only, so
`frame_ms / raw_render_ms` is the cost of the lab world plus depth and segmentation read-back.
Run alone on the machine: `python benchmarks/hal_sim.py`.
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
from tqdm import tqdm

from vigil.bench import write_result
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=100, help="captures timed per resolution")
    parser.add_argument("--steps", type=int, default=4800, help="physics steps timed")
    args = parser.parse_args()

    start = time.perf_counter()
    robot = make_robot(load_robot_config("backend/sim")).connect()
    robot.camera.read()
    first_frame_s = time.perf_counter() - start

    world = robot.world
    robot.base.set_velocity(0.3, 0.2)
    step_s = time.perf_counter()
    world.step(args.steps)
    hal_steps_per_s = args.steps / (time.perf_counter() - step_s)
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
        frame_ms[key] = round(_per_call_ms(sized.camera.read, args.frames), 3)
        raw_ms[key] = round(_raw_render_ms(width, height, args.frames), 3)
        sized.close()

    result = {
        "frame_ms": frame_ms, "raw_render_ms": raw_ms,
        "frame_over_raw": {k: round(frame_ms[k] / raw_ms[k], 2) for k in frame_ms},
        "first_frame_s": round(first_frame_s, 3), "hal_steps_per_s": round(hal_steps_per_s, 1),
        "pan_tilt_look_ms": round(look_ms, 3),
        "config": "backend/sim", "physics_hz": world.config.sim.physics_hz,
    }
    path = write_result("hal_sim", result)
    print(f"{'resolution':>12} {'HAL read ms':>12} {'raw SAPIEN ms':>14} {'ratio':>6}")
    for key in frame_ms:
        print(f"{key:>12} {frame_ms[key]:>12.2f} {raw_ms[key]:>14.2f} {frame_ms[key] / raw_ms[key]:>6.2f}")
    print(f"first frame (process start to first capture): {first_frame_s:.2f} s")
    print(f"physics steps/s with the lab world: {hal_steps_per_s:.0f}; pan-tilt look: {look_ms:.1f} ms")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
